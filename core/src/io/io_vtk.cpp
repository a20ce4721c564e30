// VTK legacy POLYDATA reader and writer. Format: Kitware, "VTK File Formats" (legacy format section
// of the VTK User's Guide / vtk.org documentation): line 1 "# vtk DataFile Version x.y", line 2 a
// title, line 3 ASCII or BINARY, then "DATASET POLYDATA" and sections "POINTS n type",
// "VERTICES|LINES|POLYGONS|TRIANGLE_STRIPS n size" (classic cells "k i0 .. ik-1", size = total
// integers; or, from version 5.1, "n+1 size" followed by "OFFSETS type" and "CONNECTIVITY type"
// arrays), then POINT_DATA n / CELL_DATA n with SCALARS (+ LOOKUP_TABLE), LOOKUP_TABLE, COLOR_SCALARS,
// NORMALS, VECTORS, TENSORS, TEXTURE_COORDINATES and FIELD arrays. BINARY data is big-endian and
// follows the keyword line directly. Cell ids (what CELL_DATA is indexed by) run over VERTICES, then
// LINES, POLYGONS and TRIANGLE_STRIPS, whatever their order in the file.
// Surface faces are POLYGONS (fan-triangulated) and TRIANGLE_STRIPS (triangle i = (v_i, v_i+1, v_i+2),
// the odd ones reversed to keep the winding). VERTICES and LINES are skipped and counted. An integer,
// single-component CELL_DATA SCALARS or FIELD array whose name contains "marker" or "label" (any case)
// becomes the face markers. Everything else is read past and named in ReadReport::notes.
#include <istream>
#include <ostream>

#include "io/io_scan.h"

namespace gamer {
using namespace io_detail;

namespace {

enum class VType { Bit, I8, U8, I16, U16, I32, U32, I64, U64, F32, F64, Bad };

VType vtype(std::string_view t) {
  if (t == "bit") return VType::Bit;
  if (t == "char") return VType::I8;
  if (t == "unsigned_char") return VType::U8;
  if (t == "short") return VType::I16;
  if (t == "unsigned_short") return VType::U16;
  if (t == "int") return VType::I32;
  if (t == "unsigned_int") return VType::U32;
  if (t == "long" || t == "vtktypeint64" || t == "vtkIdType") return VType::I64;
  if (t == "unsigned_long" || t == "vtktypeuint64") return VType::U64;
  if (t == "float") return VType::F32;
  if (t == "double") return VType::F64;
  return VType::Bad;
}
std::size_t vsize(VType t) {
  switch (t) {
    case VType::I8: case VType::U8: return 1;
    case VType::I16: case VType::U16: return 2;
    case VType::I32: case VType::U32: case VType::F32: return 4;
    default: return 8;
  }
}
bool is_integer(VType t) { return t != VType::F32 && t != VType::F64 && t != VType::Bit && t != VType::Bad; }

std::uint64_t sat_mul(std::uint64_t a, std::uint64_t b) {
  return (b != 0 && a > UINT64_MAX / b) ? UINT64_MAX : a * b;
}

std::string lower(std::string_view s) {
  std::string r(s);
  for (char& c : r)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return r;
}
bool marker_name(std::string_view n) {
  std::string l = lower(n);
  return l.find("marker") != std::string::npos || l.find("label") != std::string::npos;
}

class Cursor {
 public:
  Cursor(const char* data, std::size_t size, const std::string& name) : b_(data), p_(data), e_(data + size), name_(&name) {}
  bool binary = false;
  bool eof() const { return p_ >= e_; }
  std::uint64_t line() const { return lines_valid_ ? line_ : 0; }
  std::size_t remaining() const { return static_cast<std::size_t>(e_ - p_); }

  void skip_ws() {
    while (p_ < e_ && (is_blank(*p_) || *p_ == '\n')) {
      if (*p_ == '\n') ++line_;
      ++p_;
    }
  }
  // A token on the current line (empty at its end).
  std::string_view token() {
    while (p_ < e_ && is_blank(*p_)) ++p_;
    const char* s = p_;
    while (p_ < e_ && !is_blank(*p_) && *p_ != '\n') ++p_;
    return std::string_view(s, static_cast<std::size_t>(p_ - s));
  }
  std::string_view word() {
    skip_ws();
    return token();
  }
  std::string_view rest_of_line() {
    const char* s = p_;
    while (p_ < e_ && *p_ != '\n') ++p_;
    const char* e = p_;
    while (e > s && is_blank(e[-1])) --e;
    return std::string_view(s, static_cast<std::size_t>(e - s));
  }
  void next_line() {
    rest_of_line();
    if (p_ < e_) ++p_, ++line_;
  }
  std::int64_t count(const std::string& what) {
    std::string_view t = token();
    std::int64_t v;
    if (t.empty() || !parse_int64(t, v) || v < 0) expected(what + " (a non-negative integer)", t);
    return v;
  }

