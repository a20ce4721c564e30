#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>

#include "gamer/error.h"
#include "gamer/volumes/volume.h"
#include "molecule_mesh_checks.h"

using namespace gamer;
using gamer::testing::data_dir;
using gamer::testing::is_closed_oriented_manifold;
using gamer::testing::volume_of;

namespace {
std::string mito(const std::string& f) { return data_dir() + "/volumes/mitograph/" + f; }

std::string temp_bytes(const std::string& name, const std::string& bytes) {
  const std::string p = ::testing::TempDir() + "gamer_volume_" + name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

// MitoGraph's segmentation (VTK STRUCTURED_POINTS, ASCII): read here, in the test, as an independent
// source of binary masks.
ScalarGrid read_vtk_points(const std::string& path) {
  std::ifstream in(path);
  std::string w;
  ScalarGrid g;
  while (in >> w) {
    if (w == "DIMENSIONS") in >> g.dims[0] >> g.dims[1] >> g.dims[2];
    if (w == "SPACING") in >> g.spacing[0] >> g.spacing[1] >> g.spacing[2];
    if (w == "ORIGIN") in >> g.origin[0] >> g.origin[1] >> g.origin[2];
    if (w == "COLOR_SCALARS") {
      in >> w >> w;
      break;
    }
  }
  g.values.resize(g.size());
  for (auto& v : g.values) in >> v;
  return g;
}

template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const FileError& e) {
    return e.what();
  } catch (const MeshError& e) {
    return std::string("MeshError: ") + e.what();
  }
  return "no error";
}

std::string npy_bytes(const std::string& descr, bool fortran, const std::string& shape, const std::string& data) {
  std::string h = "{'descr': '" + descr + "', 'fortran_order': " + (fortran ? "True" : "False") + ", 'shape': (" + shape + "), }";
  while ((10 + h.size() + 1) % 64) h += ' ';
  h += '\n';
  std::string out = "\x93NUMPY";
  out += char(1);
  out += char(0);
  out += char(h.size() & 0xff);
  out += char(h.size() >> 8);
  return out + h + data;
}
// Little-endian TIFF with one IFD at offset 8 holding LONG tags (tag, value); `next`: the next IFD.
std::string tiff_bytes(const std::vector<std::pair<int, std::uint32_t>>& tags, std::uint32_t next = 0) {
  std::string tif("II*\0\x08\0\0\0", 8);
  auto le = [&](std::uint32_t v, int n) {
    for (int k = 0; k < n; ++k) tif += char((v >> (8 * k)) & 0xff);
  };
  le(std::uint32_t(tags.size()), 2);
  for (auto [tag, val] : tags) {
    le(tag, 2);
    le(4, 2);
    le(1, 4);
    le(val, 4);
  }
  le(next, 4);
  return tif;
}

// Little-endian MRC header: size nc x nr x ns, the mode, no data.
std::string mrc_header(std::int32_t nc, std::int32_t nr, std::int32_t ns, std::int32_t mode) {
  std::string hdr(1024, '\0');
  const std::int32_t words[4] = {nc, nr, ns, mode};
  std::memcpy(&hdr[0], words, 16);
  hdr[212] = 0x44;
  hdr[213] = 0x44;
  return hdr;
}
}  // namespace

TEST(VolumeRead, MitographTiffStacks) {
  Volume a = read_volume(mito("020714_1_61.tif"));
  EXPECT_EQ(a.grid.dims, (std::array<int, 3>{130, 130, 44}));
  EXPECT_EQ(a.dtype, "uint16");
  const auto [mn, mx] = std::minmax_element(a.grid.values.begin(), a.grid.values.end());
  EXPECT_EQ(*mn, 1844.0f);  // tifffile reads min 1844, max 4519 from the same file
  EXPECT_EQ(*mx, 4519.0f);
  Volume b = read_tiff(mito("123002002001.tif"));
  EXPECT_EQ(b.grid.dims, (std::array<int, 3>{115, 157, 33}));
  EXPECT_EQ(b.dtype, "uint8");
  EXPECT_EQ(b.grid.spacing, Vec3(1, 1, 1));
}

