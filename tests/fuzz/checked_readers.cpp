// The reader table and result invariants of checked_readers.h.
#include "checked_readers.h"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>

#include "gamer/error.h"
#include "gamer/io/io.h"
#include "gamer/molecules/molecule.h"
#include "gamer/volumes/volume.h"

namespace gamer::fuzz {

namespace {

void require(bool ok, const std::string& path, const std::string& what) {
  if (!ok) throw InvariantError(path + ": successful read, but " + what);
}

bool finite(const Vec3& p) { return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.z()); }

void check_surface(const SurfaceArrays& m, const std::string& path) {
  for (const Vec3& p : m.vertices) require(finite(p), path, "a vertex is not finite");
  for (const Triangle& t : m.faces) {
    for (int k = 0; k < 3; ++k) require(t[k] < m.vertices.size(), path, "a face index is out of range");
    require(t[0] != t[1] && t[1] != t[2] && t[0] != t[2], path, "a face repeats a vertex");
  }
  require(m.markers.empty() || m.markers.size() == m.faces.size(), path, "markers and faces differ in number");
}

void check_molecule(const Molecule& mol, const std::string& path) {
  for (const Atom& a : mol.atoms) {
    require(finite(a.position), path, "an atom position is not finite");
    require(std::isfinite(a.radius) && a.radius >= 0, path, "an atom radius is negative or not finite");
    require(std::isfinite(a.charge) && std::isfinite(a.occupancy), path, "a charge or occupancy is not finite");
    require(!a.element.empty() && !a.name.empty(), path, "an atom has no element or no name");
    require(a.line >= 1, path, "an atom has no line number");
  }
}

void check_volume(const Volume& v, const std::string& path) {
  std::uint64_t n = 1;
  for (int d : v.grid.dims) {
    require(d >= 1, path, "a dimension is below 1");
    require(n <= UINT64_MAX / std::uint64_t(d), path, "the sample count overflows");
    n *= std::uint64_t(d);
  }
  require(v.grid.values.size() == n, path, "the sample count differs from the dimensions");
  require(finite(v.grid.origin) && finite(v.grid.spacing), path, "the origin or spacing is not finite");
  require(v.grid.spacing.minCoeff() > 0, path, "a spacing is not positive");
}

std::uint64_t little(const std::string& b, std::size_t off, int bytes) {
  std::uint64_t v = 0;
  for (int k = bytes - 1; k >= 0; --k) v = (v << 8) | std::uint8_t(b[off + k]);
  return v;
}

Volume read_raw_with_prefix(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string prefix(raw_prefix_bytes, '\0');
  if (!in.read(&prefix[0], std::streamsize(prefix.size())))
    throw FileError(path, 0, "raw fuzz input shorter than its " + std::to_string(raw_prefix_bytes) + "-byte options");
  RawOptions o;
  for (int q = 0; q < 3; ++q) o.dims[q] = int(std::int32_t(std::uint32_t(little(prefix, 4 * q, 4))));
  const std::size_t t = std::uint8_t(prefix[12]);
  o.dtype = t < raw_dtypes().size() ? raw_dtypes()[t] : "complex64";
  o.big_endian = prefix[13] & 1;
  o.header_bytes = raw_prefix_bytes + little(prefix, 14, 8);  // wraps around on purpose
  return read_raw(path, o);
}

using Reader = std::function<void(const std::string&)>;

template <class Read>
Reader surface(Read read) {
  return [read](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    check_surface(read(in, path), path);
  };
}

const std::map<std::string, Reader>& readers() {
  static const std::map<std::string, Reader> table = {
      {"off", surface([](std::istream& in, const std::string& p) { return read_off(in, p); })},
      {"obj", surface([](std::istream& in, const std::string& p) { return read_obj(in, p); })},
      {"ply", surface([](std::istream& in, const std::string& p) { return read_ply(in, p); })},
      {"stl", surface([](std::istream& in, const std::string& p) { return read_stl(in, p); })},
      {"mesh", surface([](std::istream& in, const std::string& p) { return read_mesh(in, p); })},
      {"vtk", surface([](std::istream& in, const std::string& p) { return read_vtk(in, p); })},
      {"pdb", [](const std::string& p) { check_molecule(read_pdb(p), p); }},
      {"pqr", [](const std::string& p) { check_molecule(read_pqr(p), p); }},
      {"mmcif", [](const std::string& p) { check_molecule(read_mmcif(p), p); }},
      {"mrc", [](const std::string& p) { check_volume(read_mrc(p), p); }},
      {"tiff", [](const std::string& p) { check_volume(read_tiff(p), p); }},
      {"npy", [](const std::string& p) { check_volume(read_npy(p), p); }},
      {"raw", [](const std::string& p) { check_volume(read_raw_with_prefix(p), p); }},
  };
  return table;
}

}  // namespace

const std::vector<std::string>& raw_dtypes() {
  static const std::vector<std::string> names = {"uint8", "int8",    "uint16",  "int16",
                                                 "uint32", "int32", "float32", "float64"};
  return names;
}

const std::vector<std::string>& reader_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const auto& r : readers()) out.push_back(r.first);
    return out;
  }();
  return names;
}

void read_checked(const std::string& reader, const std::string& path) {
  const auto it = readers().find(reader);
  if (it == readers().end()) throw std::invalid_argument("unknown reader '" + reader + "'");
  it->second(path);
}

}  // namespace gamer::fuzz
