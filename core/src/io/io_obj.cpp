// OBJ reader and writer. Format: Wavefront "Object Files (.obj)" (Advanced Visualizer manual,
// appendix B1): "v x y z [w]", "f v1[/vt1[/vn1]] ...", 1-based indices, negative indices counted back
// from the last vertex read, '\' at the end of a line continues it, "g name" and "usemtl name" group
// the faces that follow. Everything else of the format (vt, vn, l, p, s, o, mtllib, free-form
// geometry) is read over; an unknown statement is an error (it is what binary junk looks like).
#include <algorithm>
#include <istream>
#include <ostream>
#include <unordered_map>

#include "io/io_scan.h"

namespace gamer {
using namespace io_detail;

namespace {

bool known_statement(std::string_view k) {
  static const char* const known[] = {
      "vt",     "vn",       "vp",       "l",         "p",         "s",     "o",         "mtllib",
      "usemap", "maplib",   "mg",       "cstype",    "deg",       "bmat",  "step",      "curv",
      "curv2",  "surf",     "parm",     "trim",      "hole",      "scrv",  "sp",        "end",
      "con",    "bevel",    "c_interp", "d_interp",  "lod",       "shadow_obj", "trace_obj", "ctech",
      "stech",  "call",     "csh",      "res",       "fo"};
  for (const char* s : known)
    if (k == s) return true;
  return false;
}

// "marker_<m>" exactly as GAMer writes it (canonical integer) -> m.
bool gamer_marker_group(const std::string& name, int& m) {
  static const std::string prefix = "marker_";
  if (name.compare(0, prefix.size(), prefix) != 0) return false;
  std::int64_t v;
  std::string_view num(name.data() + prefix.size(), name.size() - prefix.size());
  if (!parse_int64(num, v) || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    return false;
  if (std::to_string(v) != num) return false;
  m = static_cast<int>(v);
  return true;
}

struct ForwardRef {
  std::uint64_t line;
  std::int64_t index;  // 1-based
};

}  // namespace

SurfaceArrays read_obj_buffer(const char* data, std::size_t size, const std::string& name,
                              const ReadOptions& options, ReadReport* report_out) {
  ReadReport local;
  ReadReport& report = start_report(report_out, local, "obj");
  report.encoding = "ascii";
  require_text(data, size, name, "OBJ");

  TextScanner s(data, size, name, '#', /*continuation=*/true);
  SurfaceArrays mesh;
  mesh.vertices.reserve(size / 40 + 1);
  mesh.faces.reserve(size / 40 + 1);
  FaceSink sink(mesh, report, true);  // markers hold group ids (0 = none) until the end
  std::vector<Index> poly;
  std::vector<ForwardRef> forward;  // faces that use a vertex not read yet
  std::unordered_map<std::string, int> group_ids;
  std::string current_group;  // empty = no group
  int current_id = 0;
  bool current_resolved = true;
  std::size_t n_vt = 0, n_vn = 0, n_other = 0, n_faces = 0;

  for (;;) {
    s.skip_space();
    if (s.eof()) break;
    const std::uint64_t line = s.line();
    std::string_view kw = s.token();
    if (kw == "v") {
      double x = s.line_double("the x coordinate of a vertex (v x y z)");
      double y = s.line_double("the y coordinate of a vertex (v x y z)");
      double z = s.line_double("the z coordinate of a vertex (v x y z)");
      if (!finite3(x, y, z)) s.fail("vertex " + std::to_string(mesh.vertices.size() + 1) + " has a non-finite coordinate");
      if (mesh.vertices.size() >= kInvalidIndex) s.fail("more vertices than GAMer supports (2^32-1)");
      mesh.vertices.emplace_back(x, y, z);
    } else if (kw == "f" || kw == "fo") {
      poly.clear();
      const std::int64_t nv = static_cast<std::int64_t>(mesh.vertices.size());
      std::int64_t max_forward = 0;
      for (;;) {
        std::string_view t = s.token();
        if (t.empty()) break;
        std::size_t slash = t.find('/');
        std::string_view vpart = t.substr(0, slash);
        std::int64_t v;
        if (!parse_int64(vpart, v))
          s.expected("a vertex reference (v, v/vt, v//vn or v/vt/vn) in face " + std::to_string(n_faces + 1), t);
        if (slash != std::string_view::npos) {  // check the vt / vn parts are numbers or empty
          std::string_view rest = t.substr(slash + 1);
          std::size_t slash2 = rest.find('/');
          std::string_view vt = rest.substr(0, slash2);
          std::string_view vn = slash2 == std::string_view::npos ? std::string_view() : rest.substr(slash2 + 1);
          std::int64_t dummy;
          if ((!vt.empty() && !parse_int64(vt, dummy)) || (!vn.empty() && !parse_int64(vn, dummy)))
            s.expected("a vertex reference (v, v/vt, v//vn or v/vt/vn) in face " + std::to_string(n_faces + 1), t);
        }
        if (v == 0) s.fail("face " + std::to_string(n_faces + 1) + ": vertex index 0 (OBJ indices start at 1)");
        if (v < 0) {
          if (-v > nv)
            s.fail("face " + std::to_string(n_faces + 1) + ": relative vertex index " + std::to_string(v) +
                   " out of range (only " + std::to_string(nv) + " vertices read so far)");
          v = nv + v;  // -1 is the last vertex read
        } else {
          if (v > static_cast<std::int64_t>(kInvalidIndex))
            s.fail("face " + std::to_string(n_faces + 1) + ": vertex index " + std::to_string(v) + " out of range");
          if (v > nv) max_forward = std::max(max_forward, v);
          v = v - 1;
        }
        poly.push_back(static_cast<Index>(v));
      }
      if (max_forward > 0) forward.push_back({line, max_forward});
      if (!current_resolved) {
        auto [it, inserted] = group_ids.emplace(current_group, static_cast<int>(group_ids.size()) + 1);
        if (inserted) report.group_names.push_back(current_group);
        current_id = it->second;
        current_resolved = true;
      }
      sink.add(poly.data(), poly.size(), current_id, line, n_faces);
      ++n_faces;
    } else if (kw == "g" || kw == "usemtl") {
      std::string_view g = s.rest_of_line();
      current_group.assign(g.data(), g.size());
      if (current_group.empty()) {
        current_id = 0;
        current_resolved = true;
      } else {
        current_resolved = false;
      }
    } else if (kw == "vt") {
      ++n_vt;
    } else if (kw == "vn") {
      ++n_vn;
    } else if (known_statement(kw)) {
      ++n_other;
    } else {
      s.fail("unknown OBJ statement " + describe_token(kw, false) + " (expected v, f, g, usemtl, vt, vn, ...)");
    }
    s.next_line();
  }

  const std::int64_t nv = static_cast<std::int64_t>(mesh.vertices.size());
  for (const ForwardRef& r : forward)
    if (r.index > nv)
      s.fail_at(r.line, "vertex index " + std::to_string(r.index) + " out of range (the file has " +
                            std::to_string(nv) + " vertices)");
  report.input_vertices = mesh.vertices.size();
  if (n_vt) report.notes.push_back(std::to_string(n_vt) + " texture coordinates (vt) ignored");
  if (n_vn) report.notes.push_back(std::to_string(n_vn) + " normals (vn) ignored");
  if (n_other) report.notes.push_back(std::to_string(n_other) + " other statements (o, s, l, mtllib, ...) ignored");

  // group ids -> markers: GAMer's own "marker_<m>" names give m back, otherwise 1, 2, ... in order.
  bool all_gamer = !report.group_names.empty();
  std::vector<int> values(report.group_names.size());
  for (std::size_t i = 0; i < report.group_names.size(); ++i) {
    if (!gamer_marker_group(report.group_names[i], values[i])) all_gamer = false;
  }
  for (std::size_t i = 0; i < values.size(); ++i)
    if (!all_gamer) values[i] = static_cast<int>(i) + 1;
  report.group_markers = values;
  if (!options.groups_as_markers || report.group_names.empty()) {
    mesh.markers.clear();
  } else {
    for (int& m : mesh.markers) m = m == 0 ? kUnmarked : values[static_cast<std::size_t>(m) - 1];
  }
  return mesh;
}

SurfaceArrays read_obj(std::istream& in, const std::string& name, const ReadOptions& options,
                       ReadReport* report) {
  std::string data = read_stream(in, name);
  return read_obj_buffer(data.data(), data.size(), name, options, report);
}

void write_obj(std::ostream& out, const SurfaceArrays& mesh, const std::string& name) {
  check_writable(mesh, name);
  std::string buf;
  buf.reserve(64 + mesh.vertices.size() * 62 + mesh.faces.size() * 26);
  buf += "# written by GAMer; faces wind counter-clockwise seen from outside";
  if (!mesh.markers.empty()) buf += "; group marker_<m> holds the faces with marker m";
  buf += '\n';
  for (const Vec3& p : mesh.vertices) {
    buf += "v ";
    append_xyz(buf, p);
    buf += '\n';
  }
  bool have_group = false;
  int group = 0;
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    if (!mesh.markers.empty() && (!have_group || mesh.markers[f] != group)) {
      group = mesh.markers[f];
      have_group = true;
      buf += "g marker_";
      append_int(buf, group);
      buf += '\n';
    }
    const Triangle& t = mesh.faces[f];
    buf += "f ";
    append_uint(buf, std::uint64_t(t[0]) + 1);
    buf += ' ';
    append_uint(buf, std::uint64_t(t[1]) + 1);
    buf += ' ';
    append_uint(buf, std::uint64_t(t[2]) + 1);
    buf += '\n';
  }
  write_all(out, buf, name);
}

}  // namespace gamer
