// NumPy .npy and raw volume readers, and read_volume by extension.
#include <algorithm>
#include <regex>

#include "gamer/volumes/volume.h"
#include "volumes/volume_common.h"

namespace gamer {

Volume read_npy(const std::string& path) {
  using namespace detail;
  const auto b = read_bytes(path);
  if (b.size() < 10 || b[0] != 0x93 || std::memcmp(&b[1], "NUMPY", 5) != 0)
    throw FileError(path, 0, "not a .npy file (no \\x93NUMPY magic)");
  const int major = b[6];
  std::uint64_t hlen, hstart;
  if (major == 1) {
    hlen = get_uint(b, 8, 2, false, path);
    hstart = 10;
  } else if (major == 2 || major == 3) {
    hlen = get_uint(b, 8, 4, false, path);
    hstart = 12;
  } else {
    throw FileError(path, 0, ".npy format version " + std::to_string(major) + " is not supported (1, 2, 3)");
  }
  if (hstart + hlen > b.size()) throw FileError(path, 0, "truncated .npy header");
  // std::regex matches recursively, one stack frame per character: a long header would overflow the
  // stack. numpy.load refuses headers over 10000 bytes too (max_header_size).
  if (hlen > 10000)
    throw FileError(path, 0, ".npy header of " + std::to_string(hlen) +
                                 " bytes is longer than numpy's limit of 10000 (numpy.load refuses it too)");
  const std::string header(reinterpret_cast<const char*>(&b[hstart]), std::size_t(hlen));
  // Compiled once: compiling them took most of the time of reading a small file.
  static const std::regex descr_re(R"('descr'\s*:\s*'([<>|=])([a-z])(\d{1,2})')"),
      fortran_re(R"('fortran_order'\s*:\s*True)"), shape_re(R"('shape'\s*:\s*\(([^)]*)\))"), number(R"(\d+)");
  std::smatch m;
  if (!std::regex_search(header, m, descr_re)) throw FileError(path, 0, ".npy header has no 'descr': " + header);
  const char order = m[1].str()[0];
  const std::string kind = m[2].str();
  const int size = std::stoi(m[3].str());
  std::string dtype;
  if (kind == "b" && size == 1) dtype = "bool";
  else if (kind == "u" && (size == 1 || size == 2 || size == 4)) dtype = "uint" + std::to_string(8 * size);
  else if (kind == "i" && (size == 1 || size == 2 || size == 4)) dtype = "int" + std::to_string(8 * size);
  else if (kind == "f" && (size == 2 || size == 4 || size == 8)) dtype = "float" + std::to_string(8 * size);
  else throw FileError(path, 0, ".npy dtype '" + m[1].str() + kind + m[3].str() + "' is not supported");
  const bool fortran = std::regex_search(header, fortran_re);
  if (!std::regex_search(header, m, shape_re)) throw FileError(path, 0, ".npy header has no 'shape'");
  std::vector<std::uint64_t> shape;
  const std::string sh = m[1].str();
  for (std::sregex_iterator it(sh.begin(), sh.end(), number), end; it != end; ++it) {
    // more digits than any size has would overflow the conversion; sample_count rejects the size
    const std::string d = it->str();
    shape.push_back(d.size() > 18 ? UINT64_MAX : std::stoull(d));
  }
  if (shape.size() != 2 && shape.size() != 3)
    throw FileError(path, 0, ".npy array has " + std::to_string(shape.size()) + " dimensions; 2 or 3 expected");
  if (shape.size() == 2) shape.insert(shape.begin(), 1);
  Volume v;
  v.path = path;
  v.format = "npy";
  v.dtype = dtype;
  // C order a[k, j, i]: shape (nz, ny, nx). Fortran order stores a[k, j, i] with k fastest.
  if (shape[0] == 0 || shape[1] == 0 || shape[2] == 0) throw FileError(path, 0, ".npy array is empty");
  const std::size_t n = sample_count(shape[2], shape[1], shape[0], path);
  v.grid.dims = {int(shape[2]), int(shape[1]), int(shape[0])};
  std::vector<float> raw;
  convert_samples(b, hstart + hlen, n, dtype, order == '>', raw, path);
  if (!fortran) {
    v.grid.values.swap(raw);
  } else {
    v.grid.values.resize(raw.size());
    const std::size_t nx = v.grid.dims[0], ny = v.grid.dims[1], nz = v.grid.dims[2];
    for (std::size_t k = 0; k < nz; ++k)
      for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) v.grid.values[i + nx * (j + ny * k)] = raw[k + nz * (j + ny * i)];
  }
  return v;
}

Volume read_raw(const std::string& path, const RawOptions& o) {
  if (o.dims[0] < 1 || o.dims[1] < 1 || o.dims[2] < 1)
    throw FileError(path, 0, "raw volume needs positive dims (nx, ny, nz)");
  const auto b = detail::read_bytes(path);
  Volume v;
  v.path = path;
  v.format = "raw";
  v.dtype = o.dtype;
  v.grid.dims = o.dims;
  v.grid.spacing = o.spacing;
  v.grid.origin = o.origin;
  const std::size_t n = detail::sample_count(o.dims[0], o.dims[1], o.dims[2], path);
  detail::convert_samples(b, o.header_bytes, n, o.dtype, o.big_endian, v.grid.values, path);
  return v;
}

Volume read_volume(const std::string& path) {
  const auto dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == "mrc" || ext == "map" || ext == "ccp4" || ext == "rec" || ext == "st") return read_mrc(path);
  if (ext == "tif" || ext == "tiff") return read_tiff(path);
  if (ext == "npy") return read_npy(path);
  throw FileError(path, 0, "unknown volume file extension '." + ext +
                               "' (expected .mrc, .map, .ccp4, .rec, .st, .tif, .tiff or .npy; raw data: read_raw)");
}

}  // namespace gamer
