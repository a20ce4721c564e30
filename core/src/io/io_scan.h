#pragma once
// Private helpers shared by the surface readers and writers (io_off/obj/ply/stl.cpp): a line-aware
// text scanner over an in-memory buffer, number parsing with std::from_chars, binary loads with
// byte order, the face sink (degenerate-face dropping, fan triangulation) and number formatting.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iosfwd>
#include <string>
#include <string_view>
#include <vector>

#include "gamer/error.h"
#include "gamer/io/io.h"
#include "gamer/mesh/mesh_arrays.h"

namespace gamer::io_detail {

// A whole file in memory: mapped read-only when it is a regular file, else read into a string.
class FileBuffer {
 public:
  FileBuffer() = default;
  FileBuffer(const FileBuffer&) = delete;
  FileBuffer& operator=(const FileBuffer&) = delete;
  ~FileBuffer();
  const char* data() const { return map_ ? static_cast<const char*>(map_) : text_.data(); }
  std::size_t size() const { return map_ ? map_size_ : text_.size(); }

 private:
  friend void load_file(const std::string& path, FileBuffer& out);
  void* map_ = nullptr;
  std::size_t map_size_ = 0;
  std::string text_;
};
// FileError(path, 0, "cannot open ...") on failure.
void load_file(const std::string& path, FileBuffer& out);
std::string read_stream(std::istream& in, const std::string& name);

// Throws FileError if the buffer holds a NUL byte (a text format fed binary data).
void require_text(const char* data, std::size_t size, const std::string& name, const char* format);

// "'abc'" for a token (at most 24 characters, non-printable bytes as \xNN), or "end of line"/"end of file".
std::string describe_token(std::string_view token, bool at_eof);

// Parses the whole token; false if it is not a number of that kind (or out of range).
bool parse_double(std::string_view token, double& value);
bool parse_int64(std::string_view token, std::int64_t& value);

inline bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }

class TextScanner {
 public:
  TextScanner(const char* data, std::size_t size, const std::string& name, char comment = '#',
              bool continuation = false)
      : p_(data), begin_(data), end_(data + size), name_(name), comment_(comment),
        continuation_(continuation) {}

  const std::string& name() const { return name_; }
  std::uint64_t line() const { return line_; }
  bool eof() const { return p_ >= end_; }
  std::size_t offset() const { return static_cast<std::size_t>(p_ - begin_); }
  std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
  const char* pos() const { return p_; }

  // Spaces and tabs within the line (and "\<newline>" when continuation lines are on).
  void skip_blank() {
    for (;;) {
      while (p_ < end_ && is_blank(*p_)) ++p_;
      if (continuation_ && p_ < end_ && *p_ == '\\') {
        const char* q = p_ + 1;
        while (q < end_ && (*q == '\r' || *q == ' ' || *q == '\t')) ++q;
        if (q < end_ && *q == '\n') {
          p_ = q + 1;
          ++line_;
          continue;
        }
        if (q >= end_) {  // backslash at the very end of the file
          p_ = q;
          return;
        }
      }
      return;
    }
  }
  // True at the end of the line (newline, comment or end of file), after skipping blanks.
  bool at_eol() {
    skip_blank();
    return p_ >= end_ || *p_ == '\n' || (comment_ != 0 && *p_ == comment_);
  }
  // Moves past the next newline (the rest of the line, comments included, is skipped).
  void next_line() {
    for (;;) {
      const void* nl = std::memchr(p_, '\n', static_cast<std::size_t>(end_ - p_));
      if (!nl) {
        p_ = end_;
        return;
      }
      const char* q = static_cast<const char*>(nl);
      // a continued line ("\<newline>") goes on
      bool continued = false;
      if (continuation_) {
        const char* r = q;
        while (r > p_ && (r[-1] == '\r' || r[-1] == ' ' || r[-1] == '\t')) --r;
        continued = (r > p_ && r[-1] == '\\');
      }
      p_ = q + 1;
      ++line_;
      if (!continued) return;
    }
  }
  // Skips blanks, newlines and comments: positions at the next token or the end of the file.
  void skip_space() {
    for (;;) {
      skip_blank();
      if (p_ >= end_) return;
      if (*p_ == '\n') {
        ++p_;
        ++line_;
      } else if (comment_ != 0 && *p_ == comment_) {
        next_line();
      } else {
        return;
      }
    }
  }
  // The next token on this line (empty at the end of the line).
  std::string_view token() {
    if (at_eol()) return {};
    const char* s = p_;
    while (p_ < end_ && !is_blank(*p_) && *p_ != '\n' && !(comment_ != 0 && *p_ == comment_)) {
      if (continuation_ && *p_ == '\\') {
        const char* q = p_ + 1;
        while (q < end_ && (*q == '\r' || *q == ' ' || *q == '\t')) ++q;
        if (q >= end_ || *q == '\n') break;
      }
      ++p_;
    }
    return std::string_view(s, static_cast<std::size_t>(p_ - s));
  }
  // The next token, crossing newlines and comments (empty only at the end of the file).
  std::string_view any_token() {
    skip_space();
    return token();
  }
  // The rest of the line, blanks trimmed (comment excluded), without moving to the next line.
  std::string_view rest_of_line() {
    skip_blank();
    const char* s = p_;
    while (p_ < end_ && *p_ != '\n' && !(comment_ != 0 && *p_ == comment_)) ++p_;
    const char* e = p_;
    while (e > s && is_blank(e[-1])) --e;
    return std::string_view(s, static_cast<std::size_t>(e - s));
  }

