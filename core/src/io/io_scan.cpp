// Shared helpers of the surface mesh readers and writers (see io_scan.h).
#include "io/io_scan.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <istream>
#include <ostream>
#include <sstream>
#include <array>

namespace gamer::io_detail {

FileBuffer::~FileBuffer() {
  if (map_) ::munmap(map_, map_size_);
}

void load_file(const std::string& path, FileBuffer& out) {
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw FileError(path, 0, "cannot read: is a directory");
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw FileError(path, 0, std::string("cannot open for reading: ") + std::strerror(errno));
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0) {
    void* p = ::mmap(nullptr, static_cast<std::size_t>(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
    if (p != MAP_FAILED) {
      out.map_ = p;
      out.map_size_ = static_cast<std::size_t>(st.st_size);
      ::close(fd);
      return;
    }
  }
  // not mappable (pipe, special file): read it
  char buf[1 << 16];
  for (;;) {
    ssize_t n = ::read(fd, buf, sizeof(buf));
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw FileError(path, 0, "read error after " + std::to_string(out.text_.size()) + " bytes: " + std::strerror(err));
    }
    if (n == 0) break;
    out.text_.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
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

std::size_t hash3(const Vec3& p) {
  return static_cast<std::size_t>(mix(bits(p.x()) ^ mix(bits(p.y()) ^ mix(bits(p.z())))));
}
bool same_point(const Vec3& a, const Vec3& b) { return a.x() == b.x() && a.y() == b.y() && a.z() == b.z(); }

Welder::Welder(std::vector<Vec3>& unique, std::size_t expected_unique) : unique_(unique) {
  std::size_t cap = 16;
  while (cap < 2 * expected_unique) cap <<= 1;
  table_.assign(cap, kInvalidIndex);
  mask_ = cap - 1;
  for (std::size_t i = 0; i < unique_.size(); ++i) {  // already present vertices count as inserted
    std::size_t h = hash3(unique_[i]) & mask_;
    while (table_[h] != kInvalidIndex) h = (h + 1) & mask_;
    table_[h] = static_cast<Index>(i);
  }
}

void Welder::grow() {
  std::vector<Index> old;
  old.swap(table_);
  table_.assign(old.size() * 2, kInvalidIndex);
  mask_ = table_.size() - 1;
  for (Index u : old)
    if (u != kInvalidIndex) {
      std::size_t h = hash3(unique_[u]) & mask_;
      while (table_[h] != kInvalidIndex) h = (h + 1) & mask_;
      table_[h] = u;
    }
}

Index Welder::insert(const Vec3& p) {
  std::size_t h = hash3(p) & mask_;
  for (;;) {
    const Index u = table_[h];
    if (u == kInvalidIndex) break;
    if (same_point(unique_[u], p)) return u;  // NaN never reaches here: readers reject it first
    h = (h + 1) & mask_;
  }
  const Index u = static_cast<Index>(unique_.size());
  table_[h] = u;
  unique_.push_back(p);
  if (2 * unique_.size() > table_.size()) grow();
  return u;
}

std::size_t weld_identical(const std::vector<Vec3>& points, std::vector<Vec3>& unique,
                           std::vector<Index>& remap) {
  unique.clear();
  Welder w(unique, points.size() / 2);
  remap.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) remap[i] = w.insert(points[i]);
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
