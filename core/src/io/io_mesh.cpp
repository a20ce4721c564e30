// Stiles / MCell mesh_tools ".mesh" reader and writer. Format (as meshalyzer, meshheal and meshfuse
// read and write it): one record a line, "Vertex <id> x y z" and "Face <id> v1 v2 v3", where the
// vertex ids are integers (1-based by convention) that need not be contiguous nor sorted; faces name
// vertices by id. Face ids are not used. '#' starts a comment (not part of the format; harmless).
// Policy for the defects found in real files (docs/file-formats.md):
//  * a face naming an id that no Vertex record defines is dropped and counted
//    (ReadReport::missing_vertex_faces_dropped / missing_vertex_ids / first_missing_vertex_line);
//  * a line that is neither a Vertex nor a Face record (e.g. a record cut in half) is skipped and
//    counted (unrecognized_lines_skipped / first_unrecognized_line), except before the first record:
//    a file must start with a Vertex or Face record, so other text is a FileError;
//  * a malformed Vertex or Face record (missing or bad number) and a repeated vertex id are errors.
// Faces are resolved after all vertices are read, so a face may come before the vertices it uses.
#include <istream>
#include <ostream>
#include <unordered_map>
#include <unordered_set>

#include "io/io_scan.h"

namespace gamer {
using namespace io_detail;

namespace {

struct PendingFace {
  std::int64_t id[3];
  std::uint64_t line;
};

}  // namespace

SurfaceArrays read_mesh_buffer(const char* data, std::size_t size, const std::string& name,
                               ReadReport* report_out) {
  ReadReport local;
  ReadReport& report = start_report(report_out, local, "mesh");
  report.encoding = "ascii";
  require_text(data, size, name, ".mesh");

  TextScanner s(data, size, name, '#');
  SurfaceArrays mesh;
  std::vector<PendingFace> faces;
  std::unordered_map<std::int64_t, Index> index_of;
  bool any_record = false, extra_values = false;
  for (;;) {
    s.skip_space();
    if (s.eof()) break;
    std::string_view kw = s.token();
    if (kw == "Vertex") {
      std::int64_t id = s.line_int("the vertex id");
      double x = s.line_double("the x coordinate of vertex", static_cast<std::uint64_t>(id < 0 ? 0 : id));
      double y = s.line_double("the y coordinate of vertex", static_cast<std::uint64_t>(id < 0 ? 0 : id));
      double z = s.line_double("the z coordinate of vertex", static_cast<std::uint64_t>(id < 0 ? 0 : id));
      if (!finite3(x, y, z)) s.fail("vertex " + std::to_string(id) + " has a non-finite coordinate");
      if (mesh.vertices.size() >= kInvalidIndex) s.fail("more vertices than GAMer supports (2^32-1)");
      auto [it, fresh] = index_of.emplace(id, static_cast<Index>(mesh.vertices.size()));
      if (!fresh) s.fail("vertex id " + std::to_string(id) + " is defined twice");
      mesh.vertices.emplace_back(x, y, z);
      any_record = true;
    } else if (kw == "Face") {
      s.line_int("the face id");
      PendingFace f;
      f.line = s.line();
      for (int k = 0; k < 3; ++k) f.id[k] = s.line_int("vertex id", static_cast<std::uint64_t>(k) + 1);
      faces.push_back(f);
      any_record = true;
    } else {
      if (!any_record) s.expected("a 'Vertex <id> x y z' or 'Face <id> v1 v2 v3' record", kw);
      if (report.unrecognized_lines_skipped++ == 0) report.first_unrecognized_line = s.line();
      s.next_line();
      continue;
    }
    if (!extra_values && !s.at_eol()) extra_values = true;
    s.next_line();
  }
  if (!any_record) s.missing_record("a 'Vertex <id> x y z' or 'Face <id> v1 v2 v3' record");
  if (extra_values) report.notes.push_back("extra values after Vertex/Face records ignored");
  if (report.unrecognized_lines_skipped)
    report.notes.push_back(std::to_string(report.unrecognized_lines_skipped) +
                           " line(s) that are neither Vertex nor Face records skipped (first: line " +
                           std::to_string(report.first_unrecognized_line) + ")");
  report.input_vertices = mesh.vertices.size();

  FaceSink sink(mesh, report, false);
  std::unordered_set<std::int64_t> missing;
  mesh.faces.reserve(faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    Index idx[3];
    bool ok = true;
    for (int k = 0; k < 3; ++k) {
      auto it = index_of.find(faces[f].id[k]);
      if (it == index_of.end()) {
        ok = false;
        missing.insert(faces[f].id[k]);
      } else {
        idx[k] = it->second;
      }
    }
    if (!ok) {
      ++report.input_faces;
      if (report.missing_vertex_faces_dropped++ == 0) report.first_missing_vertex_line = faces[f].line;
      continue;
    }
    sink.add(idx, 3, kUnmarked, faces[f].line, f);
  }
  report.missing_vertex_ids = missing.size();
  if (report.missing_vertex_faces_dropped)
    report.notes.push_back(std::to_string(report.missing_vertex_faces_dropped) + " face(s) naming " +
                           std::to_string(report.missing_vertex_ids) +
                           " undefined vertex id(s) dropped (first: line " +
                           std::to_string(report.first_missing_vertex_line) + ")");
  return mesh;
}

SurfaceArrays read_mesh(std::istream& in, const std::string& name, ReadReport* report) {
  std::string data = read_stream(in, name);
  return read_mesh_buffer(data.data(), data.size(), name, report);
}

void write_mesh(std::ostream& out, const SurfaceArrays& mesh, const std::string& name) {
  check_writable(mesh, name);
  std::string buf;
  buf.reserve(16 + mesh.vertices.size() * 70 + mesh.faces.size() * 32);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Vec3& p = mesh.vertices[i];
    buf += "Vertex ";
    append_uint(buf, i + 1);
    buf += ' ';
    append_xyz(buf, p);
    buf += '\n';
  }
  for (std::size_t f = 0; f < mesh.faces.size(); ++f) {
    const Triangle& t = mesh.faces[f];
    buf += "Face ";
    append_uint(buf, f + 1);
    for (int k = 0; k < 3; ++k) {
      buf += ' ';
      append_uint(buf, std::uint64_t(t[k]) + 1);
    }
    buf += '\n';
  }
  write_all(out, buf, name);
}

}  // namespace gamer