  [[noreturn]] void fail(const std::string& message) const { throw FileError(name_, line_, message); }
  [[noreturn]] void fail_at(std::uint64_t line, const std::string& message) const {
    throw FileError(name_, line, message);
  }
  // "expected <what>, found <token>" at the current line.
  [[noreturn]] void expected(const std::string& what, std::string_view found) const {
    fail("expected " + what + ", found " + describe_token(found, p_ >= end_));
  }
  // At the end of the file where another record was due: names the line that record would be on.
  [[noreturn]] void missing_record(const std::string& what) const {
    fail_at(eof_line(), "expected " + what + ", found end of file");
  }
  // The line a record would start on once the end of the file is reached.
  std::uint64_t eof_line() const {
    return (end_ > begin_ && end_[-1] != '\n') ? line_ + 1 : line_;
  }

  // Reads a number token on this line / across lines, or fails with "expected <what>[ <n>]"
  // (the message is only built on failure: these sit in the inner loops).
  double line_double(std::string_view what, std::uint64_t n = 0) {
    std::string_view t = token();
    double v;
    if (t.empty() || !parse_double(t, v)) expected(numbered(what, n), t);
    return v;
  }
  std::int64_t line_int(std::string_view what, std::uint64_t n = 0) {
    std::string_view t = token();
    std::int64_t v;
    if (t.empty() || !parse_int64(t, v)) expected(numbered(what, n), t);
    return v;
  }
  double next_double(std::string_view what, std::uint64_t n = 0) {
    skip_space();
    return line_double(what, n);
  }
  std::int64_t next_int(std::string_view what, std::uint64_t n = 0) {
    skip_space();
    return line_int(what, n);
  }
  static std::string numbered(std::string_view what, std::uint64_t n) {
    std::string s(what);
    if (n) s += " " + std::to_string(n);
    return s;
  }

 private:
  const char* p_;
  const char* begin_;
  const char* end_;
  std::string name_;
  char comment_;
  bool continuation_;
  std::uint64_t line_ = 1;
};

