#pragma once
// Volumetric images: readers (MRC/CCP4, multi-page TIFF, NumPy .npy, raw) and surfaces of grey-level
// data at an isovalue, of binary masks and of label images.
//
// Axis convention everywhere: sample (i, j, k) = (x, y, z) is stored at i + nx*(j + ny*k), x fastest —
// as MRC sections, TIFF pages (k = page, j = row, i = column) and C-order NumPy arrays indexed
// a[k, j, i] (shape (nz, ny, nx)). Positions are origin + (i*sx, j*sy, k*sz) in the file's unit.
//
// Formats:
// * MRC2014 / CCP4 (https://www.ccpem.ac.uk/mrc_format/mrc2014.php): 1024-byte header, modes 0 (int8),
//   1 (int16), 2 (float32), 6 (uint16), 12 (float16); little- or big-endian (MACHST); extended header
//   (NSYMBT) skipped; MAPC/MAPR/MAPS axis order honoured. Voxel size = cell length / (MX, MY, MZ) in
//   Angstrom; origin = the ORIGIN field when it is non-zero, else NXSTART*voxel (and so on).
// * TIFF 6.0 baseline (Adobe 1992): little/big-endian, every page (IFD) one z slice, uncompressed
//   (Compression = 1) strips only, 1 sample per pixel of 8/16/32 bits (unsigned, signed or IEEE float).
//   Compressed or tiled files are rejected with FileError naming the compression. Voxel size: x, y from
//   1/XResolution, 1/YResolution when ResolutionUnit is none (ImageJ writes it so), z from the ImageJ
//   description's "spacing="; unit from its "unit=" (else 1 and "").
// * NPY format 1.0/2.0/3.0 (numpy.lib.format): dtypes b1 i1 u1 i2 u2 i4 u4 f4 f8, either byte order,
//   C or Fortran order, 2 or 3 dimensions. Voxel size 1, origin 0 (set them after reading).
// * raw: bytes of nx*ny*nz samples of a given type and byte order after an optional header.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "gamer/mesh/mesh_arrays.h"
#include "gamer/volumes/contour.h"

namespace gamer {

struct Volume {
  ScalarGrid grid;     // samples as float, with spacing and origin from the file
  std::string path;
  std::string format;  // "mrc", "tiff", "npy", "raw"
  std::string unit;    // "A" for MRC, the ImageJ unit for TIFF ("micron", ...), else ""
  std::string dtype;   // sample type in the file: "uint8", "int16", "float32", ...
};

Volume read_mrc(const std::string& path);
Volume read_tiff(const std::string& path);
Volume read_npy(const std::string& path);
struct RawOptions {
  std::array<int, 3> dims{0, 0, 0};  // nx, ny, nz (required)
  std::string dtype = "uint8";       // uint8 int8 uint16 int16 uint32 int32 float32 float64
  bool big_endian = false;
  std::uint64_t header_bytes = 0;    // bytes to skip first
  Vec3 spacing = Vec3::Ones();
  Vec3 origin = Vec3::Zero();
};
Volume read_raw(const std::string& path, const RawOptions& options);
// By extension: .mrc/.map/.ccp4/.rec/.st -> MRC, .tif/.tiff -> TIFF, .npy -> NumPy.
Volume read_volume(const std::string& path);

enum class VolumeMode {
  kIsovalue,  // grey level: inside where value >= isovalue (or <= with inside_above = false)
  kMask,      // binary mask: inside where value != 0
  kLabels,    // label image: one closed surface per non-zero label, shared interfaces
};

struct VolumeSurfaceOptions {
  VolumeMode mode = VolumeMode::kIsovalue;
  double isovalue = 0.5;      // kIsovalue only
  bool inside_above = true;   // kIsovalue only
  // Gaussian pre-smoothing, standard deviation in the volume's length unit (0 = none); kIsovalue and
  // kMask (a smoothed mask is contoured at 0.5). Not for labels (MeshError).
  double smooth_sigma = 0.0;
  bool keep_cavities = true;  // false: fill outside regions enclosed by the inside before contouring
  std::vector<int> labels;    // kLabels: labels to keep (empty = all non-zero); others become background
  int marker = kUnmarked;     // kIsovalue/kMask: marker on every face
  ProgressCallback progress;
};

struct VolumeSurfaceStats {
  std::array<int, 3> dims{0, 0, 0};
  Vec3 spacing = Vec3::Ones();
  std::size_t inside_voxels = 0;  // samples inside (after smoothing/cavity filling)
  double voxel_volume = 0.0;      // inside_voxels * sx * sy * sz
  std::size_t vertices = 0, faces = 0;
  int components = 0;
  // Enclosed outside regions, largest first: kept, |signed volume| of each inward-facing component;
  // filled (keep_cavities = false), filled voxel count x voxel volume.
  std::vector<double> cavity_volumes;
  double volume = 0.0;                 // signed volume of the surface
  double seconds = 0.0;
};

// Surface of a grey-level image or binary mask (mode kIsovalue or kMask): closed, manifold, outward.
SurfaceArrays volume_surface(const ScalarGrid& grid, const VolumeSurfaceOptions& options = {},
                             VolumeSurfaceStats* stats = nullptr);

// Surfaces of a label image (values are rounded to integers). Each interface face is stored once with
// its label pair; label_surface() in gamer/volumes/contour.h extracts one label's closed surface.
LabelSurface volume_label_surfaces(const ScalarGrid& grid, const VolumeSurfaceOptions& options = {},
                                   VolumeSurfaceStats* stats = nullptr);

// Separable Gaussian blur with standard deviation sigma (length unit) per axis, kernel truncated at
// 3 sigma, borders clamped. Independent of the thread count.
void gaussian_smooth(ScalarGrid& grid, double sigma);

}  // namespace gamer
