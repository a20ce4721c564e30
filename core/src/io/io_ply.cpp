// PLY reader and writer. Format: Greg Turk, "The PLY Polygon File Format" (1994) and the type names
// of later PLY libraries (int8/uint8/.../float64): a text header "ply", "format <ascii|
// binary_little_endian|binary_big_endian> 1.0", "element <name> <count>", "property <type> <name>",
// "property list <count type> <item type> <name>", "end_header", then the elements in header order.
// Read: element "vertex" (x, y, z of any numeric type), element "face" (list vertex_indices or
// vertex_index) and, as markers, an integer face property named marker, markers, label or labels.
// Every other element and property is skipped by its type.
#include <algorithm>
#include <istream>
#include <ostream>

#include "io/io_scan.h"

namespace gamer {
using namespace io_detail;

namespace {

enum class PType { i8, u8, i16, u16, i32, u32, f32, f64 };

bool ptype_from_name(std::string_view n, PType& t) {
  struct Entry {
    const char* name;
    PType type;
  };
  static const Entry table[] = {{"char", PType::i8},     {"int8", PType::i8},     {"uchar", PType::u8},
                                {"uint8", PType::u8},    {"short", PType::i16},   {"int16", PType::i16},
                                {"ushort", PType::u16},  {"uint16", PType::u16},  {"int", PType::i32},
                                {"int32", PType::i32},   {"uint", PType::u32},    {"uint32", PType::u32},
                                {"float", PType::f32},   {"float32", PType::f32}, {"double", PType::f64},
                                {"float64", PType::f64}};
  for (const Entry& e : table)
    if (n == e.name) {
      t = e.type;
      return true;
    }
  return false;
}

std::size_t ptype_size(PType t) {
  switch (t) {
    case PType::i8:
    case PType::u8: return 1;
    case PType::i16:
    case PType::u16: return 2;
    case PType::i32:
    case PType::u32:
    case PType::f32: return 4;
    case PType::f64: return 8;
  }
  return 1;
}
bool ptype_is_integer(PType t) { return t != PType::f32 && t != PType::f64; }

struct Prop {
  std::string name;
  bool is_list = false;
  PType count_type = PType::u8;
  PType type = PType::f32;
};
struct Elem {
  std::string name;
  std::uint64_t count = 0;
  std::uint64_t line = 0;  // header line
  std::vector<Prop> props;
};

enum class Encoding { ascii, little, big };

// Binary value as double / int64 (exact for every integer type).
inline double load_double(const char* p, PType t, bool swap) {
  switch (t) {
    case PType::i8: return static_cast<double>(static_cast<std::int8_t>(*p));
    case PType::u8: return static_cast<double>(static_cast<std::uint8_t>(*p));
    case PType::i16: return load_scalar<std::int16_t>(p, swap);
    case PType::u16: return load_scalar<std::uint16_t>(p, swap);
    case PType::i32: return load_scalar<std::int32_t>(p, swap);
    case PType::u32: return load_scalar<std::uint32_t>(p, swap);
    case PType::f32: return static_cast<double>(load_scalar<float>(p, swap));
    case PType::f64: return load_scalar<double>(p, swap);
  }
  return 0;
}
inline std::int64_t load_int(const char* p, PType t, bool swap) {
  switch (t) {
    case PType::i8: return static_cast<std::int8_t>(*p);
    case PType::u8: return static_cast<std::uint8_t>(*p);
    case PType::i16: return load_scalar<std::int16_t>(p, swap);
    case PType::u16: return load_scalar<std::uint16_t>(p, swap);
    case PType::i32: return load_scalar<std::int32_t>(p, swap);
    case PType::u32: return load_scalar<std::uint32_t>(p, swap);
    default: return 0;  // float types are never read as integers
  }
}

bool is_marker_name(const std::string& n) {
  return n == "marker" || n == "markers" || n == "label" || n == "labels";
}

class PlyReader {
 public:
  PlyReader(const char* data, std::size_t size, const std::string& name, ReadReport& report)
      : data_(data), size_(size), name_(name), report_(report) {}