// Grey level at an isovalue and MitoGraph's binary segmentation: closed, manifold, and the enclosed
// volume equals the voxel count times the voxel volume within 3 %.
TEST(VolumeSurface, MitochondriaClosedAndVolumeMatchesVoxelCount) {
  for (const char* f : {"020714_1_61", "123002002001"}) {
    ScalarGrid mask = read_vtk_points(mito(std::string(f) + "_binary.vtk"));
    VolumeSurfaceOptions o;
    o.mode = VolumeMode::kMask;
    VolumeSurfaceStats st;
    auto s = volume_surface(mask, o, &st);
    EXPECT_TRUE(is_closed_oriented_manifold(s)) << f;
    std::size_t count = 0;
    for (float v : mask.values) count += v != 0;
    EXPECT_EQ(st.inside_voxels, count);
    EXPECT_NEAR(volume_of(s), count * mask.spacing.prod(), 0.03 * count * mask.spacing.prod()) << f << " mask";
    // Grey level: the raw stack at the isovalue halfway between background and signal.
    Volume v = read_tiff(mito(std::string(f) + ".tif"));
    const auto [mn, mx] = std::minmax_element(v.grid.values.begin(), v.grid.values.end());
    VolumeSurfaceOptions g;
    g.isovalue = *mn + 0.35 * (*mx - *mn);
    auto sg = volume_surface(v.grid, g, &st);
    EXPECT_TRUE(is_closed_oriented_manifold(sg)) << f;
    count = 0;
    for (float x : v.grid.values) count += x >= float(g.isovalue);
    // The grey-level surface follows the interpolated intensity, which cuts thin tubes a little inside
    // the voxel centres above the isovalue: within 8 % of the count (the 3 % check is on the masks).
    EXPECT_NEAR(volume_of(sg), count * 1.0, 0.08 * count) << f << " grey, iso " << g.isovalue;
  }
}

TEST(VolumeSurface, SmoothedSphereMaskAndCavities) {
  // A ball with a spherical hole, voxel size anisotropic.
  ScalarGrid g;
  g.dims = {40, 40, 20};
  g.spacing = Vec3(0.5, 0.5, 1.0);
  g.origin = Vec3(-10, -10, -10);
  g.values.resize(g.size());
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 40; ++j)
      for (int i = 0; i < 40; ++i) {
        const double r = g.position(i, j, k).norm();
        g.values[g.index(i, j, k)] = (r < 8 && r > 4) ? 1.0f : 0.0f;
      }
  VolumeSurfaceOptions o;
  o.mode = VolumeMode::kMask;
  VolumeSurfaceStats kept, filled, smooth;
  auto a = volume_surface(g, o, &kept);
  o.keep_cavities = false;
  auto b = volume_surface(g, o, &filled);
  o.keep_cavities = true;
  o.smooth_sigma = 0.5;
  auto c = volume_surface(g, o, &smooth);
  for (auto* s : {&a, &b, &c}) EXPECT_TRUE(is_closed_oriented_manifold(*s));
  EXPECT_EQ(kept.components, 2);
  EXPECT_EQ(filled.components, 1);
  ASSERT_EQ(kept.cavity_volumes.size(), 1u);
  ASSERT_EQ(filled.cavity_volumes.size(), 1u);
  const double shell = 4.0 / 3 * M_PI * (512 - 64), ball = 4.0 / 3 * M_PI * 512;
  EXPECT_NEAR(volume_of(a), shell, 0.06 * shell);
  EXPECT_NEAR(volume_of(b), ball, 0.06 * ball);
  EXPECT_NEAR(volume_of(b) - volume_of(a), kept.cavity_volumes[0], 0.1 * kept.cavity_volumes[0]);
  EXPECT_NEAR(volume_of(c), shell, 0.06 * shell);
  // Smoothing rounds the staircase: fewer distinct normal directions is hard to test; the surface
  // moves off the half-voxel lattice instead.
  std::size_t off = 0;
  for (const auto& v : c.vertices) off += std::abs(v.x() * 4 - std::round(v.x() * 4)) > 1e-6;
  EXPECT_GT(off, c.vertices.size() / 2);
}

TEST(VolumeSurface, LabelsThroughVolumeApi) {
  ScalarGrid g;
  g.dims = {10, 8, 8};
  g.values.assign(g.size(), 0.0f);
  for (int k = 2; k < 6; ++k)
    for (int j = 2; j < 6; ++j)
      for (int i = 1; i < 9; ++i) g.values[g.index(i, j, k)] = i < 5 ? 3.0f : 4.0f;
  VolumeSurfaceOptions o;
  o.mode = VolumeMode::kLabels;
  EXPECT_THROW(volume_surface(g, o), MeshError);
  VolumeSurfaceStats st;
  auto all = volume_label_surfaces(g, o, &st);
  EXPECT_EQ(all.labels, (std::vector<int>{3, 4}));
  for (int l : all.labels) EXPECT_TRUE(is_closed_oriented_manifold(label_surface(all, l)));
  std::size_t shared = 0;
  for (auto pr : all.face_labels) shared += pr[0] == 4 && pr[1] == 3;
  EXPECT_GT(shared, 0u);
  EXPECT_NEAR(st.volume, 128.0, 0.15 * 128);
  o.labels = {4};
  auto only = volume_label_surfaces(g, o);
  EXPECT_EQ(only.labels, (std::vector<int>{4}));
  o.smooth_sigma = 1;
  EXPECT_THROW(volume_label_surfaces(g, o), MeshError);
}

