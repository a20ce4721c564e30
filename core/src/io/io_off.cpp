// OFF reader and writer. Format: Geomview "OOGL File Formats", OFF section: an optional header
// keyword [ST][C][N][4][n]OFF, then "NVertices NFaces NEdges", NVertices lines "x y z [extra]" and
// NFaces lines "k v0 ... v(k-1) [colour]" with 0-based indices; '#' starts a comment.
// Accepted on top: the keyword in quotes ('OFF', as GAMer's sphere2.off has it), counts glued to the
// keyword ("OFF8 6 12"), counts on the keyword line, CRLF line ends. Not supported: 4OFF/nOFF and
// BINARY OFF (clear error).
#include <istream>
#include <ostream>

#include "io/io_scan.h"

namespace gamer {
using namespace io_detail;

namespace {

bool all_digits(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  return true;
}

}  // namespace

SurfaceArrays read_off_buffer(const char* data, std::size_t size, const std::string& name,
                              ReadReport* report_out) {
  ReadReport local;
  ReadReport& report = start_report(report_out, local, "off");
  report.encoding = "ascii";
  require_text(data, size, name, "OFF");

  TextScanner s(data, size, name, '#');
  s.skip_space();
  if (s.eof()) s.missing_record("an OFF header ('OFF', 'COFF', 'NOFF', ...)");
  std::string_view head = s.token();
  std::string_view word = head;
  // 'OFF' or "OFF" in quotes
  while (!word.empty() && (word.front() == '\'' || word.front() == '"')) word.remove_prefix(1);
  std::int64_t pending_count = -1;
  std::size_t off_pos = word.find("OFF");
  if (off_pos == std::string_view::npos) off_pos = word.find("off");
  if (off_pos != std::string_view::npos) {
    std::string_view prefix = word.substr(0, off_pos);
    std::string_view suffix = word.substr(off_pos + 3);
    while (!suffix.empty() && (suffix.back() == '\'' || suffix.back() == '"')) suffix.remove_suffix(1);
    if (prefix.find('4') != std::string_view::npos || prefix.find('n') != std::string_view::npos)
      s.fail("'" + std::string(word) + "': 4-dimensional and n-dimensional OFF are not supported (need 3D)");
    std::string_view rest = prefix;
    bool st = false, c = false, n = false;
    if (rest.substr(0, 2) == "ST") st = true, rest.remove_prefix(2);
    if (!rest.empty() && rest.front() == 'C') c = true, rest.remove_prefix(1);
    if (!rest.empty() && rest.front() == 'N') n = true, rest.remove_prefix(1);
    if (!rest.empty() || !(suffix.empty() || all_digits(suffix)))
      s.expected("an OFF header keyword ([ST][C][N]OFF)", head);
    if (st) report.notes.push_back("texture coordinates (ST) ignored");
    if (c) report.notes.push_back("vertex colours (C) ignored");
    if (n) report.notes.push_back("vertex normals (N) ignored");
    if (!suffix.empty()) parse_int64(suffix, pending_count);
  } else {
    std::int64_t v;
    if (!parse_int64(word, v)) s.expected("an OFF header ('OFF', 'COFF', 'NOFF', ...) or the vertex count", head);
    pending_count = v;  // no keyword: the counts come first (the keyword is optional)
  }

  // counts: NVertices NFaces [NEdges]
  auto count = [&](const char* what) -> std::int64_t {
    s.skip_space();
    if (s.eof()) s.missing_record(std::string("the ") + what + " in the OFF header");
    std::string_view t = s.token();
    if (t == "BINARY") s.fail("binary OFF is not supported (write it as text OFF)");
    std::int64_t v;
    if (!parse_int64(t, v) || v < 0) s.expected(std::string("the ") + what + " (a non-negative integer)", t);
    return v;
  };
  std::int64_t nv = pending_count >= 0 ? pending_count : count("vertex count");
  std::int64_t nf = count("face count");
  if (!s.at_eol()) {
    std::string_view t = s.token();
    std::int64_t ne;
    if (!parse_int64(t, ne)) s.expected("the edge count or the end of the header line", t);
  }
  s.next_line();
  if (nv > static_cast<std::int64_t>(kInvalidIndex))
    s.fail("vertex count " + std::to_string(nv) + " is larger than GAMer supports (2^32-1)");

  SurfaceArrays mesh;
  // A vertex takes at least 6 bytes ("0 0 0\n"), a triangle at least 8: never reserve more than that.
  mesh.vertices.reserve(static_cast<std::size_t>(std::min<std::int64_t>(nv, s.remaining() / 6 + 1)));
  mesh.faces.reserve(static_cast<std::size_t>(std::min<std::int64_t>(nf, s.remaining() / 8 + 1)));
  const std::string nv_s = std::to_string(nv), nf_s = std::to_string(nf);
  bool extra_vertex_values = false;
  for (std::int64_t i = 0; i < nv; ++i) {
    s.skip_space();
    if (s.eof()) s.missing_record("vertex " + std::to_string(i + 1) + " of " + nv_s + " (the header says " + nv_s + ")");
    const std::uint64_t n = static_cast<std::uint64_t>(i) + 1;
    double x = s.line_double("the x coordinate of vertex", n);
    double y = s.line_double("the y coordinate of vertex", n);
    double z = s.line_double("the z coordinate of vertex", n);
    if (!finite3(x, y, z)) s.fail("vertex " + std::to_string(i + 1) + " has a non-finite coordinate");
    mesh.vertices.emplace_back(x, y, z);
    if (!extra_vertex_values && !s.at_eol()) extra_vertex_values = true;
    s.next_line();
  }
  if (extra_vertex_values) report.notes.push_back("extra values on vertex lines ignored (normals, colours, ...)");
  report.input_vertices = mesh.vertices.size();

  FaceSink sink(mesh, report, false);
  std::vector<Index> poly;
  bool face_colours = false;
  for (std::int64_t f = 0; f < nf; ++f) {
    s.skip_space();
    if (s.eof())
      s.missing_record("face " + std::to_string(f + 1) + " of " + nf_s + " (the header says " + nf_s + " faces)");
    const std::uint64_t line = s.line();
    std::int64_t k = s.line_int("the vertex count of face", static_cast<std::uint64_t>(f) + 1);
    if (k < 0) s.fail("face " + std::to_string(f + 1) + " has a negative vertex count");
    poly.clear();
    for (std::int64_t j = 0; j < k; ++j) {
      std::string_view t = s.token();
      std::int64_t v;
      if (t.empty() || !parse_int64(t, v))
        s.expected("vertex index " + std::to_string(j + 1) + " of " + std::to_string(k) + " of face " +
                       std::to_string(f + 1),
                   t);
      if (v < 0 || v >= nv)
        s.fail("face " + std::to_string(f + 1) + ": vertex index " + std::to_string(v) +
               " out of range (the file has " + nv_s + " vertices, 0-based indices)");
      poly.push_back(static_cast<Index>(v));
    }
    if (!face_colours && !s.at_eol()) face_colours = true;
    sink.add(poly.data(), poly.size(), kUnmarked, line, static_cast<std::size_t>(f));
    s.next_line();
  }
  if (face_colours) report.notes.push_back("per-face colours ignored");
  s.skip_space();
  if (!s.eof())
    report.notes.push_back("content after the last face (from line " + std::to_string(s.line()) + ") ignored");
  return mesh;
}

SurfaceArrays read_off(std::istream& in, const std::string& name, ReadReport* report) {
  std::string data = read_stream(in, name);
  return read_off_buffer(data.data(), data.size(), name, report);
}

void write_off(std::ostream& out, const SurfaceArrays& mesh, const std::string& name) {
  check_writable(mesh, name);
  std::string buf;
  buf.reserve(64 + mesh.vertices.size() * 60 + mesh.faces.size() * 24);
  // No comment line: Debian's tetgen (1.5) aborts on a '#' line in an OFF file, and OFF has no
  // place for markers anyway (docs/file-formats.md says so instead).
  buf += "OFF\n";
  append_uint(buf, mesh.vertices.size());
  buf += ' ';
  append_uint(buf, mesh.faces.size());
  buf += " 0\n";
  for (const Vec3& p : mesh.vertices) {
    append_xyz(buf, p);
    buf += '\n';
  }
  for (const Triangle& t : mesh.faces) {
    buf += "3 ";
    append_triangle(buf, t);
    buf += '\n';
  }
  write_all(out, buf, name);
}

}  // namespace gamer