  SurfaceArrays read() {
    report_ = ReadReport{};
    report_.format = "ply";
    parse_header();
    SurfaceArrays mesh;
    locate();
    if (encoding_ == Encoding::ascii) {
      require_text(data_ + body_, size_ - body_, name_, "ASCII PLY");
      read_ascii(mesh);
    } else {
      read_binary(mesh);
    }
    if (!have_marker_) mesh.markers.clear();
    report_.input_vertices = mesh.vertices.size();
    return mesh;
  }

 private:
  [[noreturn]] void fail_header(std::uint64_t line, const std::string& msg) const {
    throw FileError(name_, line, msg);
  }
  [[noreturn]] void fail_binary(std::size_t offset, const std::string& msg) const {
    throw FileError(name_, 0, "at byte offset " + std::to_string(offset) + ": " + msg);
  }

  void parse_header() {
    TextScanner s(data_, size_, name_, 0);
    std::string_view magic = s.token();
    if (magic != "ply") {
      s.expected("'ply' as the first line of a PLY file", magic);
    }
    if (!s.at_eol()) s.expected("the end of the 'ply' line", s.token());
    s.next_line();
    bool have_format = false;
    for (;;) {
      if (s.eof()) s.missing_record("'end_header' (the PLY header is not terminated)");
      const std::uint64_t line = s.line();
      std::string_view kw = s.token();
      if (kw.empty()) {  // blank header line
        s.next_line();
        continue;
      }
      if (kw == "end_header") {
        if (!s.at_eol()) s.expected("the end of the 'end_header' line", s.token());
        // the data start right after the newline ending this line
        const char* p = s.pos();
        const char* end = data_ + size_;
        while (p < end && *p != '\n') ++p;
        body_ = static_cast<std::size_t>(p - data_) + (p < end ? 1 : 0);
        body_line_ = line + 1;
        break;
      }
      if (kw == "comment" || kw == "obj_info") {
        s.next_line();
        continue;
      }
      if (kw == "format") {
        std::string_view enc = s.token();
        std::string_view ver = s.token();
        if (enc == "ascii") encoding_ = Encoding::ascii;
        else if (enc == "binary_little_endian") encoding_ = Encoding::little;
        else if (enc == "binary_big_endian") encoding_ = Encoding::big;
        else s.expected("ascii, binary_little_endian or binary_big_endian", enc);
        if (ver != "1.0" && ver != "1") s.expected("format version 1.0", ver);
        have_format = true;
      } else if (kw == "element") {
        Elem e;
        std::string_view n = s.token();
        if (n.empty()) s.expected("an element name", n);
        std::string_view c = s.token();
        std::int64_t count;
        if (!parse_int64(c, count) || count < 0) s.expected("the element count (a non-negative integer)", c);
        e.name.assign(n.data(), n.size());
        e.count = static_cast<std::uint64_t>(count);
        e.line = line;
        elems_.push_back(std::move(e));
      } else if (kw == "property") {
        if (elems_.empty()) s.fail("'property' before any 'element'");
        Prop p;
        std::string_view t = s.token();
        if (t == "list") {
          p.is_list = true;
          std::string_view ct = s.token();
          if (!ptype_from_name(ct, p.count_type) || !ptype_is_integer(p.count_type))
            s.expected("an integer list count type (uchar, int, ...)", ct);
          t = s.token();
        }
        if (!ptype_from_name(t, p.type)) s.expected("a property type (char, uchar, short, ushort, int, uint, float, double)", t);
        std::string_view n = s.token();
        if (n.empty()) s.expected("a property name", n);
        p.name.assign(n.data(), n.size());
        elems_.back().props.push_back(std::move(p));
      } else {
        s.expected("a PLY header line (format, element, property, comment, end_header)", kw);
      }
      if (!s.at_eol()) s.expected("the end of the header line", s.token());
      s.next_line();
    }
    if (!have_format) fail_header(body_line_ - 1, "the PLY header has no 'format' line");
    report_.encoding = encoding_ == Encoding::ascii ? "ascii"
                       : encoding_ == Encoding::little ? "binary_little_endian" : "binary_big_endian";
  }

