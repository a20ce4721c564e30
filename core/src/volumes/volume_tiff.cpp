// Baseline TIFF reader for multi-page stacks (uncompressed strips, one sample per pixel).
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "gamer/volumes/volume.h"
#include "volumes/volume_common.h"

namespace gamer {

namespace {
struct Ifd {
  std::map<int, std::vector<std::uint64_t>> ints;  // tag -> values (integer types)
  std::map<int, std::vector<double>> rationals;
  std::string description;
};
}  // namespace

Volume read_tiff(const std::string& path) {
  using namespace detail;
  const auto b = read_bytes(path);
  if (b.size() < 8) throw FileError(path, 0, "not a TIFF file (too short)");
  bool big;
  if (b[0] == 'I' && b[1] == 'I') big = false;
  else if (b[0] == 'M' && b[1] == 'M') big = true;
  else throw FileError(path, 0, "not a TIFF file (no II/MM byte-order mark)");
  const auto magic = get_uint(b, 2, 2, big, path);
  if (magic == 43) throw FileError(path, 0, "BigTIFF is not supported (only classic TIFF)");
  if (magic != 42) throw FileError(path, 0, "not a TIFF file (magic " + std::to_string(magic) + ")");
  std::uint64_t off = get_uint(b, 4, 4, big, path);
  std::vector<Ifd> pages;
  std::set<std::uint64_t> seen;  // IFD offsets: a chain that comes back to one would never end
  static const int type_size[] = {0, 1, 1, 2, 4, 8, 1, 1, 2, 4, 8, 4, 8};
  while (off != 0) {
    if (!seen.insert(off).second)
      throw FileError(path, 0, "IFD chain does not end: page " + std::to_string(pages.size()) +
                                   " points back to the IFD at offset " + std::to_string(off));
    const auto count = get_uint(b, off, 2, big, path);
    Ifd ifd;
    for (std::uint64_t e = 0; e < count; ++e) {
      const std::uint64_t entry = off + 2 + 12 * e;
      const int tag = int(get_uint(b, entry, 2, big, path));
      const int type = int(get_uint(b, entry + 2, 2, big, path));
      const std::uint64_t n = get_uint(b, entry + 4, 4, big, path);
      if (type < 1 || type > 12) continue;
      const std::uint64_t bytes = n * type_size[type];
      const std::uint64_t data = bytes <= 4 ? entry + 8 : get_uint(b, entry + 8, 4, big, path);
      if (data + bytes > b.size())
        throw FileError(path, 0, "TIFF tag " + std::to_string(tag) + " points past the end of the file (offset " +
                                     std::to_string(data) + ")");
      if (type == 2) {
        ifd.description.assign(reinterpret_cast<const char*>(&b[data]), std::size_t(n));
        if (tag != 270) ifd.description.clear();
      } else if (type == 5 || type == 10) {
        for (std::uint64_t k = 0; k < n; ++k) {
          const double num = double(get_uint(b, data + 8 * k, 4, big, path));
          const double den = double(get_uint(b, data + 8 * k + 4, 4, big, path));
          ifd.rationals[tag].push_back(den != 0 ? num / den : 0.0);
        }
      } else if (type == 3 || type == 4 || type == 1 || type == 8 || type == 9) {
        for (std::uint64_t k = 0; k < n; ++k)
          ifd.ints[tag].push_back(get_uint(b, data + k * type_size[type], type_size[type], big, path));
      }
    }
    pages.push_back(std::move(ifd));
    off = get_uint(b, off + 2 + 12 * count, 4, big, path);
  }
  if (pages.empty()) throw FileError(path, 0, "TIFF has no image");
  auto one = [&](const Ifd& f, int tag, std::uint64_t def, std::size_t page) -> std::uint64_t {
    auto it = f.ints.find(tag);
    if (it == f.ints.end() || it->second.empty()) {
      if (def == std::uint64_t(-1))
        throw FileError(path, 0, "page " + std::to_string(page) + ": missing TIFF tag " + std::to_string(tag));
      return def;
    }
    return it->second[0];
  };
  const Ifd& p0 = pages[0];
  const std::uint64_t width64 = one(p0, 256, std::uint64_t(-1), 0), height64 = one(p0, 257, std::uint64_t(-1), 0);
  sample_count(width64, height64, pages.size(), path);  // sizes that fit the grid
  const int width = int(width64), height = int(height64);
  if (one(p0, 259, 1, 0) != 1)
    throw FileError(path, 0, "page 0: TIFF compression " + std::to_string(one(p0, 259, 1, 0)) +
                                 " is not supported (only uncompressed, Compression = 1)");
  const int bits = int(one(p0, 258, 1, 0));
  const int format = int(one(p0, 339, 1, 0));  // 1 uint, 2 int, 3 float
  std::string dtype;
  if (format == 3 && bits == 32) dtype = "float32";
  else if (format == 3 && bits == 64) dtype = "float64";
  else if (format == 2 && bits == 8) dtype = "int8";
  else if (format == 2 && bits == 16) dtype = "int16";
  else if (format == 2 && bits == 32) dtype = "int32";
  else if (bits == 8) dtype = "uint8";
  else if (bits == 16) dtype = "uint16";
  else if (bits == 32) dtype = "uint32";
  else throw FileError(path, 0, "TIFF with " + std::to_string(bits) + " bits per sample is not supported (8, 16, 32)");
  Volume v;
  v.path = path;
  v.format = "tiff";
  v.dtype = dtype;
  v.grid.dims = {width, height, int(pages.size())};
  const std::size_t plane = std::size_t(width) * height;
  const int bytes_per = bits / 8;
  // Uncompressed: the file holds every sample. Checked before the allocation, which a corrupt size
  // would make huge.
  if (plane * pages.size() > b.size() / bytes_per)
    throw FileError(path, 0, std::to_string(width) + " x " + std::to_string(height) + " x " +
                                 std::to_string(pages.size()) + " samples of " + dtype + " need " +
                                 std::to_string(plane * pages.size() * bytes_per) + " bytes, file has " +
                                 std::to_string(b.size()));
  v.grid.values.resize(plane * pages.size());
  std::vector<float> tmp;
  for (std::size_t k = 0; k < pages.size(); ++k) {
    const Ifd& f = pages[k];
    const auto comp = one(f, 259, 1, k);
    if (comp != 1)
      throw FileError(path, 0, "page " + std::to_string(k) + ": TIFF compression " + std::to_string(comp) +
                                   " is not supported (only uncompressed, Compression = 1)");
    if (f.ints.count(322)) throw FileError(path, 0, "page " + std::to_string(k) + ": tiled TIFF is not supported (strips only)");
    if (one(f, 277, 1, k) != 1)
      throw FileError(path, 0, "page " + std::to_string(k) + ": " + std::to_string(one(f, 277, 1, k)) +
                                   " samples per pixel; only single-channel (grey) images are supported");
    if (one(f, 256, std::uint64_t(-1), k) != width64 || one(f, 257, std::uint64_t(-1), k) != height64 ||
        int(one(f, 258, 1, k)) != bits)
      throw FileError(path, 0, "page " + std::to_string(k) + " differs in size or bit depth from page 0");
    auto so = f.ints.find(273), sc = f.ints.find(279);
    if (so == f.ints.end() || sc == f.ints.end() || so->second.size() != sc->second.size())
      throw FileError(path, 0, "page " + std::to_string(k) + ": missing or inconsistent StripOffsets/StripByteCounts");
    const std::uint64_t rows_per = one(f, 278, std::uint64_t(height), k);
    std::size_t row = 0;
    for (std::size_t s = 0; s < so->second.size() && row < std::size_t(height); ++s) {
      const std::size_t rows = std::min<std::size_t>(rows_per, height - row);
      const std::size_t n = rows * width;
      if (sc->second[s] < n * bytes_per)
        throw FileError(path, 0, "page " + std::to_string(k) + ": strip " + std::to_string(s) + " has " +
                                     std::to_string(sc->second[s]) + " bytes, needs " + std::to_string(n * bytes_per));
      convert_samples(b, so->second[s], n, dtype, big, tmp, path);
      std::copy(tmp.begin(), tmp.end(), v.grid.values.begin() + k * plane + row * width);
      row += rows;
    }
    if (row < std::size_t(height)) throw FileError(path, 0, "page " + std::to_string(k) + ": strips cover only " + std::to_string(row) + " rows");
  }
  // Voxel size: resolution (pixels per unit) when ResolutionUnit is 1 (none; ImageJ), ImageJ spacing.
  const auto unit = one(p0, 296, 2, 0);
  auto rx = p0.rationals.find(282), ry = p0.rationals.find(283);
  if (unit == 1 && rx != p0.rationals.end() && ry != p0.rationals.end() && rx->second[0] > 0 && ry->second[0] > 0)
    v.grid.spacing = Vec3(1.0 / rx->second[0], 1.0 / ry->second[0], 1.0);
  std::istringstream desc(p0.description);
  for (std::string line; std::getline(desc, line);) {
    if (line.rfind("spacing=", 0) == 0) {
      const double z = std::atof(line.c_str() + 8);
      if (z > 0) v.grid.spacing.z() = z;
    } else if (line.rfind("unit=", 0) == 0) {
      v.unit = line.substr(5);
    }
  }
  return v;
}

}  // namespace gamer
