// Shared helpers of the surface mesh readers and writers (see io_scan.h).
#include "io_scan.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <istream>
#include <ostream>
#include <sstream>
#include <array>

namespace gamer::io_detail {

std::string read_file(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw FileError(path, 0, "cannot read: is a directory");
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw FileError(path, 0, std::string("cannot open for reading: ") + std::strerror(errno));
  std::string data;
  if (S_ISREG(st.st_mode) && st.st_size > 0) data.reserve(static_cast<std::size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    std::size_t n = std::fread(buf, 1, sizeof(buf), f);
    data.append(buf, n);
    if (n < sizeof(buf)) break;
  }
  bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed) throw FileError(path, 0, "read error after " + std::to_string(data.size()) + " bytes");
  return data;
}

std::string read_stream(std::istream& in, const std::string& name) {
  std::string data;
  char buf[1 << 16];
  while (in) {
    in.read(buf, sizeof(buf));
    data.append(buf, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw FileError(name, 0, "read error after " + std::to_string(data.size()) + " bytes");
  return data;
}

void require_text(const char* data, std::size_t size, const std::string& name, const char* format) {
  const void* z = std::memchr(data, '\0', size);
  if (!z) return;
  std::size_t off = static_cast<std::size_t>(static_cast<const char*>(z) - data);
  std::uint64_t line = 1;
  for (std::size_t i = 0; i < off; ++i) line += data[i] == '\n';
  throw FileError(name, line,
                  "binary data (a zero byte at byte offset " + std::to_string(off) + ") in a text " +
                      format + " file");
}

std::string describe_token(std::string_view token, bool at_eof) {
  if (token.empty()) return at_eof ? "end of file" : "end of line";
  std::string s = "'";
  std::size_t n = 0;
  for (char c : token) {
    if (++n > 24) {
      s += "...";
      break;
    }
    unsigned char u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u < 0x7f) {
      s += c;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof(hex), "\\x%02x", u);
      s += hex;
    }
  }
  return s + "'";
}

bool parse_double(std::string_view t, double& value) {
  const char* b = t.data();
  const char* e = b + t.size();
  if (b < e && *b == '+') ++b;
  if (b == e) return false;
  auto r = std::from_chars(b, e, value, std::chars_format::general);
  if (r.ec == std::errc::result_out_of_range) {
    // under/overflow: from_chars leaves value unchanged; denormal-range values read as 0, huge as inf
    double probe = std::strtod(std::string(b, e).c_str(), nullptr);
    value = probe;
    return r.ptr == e;
  }
  return r.ec == std::errc() && r.ptr == e;
}

bool parse_int64(std::string_view t, std::int64_t& value) {
  const char* b = t.data();
  const char* e = b + t.size();
  if (b < e && *b == '+') ++b;
  if (b == e) return false;
  auto r = std::from_chars(b, e, value);
  return r.ec == std::errc() && r.ptr == e;
}

namespace {
std::uint64_t bits(double v) {
  if (v == 0.0) v = 0.0;  // -0.0 and 0.0 are the same coordinate
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof(b));
  return b;
}
std::uint64_t mix(std::uint64_t h) {  // splitmix64 finaliser
  h ^= h >> 30;
  h *= 0xbf58476d1ce4e5b9ull;
  h ^= h >> 27;
  h *= 0x94d049bb133111ebull;
  return h ^ (h >> 31);
}
}  // namespace

std::size_t weld_identical(const std::vector<Vec3>& points, std::vector<Vec3>& unique,
                           std::vector<Index>& remap) {
  // open addressing, linear probing, table of unique-vertex indices (power of two, load <= 0.5)
  std::size_t cap = 16;
  while (cap < 2 * points.size()) cap <<= 1;
  std::vector<Index> table(cap, kInvalidIndex);
  std::vector<std::array<std::uint64_t, 3>> keys;
  keys.reserve(points.size() / 2 + 16);
  unique.clear();
  unique.reserve(points.size() / 2 + 16);
  remap.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Vec3& p = points[i];
    const std::array<std::uint64_t, 3> k = {bits(p.x()), bits(p.y()), bits(p.z())};
    std::size_t h = static_cast<std::size_t>(mix(k[0] ^ mix(k[1] ^ mix(k[2])))) & (cap - 1);
    for (;;) {
      Index u = table[h];
      if (u == kInvalidIndex) {
        u = static_cast<Index>(unique.size());
        table[h] = u;
        unique.push_back(p);
        keys.push_back(k);
        remap[i] = u;
        break;
      }
      if (keys[u] == k) {
        remap[i] = u;
        break;
      }
      h = (h + 1) & (cap - 1);
    }
  }
  return points.size() - unique.size();
}

void check_writable(const SurfaceArrays& mesh, const std::string& name) {
  const std::size_t nv = mesh.vertices.size();
  if (nv > std::numeric_limits<std::uint32_t>::max())
    throw MeshError(name + ": too many vertices to write (" + std::to_string(nv) + ")");
  for (std::size_t i = 0; i < nv; ++i) {
    const Vec3& p = mesh.vertices[i];
    if (!finite3(p.x(), p.y(), p.z()))
      throw MeshError(name + ": vertex " + std::to_string(i) + " has a non-finite coordinate");
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (mesh.faces[f][k] >= nv)
        throw MeshError(name + ": face " + std::to_string(f) + " refers to vertex " +
                        std::to_string(mesh.faces[f][k]) + " but the mesh has " + std::to_string(nv) +
                        " vertices");
  if (!mesh.markers.empty() && mesh.markers.size() != mesh.faces.size())
    throw MeshError(name + ": " + std::to_string(mesh.markers.size()) + " markers for " +
                    std::to_string(mesh.faces.size()) + " faces (need one per face, or none)");
}

void write_all(std::ostream& out, const std::string& data, const std::string& name) {
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  if (!out) throw FileError(name, 0, "write failed");
}

}  // namespace gamer::io_detail