  // Values of type `t`: n of them are due; fails if the file cannot hold them.
  void need(std::uint64_t n, VType t, const std::string& what) {
    if (t == VType::Bad) fail("unknown data type for " + what);
    if (t == VType::Bit) fail(what + ": data type 'bit' is not supported");
    if (binary) {
      if (n > remaining() / vsize(t))
        fail(what + ": " + std::to_string(n) + " values of " + std::to_string(vsize(t)) + " bytes due, only " +
             std::to_string(remaining()) + " bytes left in the file");
    } else if (n > remaining() / 2 + 1) {
      fail(what + ": " + std::to_string(n) + " values due, the rest of the file (" + std::to_string(remaining()) +
           " bytes) cannot hold them");
    }
  }
  double get_double(VType t, const char* what) {
    if (!binary) {
      std::string_view tok = word();
      double v;
      if (tok.empty() || !parse_double(tok, v)) expected(what, tok);
      return v;
    }
    const char* q = p_;
    p_ += vsize(t);
    switch (t) {
      case VType::F32: return load_scalar<float>(q, swap_);
      case VType::F64: return load_scalar<double>(q, swap_);
      case VType::I8: return static_cast<double>(static_cast<std::int8_t>(*q));
      case VType::U8: return static_cast<double>(static_cast<std::uint8_t>(*q));
      case VType::I16: return load_scalar<std::int16_t>(q, swap_);
      case VType::U16: return load_scalar<std::uint16_t>(q, swap_);
      case VType::I32: return load_scalar<std::int32_t>(q, swap_);
      case VType::U32: return load_scalar<std::uint32_t>(q, swap_);
      case VType::I64: return static_cast<double>(load_scalar<std::int64_t>(q, swap_));
      default: return static_cast<double>(load_scalar<std::uint64_t>(q, swap_));
    }
  }
  std::int64_t get_int(VType t, const char* what) {
    if (!binary) {
      std::string_view tok = word();
      std::int64_t v;
      if (tok.empty() || !parse_int64(tok, v)) expected(what, tok);
      return v;
    }
    const char* q = p_;
    p_ += vsize(t);
    switch (t) {
      case VType::I8: return static_cast<std::int8_t>(*q);
      case VType::U8: return static_cast<std::uint8_t>(*q);
      case VType::I16: return load_scalar<std::int16_t>(q, swap_);
      case VType::U16: return load_scalar<std::uint16_t>(q, swap_);
      case VType::I32: return load_scalar<std::int32_t>(q, swap_);
      case VType::U32: return load_scalar<std::uint32_t>(q, swap_);
      case VType::I64: return load_scalar<std::int64_t>(q, swap_);
      case VType::U64: {
        std::uint64_t u = load_scalar<std::uint64_t>(q, swap_);
        return u > static_cast<std::uint64_t>(INT64_MAX) ? -1 : static_cast<std::int64_t>(u);
      }
      default: {
        double d = t == VType::F32 ? load_scalar<float>(q, swap_) : load_scalar<double>(q, swap_);
        if (!(d == std::floor(d)) || std::fabs(d) > 9e15) fail(std::string("expected ") + what + ", found a non-integer");
        return static_cast<std::int64_t>(d);
      }
    }
  }
  void end_block() { lines_valid_ = lines_valid_ && !binary; }

  [[noreturn]] void fail(const std::string& message) const {
    if (binary && !lines_valid_)
      throw FileError(*name_, 0, message + " (at byte offset " + std::to_string(p_ - b_) + ")");
    throw FileError(*name_, line_, message);
  }
  [[noreturn]] void expected(const std::string& what, std::string_view found) const {
    fail("expected " + what + ", found " + describe_token(found, p_ >= e_));
  }