  // Finds the vertex and face elements and the properties we read.
  void locate() {
    for (std::size_t i = 0; i < elems_.size(); ++i) {
      const Elem& e = elems_[i];
      if (e.name == "vertex" && vertex_ < 0) vertex_ = static_cast<int>(i);
      else if (e.name == "face" && face_ < 0) face_ = static_cast<int>(i);
      else report_.notes.push_back("element '" + e.name + "' (" + std::to_string(e.count) + ") skipped");
    }
    if (vertex_ < 0) fail_header(body_line_ - 1, "the PLY header has no 'vertex' element");
    if (face_ < 0) fail_header(body_line_ - 1, "the PLY header has no 'face' element (not a surface mesh)");
    const Elem& v = elems_[vertex_];
    if (v.count > kInvalidIndex) fail_header(v.line, "vertex count " + std::to_string(v.count) + " is larger than GAMer supports");
    std::vector<std::string> ignored;
    for (std::size_t j = 0; j < v.props.size(); ++j) {
      const Prop& p = v.props[j];
      int* slot = p.name == "x" ? &xyz_[0] : p.name == "y" ? &xyz_[1] : p.name == "z" ? &xyz_[2] : nullptr;
      if (slot && !p.is_list && *slot < 0) *slot = static_cast<int>(j);
      else ignored.push_back(p.name);
    }
    for (int k = 0; k < 3; ++k)
      if (xyz_[k] < 0)
        fail_header(v.line, std::string("element 'vertex' has no scalar property '") + "xyz"[k] + "'");
    if (!ignored.empty()) {
      std::string n = "vertex properties ignored:";
      for (const auto& s : ignored) n += " " + s;
      report_.notes.push_back(n);
    }
    const Elem& f = elems_[face_];
    ignored.clear();
    for (std::size_t j = 0; j < f.props.size(); ++j) {
      const Prop& p = f.props[j];
      if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index") && indices_ < 0) {
        if (!ptype_is_integer(p.type))
          fail_header(f.line, "face property '" + p.name + "' has a floating-point item type (need an integer type)");
        indices_ = static_cast<int>(j);
      } else if (!p.is_list && is_marker_name(p.name) && marker_ < 0 && ptype_is_integer(p.type)) {
        marker_ = static_cast<int>(j);
      } else {
        ignored.push_back(p.name);
      }
    }
    if (indices_ < 0) fail_header(f.line, "element 'face' has no list property 'vertex_indices'");
    if (marker_ >= 0) {
      have_marker_ = true;
      report_.marker_property = f.props[marker_].name;
    }
    if (!ignored.empty()) {
      std::string n = "face properties ignored:";
      for (const auto& s : ignored) n += " " + s;
      report_.notes.push_back(n);
    }
  }

  void check_index(std::int64_t v, std::size_t face, std::uint64_t line, std::size_t offset) const {
    const std::int64_t nv = static_cast<std::int64_t>(elems_[vertex_].count);
    if (v >= 0 && v < nv) return;
    std::string msg = "face " + std::to_string(face + 1) + ": vertex index " + std::to_string(v) +
                      " out of range (the file has " + std::to_string(nv) + " vertices, 0-based indices)";
    if (line) throw FileError(name_, line, msg);
    fail_binary(offset, msg);
  }
  int to_marker(std::int64_t v, std::size_t face, std::uint64_t line, std::size_t offset) const {
    if (v >= std::numeric_limits<int>::min() && v <= std::numeric_limits<int>::max()) return static_cast<int>(v);
    std::string msg = "face " + std::to_string(face + 1) + ": marker " + std::to_string(v) + " does not fit in an int";
    if (line) throw FileError(name_, line, msg);
    fail_binary(offset, msg);
  }