// Collects faces: drops faces with < 3 distinct vertices, fan-triangulates polygons, counts both.
class FaceSink {
 public:
  FaceSink(SurfaceArrays& mesh, ReadReport& report, bool with_markers)
      : mesh_(mesh), report_(report), with_markers_(with_markers) {}
  // idx: k vertex indices (already range-checked), `line` 0 for binary, `record` 0-based face record.
  void add(const Index* idx, std::size_t k, int marker, std::uint64_t line, std::size_t record) {
    ++report_.input_faces;
    if (k == 3 && idx[0] != idx[1] && idx[1] != idx[2] && idx[0] != idx[2]) {  // the common case
      mesh_.faces.push_back({idx[0], idx[1], idx[2]});
      if (with_markers_) mesh_.markers.push_back(marker);
      return;
    }
    poly_.clear();
    for (std::size_t i = 0; i < k; ++i)
      if (poly_.empty() || poly_.back() != idx[i]) poly_.push_back(idx[i]);
    while (poly_.size() > 1 && poly_.back() == poly_.front()) poly_.pop_back();
    std::size_t distinct = poly_.size();
    if (distinct >= 3) {  // count distinct values (polygons are short)
      distinct = 0;
      for (std::size_t i = 0; i < poly_.size(); ++i) {
        bool seen = false;
        for (std::size_t j = 0; j < i && !seen; ++j) seen = poly_[j] == poly_[i];
        if (!seen) ++distinct;
      }
    }
    if (distinct < 3) {
      if (report_.degenerate_faces_dropped == 0) {
        report_.first_degenerate_line = line;
        report_.first_degenerate_face = record;
      }
      ++report_.degenerate_faces_dropped;
      return;
    }
    if (poly_.size() > 3) ++report_.polygons_triangulated;
    for (std::size_t i = 1; i + 1 < poly_.size(); ++i) {
      Index a = poly_[0], b = poly_[i], c = poly_[i + 1];
      if (a == b || b == c || a == c) {
        ++report_.degenerate_triangles_skipped;
        continue;
      }
      mesh_.faces.push_back({a, b, c});
      if (with_markers_) mesh_.markers.push_back(marker);
    }
  }

 private:
  SurfaceArrays& mesh_;
  ReadReport& report_;
  bool with_markers_;
  std::vector<Index> poly_;
};

// Incremental welding: insert(p) returns the index of the first vertex with p's coordinates
// (-0.0 == 0.0), appending p to `unique` if it is new. Open addressing, grows at load 1/2.
class Welder {
 public:
  explicit Welder(std::vector<Vec3>& unique, std::size_t expected_unique = 16);
  Index insert(const Vec3& p);

 private:
  void grow();
  std::vector<Vec3>& unique_;
  std::vector<Index> table_;
  std::size_t mask_ = 0;
};

// Merges vertices with identical coordinates (-0.0 == 0.0), in order of first appearance.
// `points` are the vertex records; `remap[i]` becomes the index of record i. Returns the merge count.
std::size_t weld_identical(const std::vector<Vec3>& points, std::vector<Vec3>& unique,
                           std::vector<Index>& remap);

// Byte order.
inline bool host_is_little_endian() {
  const std::uint16_t one = 1;
  unsigned char b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}
template <class T>
inline T load_scalar(const char* p, bool swap) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, p, sizeof(T));
  if (swap)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  T v;
  std::memcpy(&v, b, sizeof(T));
  return v;
}
template <class T>
inline void store_scalar(std::string& out, T v, bool swap) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (swap)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

// Shortest decimal form that reads back to the same double (at most 17 significant digits).
inline void append_double(std::string& out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, static_cast<std::size_t>(r.ptr - buf));
}
inline void append_uint(std::string& out, std::uint64_t v) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, static_cast<std::size_t>(r.ptr - buf));
}
// The report a reader fills: *out when the caller asked for one, else `local`; reset, with the
// reader's format.
inline ReadReport& start_report(ReadReport* out, ReadReport& local, const char* format) {
  ReadReport& report = out ? *out : local;
  report = ReadReport{};
  report.format = format;
  return report;
}

// "x y z": a point's coordinates, space-separated (the vertex row of every text writer).
inline void append_xyz(std::string& out, const Vec3& p) {
  append_double(out, p.x());
  out += ' ';
  append_double(out, p.y());
  out += ' ';
  append_double(out, p.z());
}
// "a b c": a triangle's vertex indices, space-separated.
inline void append_triangle(std::string& out, const Triangle& t) {
  append_uint(out, t[0]);
  out += ' ';
  append_uint(out, t[1]);
  out += ' ';
  append_uint(out, t[2]);
}
inline void append_int(std::string& out, std::int64_t v) {
  char buf[24];
  auto r = std::to_chars(buf, buf + sizeof(buf), v);
  out.append(buf, static_cast<std::size_t>(r.ptr - buf));
}

// Checks arrays before writing: indices in range, markers empty or one per face, finite coordinates.
void check_writable(const SurfaceArrays& mesh, const std::string& name);
// Writes `data` to the stream; FileError(name, 0, ...) if the stream fails.
void write_all(std::ostream& out, const std::string& data, const std::string& name);

// Non-finite coordinates are rejected by every reader.
inline bool finite3(double x, double y, double z) {
  return std::isfinite(x) && std::isfinite(y) && std::isfinite(z);
}

}  // namespace gamer::io_detail