 private:
  const char* b_;
  const char* p_;
  const char* e_;
  const std::string* name_;
  std::uint64_t line_ = 1;
  bool lines_valid_ = true;
  bool swap_ = host_is_little_endian();
};

enum Section { kVerts = 0, kLines = 1, kPolys = 2, kStrips = 3 };
const char* const kSectionName[4] = {"VERTICES", "LINES", "POLYGONS", "TRIANGLE_STRIPS"};

}  // namespace

SurfaceArrays read_vtk_buffer(const char* data, std::size_t size, const std::string& name, ReadReport* report_out) {
  ReadReport local;
  ReadReport& report = start_report(report_out, local, "vtk");
  Cursor c(data, size, name);

  // header: version line, title line, ASCII|BINARY, DATASET POLYDATA
  std::string_view l1 = c.rest_of_line();
  if (l1.substr(0, 5) != "# vtk" && l1.substr(0, 5) != "# VTK")
    c.expected("the VTK header '# vtk DataFile Version x.y' on line 1", l1.substr(0, 24));
  c.next_line();
  if (c.eof()) c.fail("expected the title line and 'ASCII' or 'BINARY', found end of file");
  c.next_line();  // title: anything
  std::string_view enc = c.word();
  if (enc == "ASCII") {
    report.encoding = "ascii";
    require_text(data, size, name, "VTK ASCII");
  } else if (enc == "BINARY") {
    report.encoding = "binary_big_endian";
    c.binary = true;
  } else {
    c.expected("'ASCII' or 'BINARY' (line 3)", enc);
  }
  c.next_line();
  std::string_view ds = c.word();
  if (ds != "DATASET") c.expected("'DATASET POLYDATA'", ds);
  std::string_view kind = c.token();
  if (kind != "POLYDATA")
    c.fail("DATASET " + std::string(kind.substr(0, 24)) + " is not a surface: GAMer reads DATASET POLYDATA");
  c.next_line();

  SurfaceArrays mesh;
  bool have_points = false;
  std::int64_t nv = 0;
  std::size_t cells[4] = {0, 0, 0, 0};
  bool seen[4] = {false, false, false, false};
  std::vector<std::uint8_t> tri_section;
  std::vector<Index> tri_cell;
  FaceSink sink(mesh, report, false);
  std::vector<std::int64_t> marker_values;
  bool have_markers = false;
  std::vector<std::string> ignored;
  std::int64_t attr_count = -1;
  bool attr_cells = false;
  std::vector<Index> poly;

  // Reads (skips or keeps) n values of type t.
  auto skip_values = [&](std::uint64_t n, VType t, const std::string& what) {
    c.need(n, t, what);
    for (std::uint64_t i = 0; i < n; ++i) c.get_double(t, what.c_str());
    c.end_block();
  };
  auto read_markers = [&](std::uint64_t n, VType t, const std::string& what) {
    c.need(n, t, what);
    marker_values.clear();
    marker_values.reserve(n);
    for (std::uint64_t i = 0; i < n; ++i) {
      std::int64_t v = c.get_int(t, what.c_str());
      if (v < INT32_MIN || v > INT32_MAX) c.fail(what + ": value " + std::to_string(v) + " does not fit an int marker");
      marker_values.push_back(v);
    }
    c.end_block();
  };

  for (;;) {
    std::string_view kw = c.word();
    if (kw.empty()) break;
    if (kw == "POINTS") {
      if (have_points) c.fail("a second POINTS section");
      nv = c.count("the point count");
      std::string_view ts = c.token();
      VType t = vtype(ts);
      if (t == VType::Bad) c.expected("the POINTS data type (float, double, ...)", ts);
      if (nv > static_cast<std::int64_t>(kInvalidIndex)) c.fail("point count " + std::to_string(nv) + " is larger than GAMer supports");
      c.next_line();
      c.need(3 * static_cast<std::uint64_t>(nv), t, "POINTS");
        mesh.vertices.reserve(static_cast<std::size_t>(nv));
      for (std::int64_t i = 0; i < nv; ++i) {
        double x = c.get_double(t, "a point coordinate");
        double y = c.get_double(t, "a point coordinate");
        double z = c.get_double(t, "a point coordinate");
        if (!finite3(x, y, z)) c.fail("point " + std::to_string(i) + " has a non-finite coordinate");
        mesh.vertices.emplace_back(x, y, z);
      }
      c.end_block();
      have_points = true;
      report.input_vertices = mesh.vertices.size();
      continue;
    }
    int sec = -1;
    for (int k = 0; k < 4; ++k)
      if (kw == kSectionName[k]) sec = k;
    if (sec >= 0) {
      if (seen[sec]) c.fail("a second " + std::string(kSectionName[sec]) + " section");
      seen[sec] = true;
      const std::string sname = kSectionName[sec];
      std::int64_t n = c.count("the " + sname + " cell count");
      std::int64_t total = c.count("the " + sname + " size");
      c.next_line();
      if (sec >= kPolys && !have_points) c.fail(sname + " before POINTS");
      // cell lists: either classic "k i0 .. ik-1" or OFFSETS / CONNECTIVITY (5.1)
      std::vector<std::int64_t> offsets;  // only for 5.1
      VType conn_t = VType::I32;
      bool modern = false;
      {
        // peek for OFFSETS
        Cursor save = c;
        std::string_view w = c.word();
        if (w == "OFFSETS") {
          modern = true;
          std::string_view ts = c.token();
          VType t = vtype(ts);
          if (!is_integer(t)) c.expected("an integer OFFSETS type", ts);
          c.next_line();
          c.need(static_cast<std::uint64_t>(n), t, sname + " OFFSETS");
                offsets.reserve(static_cast<std::size_t>(n));
          for (std::int64_t i = 0; i < n; ++i) {
            std::int64_t o = c.get_int(t, "an offset");
            if (o < 0 || o > total || (!offsets.empty() && o < offsets.back()))
              c.fail(sname + " OFFSETS: offset " + std::to_string(i) + " = " + std::to_string(o) +
                     " is not between the previous offset and the connectivity size " + std::to_string(total));
            offsets.push_back(o);
          }
          c.end_block();
          if (!offsets.empty() && (offsets.front() != 0 || offsets.back() != total))
            c.fail(sname + " OFFSETS must run from 0 to the connectivity size " + std::to_string(total));
          std::string_view cw = c.word();
          if (cw != "CONNECTIVITY") c.expected("CONNECTIVITY after OFFSETS", cw);
          ts = c.token();
          conn_t = vtype(ts);
          if (!is_integer(conn_t)) c.expected("an integer CONNECTIVITY type", ts);
          c.next_line();
          n = offsets.empty() ? 0 : n - 1;
        } else {
          c = save;
        }
      }
      const std::uint64_t ints = modern ? static_cast<std::uint64_t>(total) : static_cast<std::uint64_t>(total);
      c.need(ints, modern ? conn_t : VType::I32, sname);
      if (!modern && static_cast<std::uint64_t>(n) > ints) c.fail(sname + ": " + std::to_string(n) + " cells cannot fit in size " + std::to_string(total));
        cells[sec] = static_cast<std::size_t>(n);
      std::uint64_t used = 0;
      for (std::int64_t i = 0; i < n; ++i) {
        std::int64_t k;
        if (modern) {
          k = offsets[static_cast<std::size_t>(i) + 1] - offsets[static_cast<std::size_t>(i)];
        } else {
          k = c.get_int(VType::I32, "a cell's point count");
          ++used;
          if (k < 0 || static_cast<std::uint64_t>(k) > ints - used)
            c.fail(sname + " cell " + std::to_string(i) + ": point count " + std::to_string(k) +
                   " overruns the section size " + std::to_string(total));
        }
        used += static_cast<std::uint64_t>(k);
        if (sec < kPolys) {
          for (std::int64_t j = 0; j < k; ++j) c.get_int(modern ? conn_t : VType::I32, "a point index");
          ++report.non_surface_cells_skipped;
          continue;
        }
        poly.clear();
        for (std::int64_t j = 0; j < k; ++j) {
          std::int64_t v = c.get_int(modern ? conn_t : VType::I32, "a point index");
          if (v < 0 || v >= nv)
            c.fail(sname + " cell " + std::to_string(i) + ": point index " + std::to_string(v) +
                   " out of range (the file has " + std::to_string(nv) + " points, 0-based)");
          poly.push_back(static_cast<Index>(v));
        }
        const std::size_t before = mesh.faces.size();
        if (sec == kPolys) {
          sink.add(poly.data(), poly.size(), kUnmarked, c.line(), static_cast<std::size_t>(i));
        } else {
          ++report.input_faces;
          if (poly.size() < 3) {
            if (report.degenerate_faces_dropped++ == 0) report.first_degenerate_line = c.line(), report.first_degenerate_face = static_cast<std::size_t>(i);
          }
          for (std::size_t j = 0; j + 2 < poly.size(); ++j) {
            Index a = poly[j], b = poly[j + 1], d = poly[j + 2];
            if (j % 2) std::swap(a, b);
            if (a == b || b == d || a == d) {
              ++report.degenerate_triangles_skipped;
              continue;
            }
            mesh.faces.push_back({a, b, d});
          }
        }
        for (std::size_t f = before; f < mesh.faces.size(); ++f) {
          tri_section.push_back(static_cast<std::uint8_t>(sec));
          tri_cell.push_back(static_cast<Index>(i));
        }
      }
      if (!modern && used != ints)
        c.fail(sname + ": the cells hold " + std::to_string(used) + " integers, the header says " + std::to_string(total));
      c.end_block();
      continue;
    }
    if (kw == "POINT_DATA" || kw == "CELL_DATA") {
      attr_cells = kw == "CELL_DATA";
      attr_count = c.count(std::string("the ") + std::string(kw) + " count");
      c.next_line();
      continue;
    }
    if (kw == "METADATA") {  // 5.x: INFORMATION blocks up to an empty line
      c.next_line();
      for (;;) {
        if (c.eof()) break;
        std::string_view l = c.rest_of_line();
        c.next_line();
        if (l.empty()) break;
      }
      continue;
    }
    const std::string kws(kw);
    if (attr_count < 0) c.fail("'" + std::string(kw.substr(0, 24)) + "': unknown keyword (expected POINTS, POLYGONS, TRIANGLE_STRIPS, VERTICES, LINES, POINT_DATA or CELL_DATA)");
    const std::uint64_t n = static_cast<std::uint64_t>(attr_count);
    const std::string where = std::string(attr_cells ? "CELL_DATA " : "POINT_DATA ") + kws;
    if (kw == "SCALARS") {
      std::string aname(c.token());
      std::string_view ts = c.token();
      VType t = vtype(ts);
      if (t == VType::Bad) c.expected("the SCALARS data type", ts);
      std::int64_t comps = 1;
      std::string_view ct = c.token();
      if (!ct.empty() && (!parse_int64(ct, comps) || comps < 1 || comps > 4)) c.expected("the SCALARS component count (1 to 4)", ct);
      c.next_line();
      {
        Cursor save = c;
        std::string_view w = c.word();
        if (w == "LOOKUP_TABLE") c.next_line();
        else c = save;
      }
      if (attr_cells && comps == 1 && is_integer(t) && marker_name(aname) && !have_markers) {
        read_markers(n, t, where + " " + aname);
        have_markers = true;
        report.marker_property = aname;
      } else {
        skip_values(sat_mul(n, static_cast<std::uint64_t>(comps)), t, where + " " + aname);
        ignored.push_back(where + " " + aname);
      }
    } else if (kw == "LOOKUP_TABLE") {
      std::string aname(c.token());
      std::int64_t k = c.count("the LOOKUP_TABLE size");
      c.next_line();
      skip_values(sat_mul(4, static_cast<std::uint64_t>(k)), c.binary ? VType::U8 : VType::F32, where + " " + aname);
    } else if (kw == "COLOR_SCALARS") {
      std::string aname(c.token());
      std::int64_t k = c.count("the COLOR_SCALARS value count");
      c.next_line();
      skip_values(sat_mul(n, static_cast<std::uint64_t>(k)), c.binary ? VType::U8 : VType::F32, where + " " + aname);
      ignored.push_back(where + " " + aname);
    } else if (kw == "NORMALS" || kw == "VECTORS" || kw == "TENSORS") {
      std::string aname(c.token());
      std::string_view ts = c.token();
      VType t = vtype(ts);
      if (t == VType::Bad) c.expected("the " + kws + " data type", ts);
      c.next_line();
      skip_values(sat_mul(n, kw == "TENSORS" ? 9u : 3u), t, where + " " + aname);
      ignored.push_back(where + " " + aname);
    } else if (kw == "TEXTURE_COORDINATES") {
      std::string aname(c.token());
      std::int64_t dim = c.count("the texture dimension");
      std::string_view ts = c.token();
      VType t = vtype(ts);
      if (t == VType::Bad) c.expected("the TEXTURE_COORDINATES data type", ts);
      c.next_line();
      skip_values(sat_mul(n, static_cast<std::uint64_t>(dim)), t, where + " " + aname);
      ignored.push_back(where + " " + aname);
    } else if (kw == "FIELD") {
      c.token();
      std::int64_t arrays = c.count("the FIELD array count");
      c.next_line();
      for (std::int64_t a = 0; a < arrays; ++a) {
        std::string aname(c.word());
        if (aname.empty()) c.expected("a FIELD array name", aname);
        std::int64_t comps = c.count("the array's component count");
        std::int64_t tuples = c.count("the array's tuple count");
        std::string_view ts = c.token();
        VType t = vtype(ts);
        if (t == VType::Bad) c.expected("the FIELD array data type", ts);
        c.next_line();
        if (attr_cells && comps == 1 && is_integer(t) && marker_name(aname) && !have_markers &&
            tuples == attr_count) {
          read_markers(static_cast<std::uint64_t>(tuples), t, where + " " + aname);
          have_markers = true;
          report.marker_property = aname;
        } else {
          skip_values(sat_mul(static_cast<std::uint64_t>(comps), static_cast<std::uint64_t>(tuples)), t, where + " " + aname);
          ignored.push_back(where + " " + aname);
        }
      }
    } else {
      c.fail("'" + std::string(kw.substr(0, 24)) + "': unknown keyword in " + (attr_cells ? "CELL_DATA" : "POINT_DATA"));
    }
  }
  if (!have_points) c.fail("no POINTS section (end of file)");
  for (const std::string& s : ignored) report.notes.push_back(s + " ignored");
  if (report.non_surface_cells_skipped)
    report.notes.push_back(std::to_string(report.non_surface_cells_skipped) + " VERTICES/LINES cells skipped");
  if (have_markers) {
    const std::size_t total = cells[0] + cells[1] + cells[2] + cells[3];
    if (marker_values.size() != total) {
      report.notes.push_back("CELL_DATA " + report.marker_property + " has " + std::to_string(marker_values.size()) +
                             " values for " + std::to_string(total) + " cells: not used as markers");
      report.marker_property.clear();
    } else {
      std::size_t offset[4] = {0, cells[0], cells[0] + cells[1], cells[0] + cells[1] + cells[2]};
      mesh.markers.resize(mesh.faces.size());
      for (std::size_t f = 0; f < mesh.faces.size(); ++f)
        mesh.markers[f] = static_cast<int>(marker_values[offset[tri_section[f]] + tri_cell[f]]);
    }
  }
  return mesh;
}

SurfaceArrays read_vtk(std::istream& in, const std::string& name, ReadReport* report) {
  std::string data = read_stream(in, name);
  return read_vtk_buffer(data.data(), data.size(), name, report);
}

void write_vtk(std::ostream& out, const SurfaceArrays& mesh, const std::string& name, bool binary) {
  check_writable(mesh, name);
  if (mesh.faces.size() > static_cast<std::size_t>(INT32_MAX / 4) || mesh.vertices.size() > static_cast<std::size_t>(INT32_MAX))
    throw MeshError(name + ": too large for VTK legacy int cells");
  const bool swap = host_is_little_endian();
  std::string buf;
  buf.reserve(256 + mesh.vertices.size() * (binary ? 24 : 60) + mesh.faces.size() * (binary ? 20 : 30));
  buf += "# vtk DataFile Version 3.0\nGAMer surface mesh\n";
  buf += binary ? "BINARY\n" : "ASCII\n";
  buf += "DATASET POLYDATA\nPOINTS ";
  append_uint(buf, mesh.vertices.size());
  buf += " double\n";
  for (const Vec3& p : mesh.vertices) {
    if (binary) {
      for (int k = 0; k < 3; ++k) store_scalar<double>(buf, p[k], swap);
    } else {
      append_xyz(buf, p);
      buf += '\n';
    }
  }
  if (binary) buf += '\n';
  buf += "POLYGONS ";
  append_uint(buf, mesh.faces.size());
  buf += ' ';
  append_uint(buf, 4 * mesh.faces.size());
  buf += '\n';
  for (const Triangle& t : mesh.faces) {
    if (binary) {
      store_scalar<std::int32_t>(buf, 3, swap);
      for (int k = 0; k < 3; ++k) store_scalar<std::int32_t>(buf, static_cast<std::int32_t>(t[k]), swap);
    } else {
      buf += "3 ";
      append_triangle(buf, t);
      buf += '\n';
    }
  }
  if (binary) buf += '\n';
  if (!mesh.markers.empty()) {
    buf += "CELL_DATA ";
    append_uint(buf, mesh.faces.size());
    buf += "\nSCALARS marker int 1\nLOOKUP_TABLE default\n";
    for (int m : mesh.markers) {
      if (binary) {
        store_scalar<std::int32_t>(buf, m, swap);
      } else {
        append_int(buf, m);
        buf += '\n';
      }
    }
    if (binary) buf += '\n';
  }
  write_all(out, buf, name);
}

}  // namespace gamer