  // ---------------------------------------------------------------- ASCII
  void read_ascii(SurfaceArrays& mesh) {
    TextScanner s(data_ + body_, size_ - body_, name_, 0);
    // line numbers continue from the header
    line_offset_ = body_line_ - 1;
    FaceSink sink(mesh, report_, true);
    std::vector<Index> poly;
    for (std::size_t ei = 0; ei < elems_.size(); ++ei) {
      const Elem& e = elems_[ei];
      if (e.props.empty()) continue;
      const bool is_v = static_cast<int>(ei) == vertex_, is_f = static_cast<int>(ei) == face_;
      const std::size_t cap = s.remaining() / (2 * e.props.size()) + 1;
      if (is_v) mesh.vertices.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(e.count, cap)));
      if (is_f) mesh.faces.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(e.count, cap)));
      for (std::uint64_t i = 0; i < e.count; ++i) {
        s.skip_space();
        if (s.eof())
          fail_line(s.eof_line() + line_offset_, "expected " + e.name + " " + std::to_string(i + 1) + " of " +
                                      std::to_string(e.count) + ", found end of file");
        const std::uint64_t line = s.line() + line_offset_;
        double xyz[3] = {0, 0, 0};
        int marker = kUnmarked;
        poly.clear();
        for (std::size_t pj = 0; pj < e.props.size(); ++pj) {
          const Prop& p = e.props[pj];
          if (p.is_list) {
            std::int64_t k = ascii_int(s, [&] { return "the item count of list '" + p.name + "' of " + e.name + " " + std::to_string(i + 1); });
            if (k < 0) fail_line(s.line() + line_offset_, "negative list count in " + e.name + " " + std::to_string(i + 1));
            const bool want = is_f && static_cast<int>(pj) == indices_;
            for (std::int64_t j = 0; j < k; ++j) {
              if (want) {
                std::int64_t v = ascii_int(s, [&] { return "vertex index " + std::to_string(j + 1) + " of face " + std::to_string(i + 1); });
                check_index(v, static_cast<std::size_t>(i), s.line() + line_offset_, 0);
                poly.push_back(static_cast<Index>(v));
              } else {
                ascii_number(s, p, e, i);
              }
            }
          } else if (is_v && (static_cast<int>(pj) == xyz_[0] || static_cast<int>(pj) == xyz_[1] ||
                              static_cast<int>(pj) == xyz_[2])) {
            double v = ascii_number(s, p, e, i);
            xyz[static_cast<int>(pj) == xyz_[0] ? 0 : static_cast<int>(pj) == xyz_[1] ? 1 : 2] = v;
          } else if (is_f && static_cast<int>(pj) == marker_) {
            std::int64_t v = ascii_int(s, [&] { return "the " + p.name + " of face " + std::to_string(i + 1); });
            marker = to_marker(v, static_cast<std::size_t>(i), s.line() + line_offset_, 0);
          } else {
            ascii_number(s, p, e, i);
          }
        }
        if (is_v) {
          if (!finite3(xyz[0], xyz[1], xyz[2]))
            fail_line(line, "vertex " + std::to_string(i + 1) + " has a non-finite coordinate");
          mesh.vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
        } else if (is_f) {
          sink.add(poly.data(), poly.size(), marker, line, static_cast<std::size_t>(i));
        }
      }
    }
  }
  [[noreturn]] void fail_line(std::uint64_t line, const std::string& msg) const { throw FileError(name_, line, msg); }
  template <class What>
  std::int64_t ascii_int(TextScanner& s, What&& what) {
    std::string_view t = s.any_token();
    std::int64_t v;
    if (t.empty() || !parse_int64(t, v))
      fail_line((t.empty() ? s.eof_line() : s.line()) + line_offset_,
                "expected " + what() + " (an integer), found " + describe_token(t, s.eof()));
    return v;
  }
  double ascii_number(TextScanner& s, const Prop& p, const Elem& e, std::uint64_t i) {
    std::string_view t = s.any_token();
    double v;
    if (t.empty() || !parse_double(t, v))
      fail_line((t.empty() ? s.eof_line() : s.line()) + line_offset_,
                "expected property '" + p.name + "' of " + e.name + " " + std::to_string(i + 1) +
                    " (a number), found " + describe_token(t, s.eof()));
    return v;
  }

  // ---------------------------------------------------------------- binary
  void read_binary(SurfaceArrays& mesh) {
    const bool swap = (encoding_ == Encoding::little) != host_is_little_endian();
    const char* const base = data_;
    const char* p = data_ + body_;
    const char* const end = data_ + size_;
    FaceSink sink(mesh, report_, true);
    std::vector<Index> poly;
    for (std::size_t ei = 0; ei < elems_.size(); ++ei) {
      const Elem& e = elems_[ei];
      if (e.props.empty() || e.count == 0) continue;
      // every instance needs at least this many bytes: reject absurd counts before allocating
      std::size_t min_bytes = 0;
      bool fixed = true;
      for (const Prop& pr : e.props) {
        min_bytes += pr.is_list ? ptype_size(pr.count_type) : ptype_size(pr.type);
        fixed = fixed && !pr.is_list;
      }
      const std::size_t left = static_cast<std::size_t>(end - p);
      if (e.count > left / min_bytes)
        fail_binary(static_cast<std::size_t>(p - base),
                    "element '" + e.name + "' declares " + std::to_string(e.count) + " entries of at least " +
                        std::to_string(min_bytes) + " bytes, but only " + std::to_string(left) +
                        " bytes are left in the file");
      const bool is_v = static_cast<int>(ei) == vertex_, is_f = static_cast<int>(ei) == face_;
      if (!is_v && !is_f && fixed) {  // skip in one step
        p += e.count * min_bytes;
        continue;
      }
      if (is_v && fixed) {  // fast path: fixed stride
        std::size_t off[3] = {0, 0, 0}, o = 0;
        for (std::size_t pj = 0; pj < e.props.size(); ++pj) {
          for (int k = 0; k < 3; ++k)
            if (static_cast<int>(pj) == xyz_[k]) off[k] = o;
          o += ptype_size(e.props[pj].type);
        }
        const PType tx = e.props[xyz_[0]].type, ty = e.props[xyz_[1]].type, tz = e.props[xyz_[2]].type;
        mesh.vertices.resize(e.count);
        for (std::uint64_t i = 0; i < e.count; ++i, p += min_bytes) {
          double x = load_double(p + off[0], tx, swap), y = load_double(p + off[1], ty, swap),
                 z = load_double(p + off[2], tz, swap);
          if (!finite3(x, y, z))
            fail_binary(static_cast<std::size_t>(p - base), "vertex " + std::to_string(i + 1) + " has a non-finite coordinate");
          mesh.vertices[i] = Vec3(x, y, z);
        }
        continue;
      }
      if (is_f) {  // reserve for triangles only as many as the bytes left can hold
        const Prop& ip = e.props[indices_];
        const std::size_t tri_bytes = min_bytes + 3 * ptype_size(ip.type);
        mesh.faces.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(e.count, left / tri_bytes + 1)));
      }
      for (std::uint64_t i = 0; i < e.count; ++i) {
        const char* const start = p;
        double xyz[3] = {0, 0, 0};
        int marker = kUnmarked;
        poly.clear();
        for (std::size_t pj = 0; pj < e.props.size(); ++pj) {
          const Prop& pr = e.props[pj];
          if (pr.is_list) {
            const std::size_t cs = ptype_size(pr.count_type), is = ptype_size(pr.type);
            if (static_cast<std::size_t>(end - p) < cs) truncated(p, e, i);
            std::int64_t k = load_int(p, pr.count_type, swap);
            if (k < 0) fail_binary(static_cast<std::size_t>(p - base), "negative list count in " + e.name + " " + std::to_string(i + 1));
            p += cs;
            if (static_cast<std::uint64_t>(k) > static_cast<std::size_t>(end - p) / is) truncated(p, e, i);
            if (is_f && static_cast<int>(pj) == indices_) {
              for (std::int64_t j = 0; j < k; ++j, p += is) {
                std::int64_t v = load_int(p, pr.type, swap);
                check_index(v, static_cast<std::size_t>(i), 0, static_cast<std::size_t>(p - base));
                poly.push_back(static_cast<Index>(v));
              }
            } else {
              p += static_cast<std::size_t>(k) * is;
            }
          } else {
            const std::size_t sz = ptype_size(pr.type);
            if (static_cast<std::size_t>(end - p) < sz) truncated(p, e, i);
            if (is_v) {
              for (int k = 0; k < 3; ++k)
                if (static_cast<int>(pj) == xyz_[k]) xyz[k] = load_double(p, pr.type, swap);
            } else if (is_f && static_cast<int>(pj) == marker_) {
              marker = to_marker(load_int(p, pr.type, swap), static_cast<std::size_t>(i), 0, static_cast<std::size_t>(p - base));
            }
            p += sz;
          }
        }
        if (is_v) {
          if (!finite3(xyz[0], xyz[1], xyz[2]))
            fail_binary(static_cast<std::size_t>(start - base), "vertex " + std::to_string(i + 1) + " has a non-finite coordinate");
          mesh.vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
        } else if (is_f) {
          sink.add(poly.data(), poly.size(), marker, 0, static_cast<std::size_t>(i));
        }
      }
    }
    if (p < end) report_.notes.push_back(std::to_string(end - p) + " bytes after the last element ignored");
  }
  [[noreturn]] void truncated(const char* p, const Elem& e, std::uint64_t i) const {
    fail_binary(static_cast<std::size_t>(p - data_), "expected " + e.name + " " + std::to_string(i + 1) + " of " +
                                                          std::to_string(e.count) + ", found end of file (truncated)");
  }

  const char* data_;
  std::size_t size_;
  const std::string& name_;
  ReadReport& report_;
  Encoding encoding_ = Encoding::ascii;
  std::vector<Elem> elems_;
  std::size_t body_ = 0;
  std::uint64_t body_line_ = 1;
  std::uint64_t line_offset_ = 0;
  int vertex_ = -1, face_ = -1, xyz_[3] = {-1, -1, -1}, indices_ = -1, marker_ = -1;
  bool have_marker_ = false;
};

}  // namespace