TEST(VolumeSurface, EmptyOrOneVoxelLabelImagesSayWhatToCheck) {
  ScalarGrid g;
  g.dims = {4, 3, 2};
  g.values.assign(g.size(), 0.2f);  // rounds to 0: no label
  const auto message = [&](const VolumeSurfaceOptions& o) {
    try {
      volume_label_surfaces(g, o);
    } catch (const MeshError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  VolumeSurfaceOptions o;
  EXPECT_EQ(message(o), "volume_label_surfaces: no voxel of the 4 x 3 x 2 volume carries a label (every value "
                        "rounds to 0): nothing to mesh; check that this is the label image, or mesh a grey-level "
                        "image with mode \"isovalue\" or \"threshold\"");
  g.values[g.index(3, 1, 1)] = 7.0f;
  EXPECT_EQ(message(o), "volume_label_surfaces: only one voxel of the 4 x 3 x 2 volume carries a label (label 7 at "
                        "voxel (3, 1, 1)): its surface would be a 24-triangle blob of half a voxel, too coarse to "
                        "mesh; check the volume's dimensions (raw files: dims) and labels, or resample it finer");
  g.values[g.index(0, 0, 0)] = 2.0f;
  EXPECT_EQ(volume_label_surfaces(g, o).labels, (std::vector<int>{2, 7}));  // two voxels: meshed
  o.labels = {5, 6};
  EXPECT_EQ(message(o), "volume_label_surfaces: none of the labels 5, 6 occurs in the 4 x 3 x 2 volume (its labels: "
                        "2, 7); ask for labels that occur, or for none to mesh them all");
}

TEST(VolumeRead, NpyCAndFortranOrderAndRaw) {
  // a[k, j, i] = 100 k + 10 j + i, shape (2, 3, 4) -> nx 4, ny 3, nz 2.
  std::string c, f;
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) {
        const std::int16_t v = std::int16_t(100 * k + 10 * j + i);
        c.append(reinterpret_cast<const char*>(&v), 2);
      }
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 2; ++k) {
        const std::int16_t v = std::int16_t(100 * k + 10 * j + i);
        f.append(reinterpret_cast<const char*>(&v), 2);
      }
  Volume a = read_volume(temp_bytes("c.npy", npy_bytes("<i2", false, "2, 3, 4", c)));
  Volume b = read_npy(temp_bytes("f.npy", npy_bytes("<i2", true, "2, 3, 4", f)));
  for (const Volume* v : {&a, &b}) {
    EXPECT_EQ(v->grid.dims, (std::array<int, 3>{4, 3, 2}));
    EXPECT_EQ(v->grid.values[v->grid.index(3, 2, 1)], 123.0f);
    EXPECT_EQ(v->grid.values[v->grid.index(1, 0, 1)], 101.0f);
  }
  RawOptions ro;
  ro.dims = {4, 3, 2};
  ro.dtype = "int16";
  ro.header_bytes = 0;
  ro.spacing = Vec3(0.5, 0.5, 2);
  Volume r = read_raw(temp_bytes("r.raw", c), ro);
  EXPECT_EQ(r.grid.values, a.grid.values);
  EXPECT_EQ(r.grid.spacing, Vec3(0.5, 0.5, 2));
  ro.dims = {4, 3, 3};
  const auto p = temp_bytes("short.raw", c);
  EXPECT_NE(error_of([&] { read_raw(p, ro); }).find(p + ":0: truncated data: 36 samples of int16 need 72 bytes, file has 48"),
            std::string::npos);
}

