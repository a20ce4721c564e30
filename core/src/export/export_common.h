#pragma once
// Helpers shared by the export_*.cpp writers (not part of the public API).
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <unordered_map>

#include "gamer/error.h"
#include "gamer/mesh/mesh_arrays.h"

namespace gamer::detail {

// Buffered writer on a FILE*, throwing FileError on failure.
class TextOut {
 public:
  explicit TextOut(const std::string& path) : path_(path), f_(std::fopen(path.c_str(), "wb")) {
    if (!f_) throw FileError(path, 0, std::string("cannot open for writing: ") + std::strerror(errno));
    buf_.reserve(1 << 16);
  }
  ~TextOut() {
    if (f_) std::fclose(f_);
  }
  TextOut& operator<<(const std::string& s) {
    buf_ += s;
    maybe_flush();
    return *this;
  }
  TextOut& operator<<(const char* s) {
    buf_ += s;
    maybe_flush();
    return *this;
  }
  TextOut& operator<<(char c) {
    buf_ += c;
    return *this;
  }
  // Shortest decimal that reads back to the same double.
  TextOut& real(double x) {
    char tmp[32];
    auto res = std::to_chars(tmp, tmp + sizeof tmp, x);
    buf_.append(tmp, res.ptr);
    maybe_flush();
    return *this;
  }
  template <class Int>
  TextOut& integer(Int x) {
    char tmp[24];
    auto res = std::to_chars(tmp, tmp + sizeof tmp, x);
    buf_.append(tmp, res.ptr);
    return *this;
  }
  void close() {
    flush();
    if (std::fclose(f_) != 0) {
      f_ = nullptr;
      throw FileError(path_, 0, std::string("cannot write: ") + std::strerror(errno));
    }
    f_ = nullptr;
  }

 private:
  void maybe_flush() {
    if (buf_.size() > (1 << 16)) flush();
  }
  void flush() {
    if (!buf_.empty() && std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size())
      throw FileError(path_, 0, std::string("cannot write: ") + std::strerror(errno));
    buf_.clear();
  }
  std::string path_;
  std::FILE* f_;
  std::string buf_;
};

inline void check_mesh(const std::string& path, const TetArrays& m) {
  if (!m.cell_markers.empty() && m.cell_markers.size() != m.cells.size())
    throw FileError(path, 0, "cell_markers has " + std::to_string(m.cell_markers.size()) + " entries for " +
                                 std::to_string(m.cells.size()) + " cells");
  if (m.face_markers.size() != m.faces.size())
    throw FileError(path, 0, "face_markers has " + std::to_string(m.face_markers.size()) + " entries for " +
                                 std::to_string(m.faces.size()) + " faces");
  if (!m.vertex_markers.empty() && m.vertex_markers.size() != m.vertices.size())
    throw FileError(path, 0, "vertex_markers has " + std::to_string(m.vertex_markers.size()) + " entries for " +
                                 std::to_string(m.vertices.size()) + " vertices");
  for (std::size_t c = 0; c < m.cells.size(); ++c)
    for (Index v : m.cells[c])
      if (v >= m.vertices.size())
        throw FileError(path, 0, "cell " + std::to_string(c) + " refers to vertex " + std::to_string(v) + " of " +
                                     std::to_string(m.vertices.size()));
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    for (Index v : m.faces[f])
      if (v >= m.vertices.size())
        throw FileError(path, 0, "face " + std::to_string(f) + " refers to vertex " + std::to_string(v) + " of " +
                                     std::to_string(m.vertices.size()));
}

inline int cell_marker(const TetArrays& m, std::size_t c) { return m.cell_markers.empty() ? 0 : m.cell_markers[c]; }

// Path without its extension, and the file name part of a path.
inline std::string stem_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  return (dot == std::string::npos || (slash != std::string::npos && dot < slash)) ? path : path.substr(0, dot);
}
inline std::string basename_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

struct SortedTriHash {
  std::size_t operator()(const Triangle& t) const {
    return (std::size_t(t[0]) * 73856093u) ^ (std::size_t(t[1]) * 19349663u) ^ (std::size_t(t[2]) * 83492791u);
  }
};
inline Triangle sorted_triangle(Triangle t) {
  std::sort(t.begin(), t.end());
  return t;
}

}  // namespace gamer::detail
