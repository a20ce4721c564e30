// MRC2014 / CCP4 map reader.
#include <cmath>

#include "gamer/volumes/volume.h"
#include "volumes/volume_common.h"

namespace gamer {

Volume read_mrc(const std::string& path) {
  using namespace detail;
  const auto b = read_bytes(path);
  if (b.size() < 1024) throw FileError(path, 0, "not an MRC file: " + std::to_string(b.size()) + " bytes, header needs 1024");
  // MACHST at byte 212: 0x44 0x44/0x41 = little-endian, 0x11 0x11 = big-endian. Old files without it:
  // guess from whether the mode word makes sense.
  bool big = false;
  if (b[212] == 0x11 && b[213] == 0x11) big = true;
  else if (b[212] == 0x44 || b[212] == 0x41) big = false;
  else big = get_uint(b, 12, 4, false, path) > 0xffff;
  auto i32 = [&](int word) { return std::int32_t(std::uint32_t(get_uint(b, 4 * word, 4, big, path))); };
  auto f32 = [&](int word) {
    const std::uint32_t u = std::uint32_t(get_uint(b, 4 * word, 4, big, path));
    float f;
    std::memcpy(&f, &u, 4);
    return double(f);
  };
  const int nc = i32(0), nr = i32(1), ns = i32(2), mode = i32(3);
  if (nc < 1 || nr < 1 || ns < 1)
    throw FileError(path, 0, "bad MRC size " + std::to_string(nc) + " x " + std::to_string(nr) + " x " + std::to_string(ns));
  std::string dtype;
  switch (mode) {
    case 0: dtype = "int8"; break;
    case 1: dtype = "int16"; break;
    case 2: dtype = "float32"; break;
    case 6: dtype = "uint16"; break;
    case 12: dtype = "float16"; break;
    default:
      throw FileError(path, 0, "MRC mode " + std::to_string(mode) +
                                   " not supported (0 int8, 1 int16, 2 float32, 6 uint16, 12 float16)");
  }
  const int start[3] = {i32(4), i32(5), i32(6)};
  const int m[3] = {i32(7), i32(8), i32(9)};
  const double cell[3] = {f32(10), f32(11), f32(12)};
  int mapc = i32(16), mapr = i32(17), maps = i32(18);
  if (mapc == 0 && mapr == 0 && maps == 0) mapc = 1, mapr = 2, maps = 3;
  // Checked before a - 1, which overflows for the most negative int.
  const auto axis = [](int a) { return a >= 1 && a <= 3; };
  if (!axis(mapc) || !axis(mapr) || !axis(maps) || mapc == mapr || mapr == maps || mapc == maps)
    throw FileError(path, 0, "bad MRC axis order MAPC/MAPR/MAPS " + std::to_string(mapc) + "/" + std::to_string(mapr) +
                                 "/" + std::to_string(maps));
  const int axes[3] = {mapc - 1, mapr - 1, maps - 1};  // file axis (col,row,sec) -> x/y/z
  const std::int64_t nsymbt = i32(23);
  if (nsymbt < 0) throw FileError(path, 0, "bad MRC extended header size " + std::to_string(nsymbt));
  const int fsize[3] = {nc, nr, ns};
  Volume v;
  v.path = path;
  v.format = "mrc";
  v.unit = "A";
  v.dtype = dtype;
  for (int q = 0; q < 3; ++q) v.grid.dims[axes[q]] = fsize[q];
  for (int q = 0; q < 3; ++q) {
    // 1 when the header gives none; an infinite cell or one that underflows is none either
    const double vox = m[q] > 0 ? cell[q] / m[q] : 0.0;
    v.grid.spacing[q] = std::isfinite(vox) && vox > 0 ? vox : 1.0;
  }
  const double org[3] = {f32(49), f32(50), f32(51)};
  const bool has_origin = std::isfinite(org[0]) && std::isfinite(org[1]) && std::isfinite(org[2]) &&
                          (org[0] != 0 || org[1] != 0 || org[2] != 0);
  // NXSTART etc. are per file axis (columns, rows, sections).
  for (int q = 0; q < 3; ++q) v.grid.origin[axes[q]] = start[q] * v.grid.spacing[axes[q]];
  if (has_origin) v.grid.origin = Vec3(org[0], org[1], org[2]);
  std::vector<float> raw;
  const std::size_t n = sample_count(nc, nr, ns, path);
  convert_samples(b, 1024 + std::uint64_t(nsymbt), n, dtype, big, raw, path);
  if (axes[0] == 0 && axes[1] == 1 && axes[2] == 2) {
    v.grid.values.swap(raw);
  } else {
    v.grid.values.resize(n);
    for (int s = 0; s < ns; ++s)
      for (int r = 0; r < nr; ++r)
        for (int c = 0; c < nc; ++c) {
          int ijk[3];
          ijk[axes[0]] = c;
          ijk[axes[1]] = r;
          ijk[axes[2]] = s;
          v.grid.values[v.grid.index(ijk[0], ijk[1], ijk[2])] = raw[std::size_t(c) + std::size_t(nc) * (r + std::size_t(nr) * s)];
        }
  }
  return v;
}

}  // namespace gamer