TEST(VolumeRead, ErrorsNameTheFile) {
  const auto m = temp_bytes("short.mrc", std::string(100, '\0'));
  EXPECT_EQ(error_of([&] { read_mrc(m); }), m + ":0: not an MRC file: 100 bytes, header needs 1024");
  const auto m2 = temp_bytes("mode7.mrc", mrc_header(2, 2, 2, 7));
  EXPECT_NE(error_of([&] { read_mrc(m2); }).find("MRC mode 7 not supported"), std::string::npos);
  const auto t = temp_bytes("x.tif", "XX*\0");
  EXPECT_EQ(error_of([&] { read_tiff(t); }), t + ":0: not a TIFF file (too short)");
  // width 2, height 2, compression 5 (LZW)
  const auto t2 = temp_bytes("y.tif", tiff_bytes({{256, 2}, {257, 2}, {259, 5}}));
  EXPECT_NE(error_of([&] { read_tiff(t2); }).find("TIFF compression 5 is not supported"), std::string::npos) << error_of([&] { read_tiff(t2); });
  const auto n = temp_bytes("bad.npy", npy_bytes("<c8", false, "2, 2", std::string(32, '\0')));
  EXPECT_NE(error_of([&] { read_npy(n); }).find(".npy dtype '<c8' is not supported"), std::string::npos);
  const auto n2 = temp_bytes("bad2.npy", npy_bytes("<f4", false, "2, 2, 2, 2", std::string(64, '\0')));
  EXPECT_NE(error_of([&] { read_npy(n2); }).find("4 dimensions"), std::string::npos);
  EXPECT_NE(error_of([&] { read_volume("a.vtk"); }).find("unknown volume file extension '.vtk'"), std::string::npos);
  EXPECT_EQ(error_of([&] { read_volume("/nonexistent.tif"); }), "/nonexistent.tif:0: cannot open file");
}

// Found by fuzzing (tests/fuzz/regressions): corrupt sizes and offsets are FileErrors that say what is
// wrong, not overflows, huge allocations or endless loops.
TEST(VolumeRead, CorruptSizesAndOffsetsAreFileErrors) {
  const auto big = temp_bytes("huge.mrc", mrc_header(2147483647, 2147483647, 2147483647, 0));
  EXPECT_EQ(error_of([&] { read_mrc(big); }),
            big + ":0: bad volume size 2147483647 x 2147483647 x 2147483647 (each 1 to 2^31 - 1, at most 2^60 samples)");
  std::string axes = mrc_header(2, 2, 2, 0);
  const std::int32_t int_min[3] = {INT32_MIN, 2, 3};
  std::memcpy(&axes[64], int_min, 12);
  const auto a = temp_bytes("axes.mrc", axes);
  EXPECT_EQ(error_of([&] { read_mrc(a); }), a + ":0: bad MRC axis order MAPC/MAPR/MAPS -2147483648/2/3");
  // an infinite cell length gives no voxel size: 1, as when the cell is 0
  std::string inf_cell = mrc_header(1, 1, 1, 0) + std::string(1, '\0');
  const float inf = INFINITY;
  std::memcpy(&inf_cell[40], &inf, 4);
  const std::int32_t m = 1;
  std::memcpy(&inf_cell[28], &m, 4);
  EXPECT_EQ(read_mrc(temp_bytes("inf.mrc", inf_cell)).grid.spacing, Vec3(1, 1, 1));

  RawOptions ro;
  ro.dims = {2, 2, 2};
  ro.header_bytes = UINT64_MAX - 3;  // header + samples wrap around 2^64
  const auto r = temp_bytes("wrap.raw", std::string(16, '\0'));
  EXPECT_EQ(error_of([&] { read_raw(r, ro); }),
            r + ":0: truncated data: 8 samples of uint8 need more than 2^64 bytes, file has 16");
  ro.dims = {2000000000, 2000000000, 2000000000};
  ro.header_bytes = 0;
  EXPECT_NE(error_of([&] { read_raw(r, ro); }).find(r + ":0: bad volume size 2000000000 x 2000000000 x 2000000000"),
            std::string::npos);

  const auto n = temp_bytes("huge.npy", npy_bytes("<f4", false, "99999999999999999999999, 2", std::string(16, '\0')));
  EXPECT_NE(error_of([&] { read_npy(n); }).find(n + ":0: bad volume size 2 x 18446744073709551615 x 1"),
            std::string::npos);

  // a long header overflowed the stack of std::regex
  const auto h = temp_bytes("long.npy", npy_bytes("<f4", false, "1, 1" + std::string(12000, ' '), std::string(4, '\0')));
  EXPECT_NE(error_of([&] { read_npy(h); }).find(h + ":0: .npy header of 12086 bytes is longer than numpy's limit of 10000"),
            std::string::npos);
  const auto t = temp_bytes("huge.tif", tiff_bytes({{256, 65535}, {257, 65535}, {258, 8}}));
  EXPECT_EQ(error_of([&] { read_tiff(t); }),
            t + ":0: 65535 x 65535 x 1 samples of uint8 need 4294836225 bytes, file has 50");
  const auto loop = temp_bytes("loop.tif", tiff_bytes({{256, 1}, {257, 1}}, 8));
  EXPECT_EQ(error_of([&] { read_tiff(loop); }),
            loop + ":0: IFD chain does not end: page 1 points back to the IFD at offset 8");
}