SurfaceArrays read_ply_buffer(const char* data, std::size_t size, const std::string& name,
                              ReadReport* report_out) {
  ReadReport local;
  ReadReport& report = report_out ? *report_out : local;
  PlyReader reader(data, size, name, report);
  return reader.read();
}

SurfaceArrays read_ply(std::istream& in, const std::string& name, ReadReport* report) {
  std::string data = read_stream(in, name);
  return read_ply_buffer(data.data(), data.size(), name, report);
}

void write_ply(std::ostream& out, const SurfaceArrays& mesh, const std::string& name, bool binary) {
  check_writable(mesh, name);
  const bool markers = !mesh.markers.empty();
  std::string buf;
  buf.reserve(256 + mesh.vertices.size() * (binary ? 24 : 60) + mesh.faces.size() * (binary ? 17 : 30));
  buf += "ply\nformat ";
  buf += binary ? "binary_little_endian" : "ascii";
  buf += " 1.0\ncomment written by GAMer\nelement vertex ";
  append_uint(buf, mesh.vertices.size());
  buf += "\nproperty double x\nproperty double y\nproperty double z\nelement face ";
  append_uint(buf, mesh.faces.size());
  buf += "\nproperty list uchar int vertex_indices\n";
  if (markers) buf += "property int marker\n";
  buf += "end_header\n";
  if (binary) {
    const bool swap = !host_is_little_endian();
    for (const Vec3& p : mesh.vertices) {
      store_scalar<double>(buf, p.x(), swap);
      store_scalar<double>(buf, p.y(), swap);
      store_scalar<double>(buf, p.z(), swap);
    }
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      buf += static_cast<char>(3);
      for (int k = 0; k < 3; ++k) store_scalar<std::int32_t>(buf, static_cast<std::int32_t>(mesh.faces[f][k]), swap);
      if (markers) store_scalar<std::int32_t>(buf, mesh.markers[f], swap);
    }
  } else {
    for (const Vec3& p : mesh.vertices) {
      append_xyz(buf, p);
      buf += '\n';
    }
    for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
      buf += "3 ";
      append_uint(buf, mesh.faces[f][0]);
      buf += ' ';
      append_uint(buf, mesh.faces[f][1]);
      buf += ' ';
      append_uint(buf, mesh.faces[f][2]);
      if (markers) {
        buf += ' ';
        append_int(buf, mesh.markers[f]);
      }
      buf += '\n';
    }
  }
  write_all(out, buf, name);
}

}  // namespace gamer
