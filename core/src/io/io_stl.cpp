// STL reader and writer. Format: 3D Systems "StereoLithography Interface Specification" (1989):
// ASCII "solid name / facet normal n n n / outer loop / vertex x y z (3x) / endloop / endfacet /
// endsolid"; binary = 80-byte header, uint32 triangle count, 50 bytes per triangle (normal and three
// vertices as little-endian float32, uint16 attribute byte count).
// Detection: a file whose size is exactly 84 + 50 * count is binary (even if its header starts with
// "solid", as many exporters write); otherwise a text file starting with "solid" is ASCII; anything
// else is an error naming the expected size. Vertices with identical coordinates are welded.
#include <Eigen/Geometry>
#include <istream>
#include <ostream>

#include "io/io_scan.h"

namespace gamer {
using namespace io_detail;

namespace {

bool iequals(std::string_view a, const char* b) {
  std::size_t n = std::strlen(b);
  if (a.size() != n) return false;
  for (std::size_t i = 0; i < n; ++i) {
    char c = a[i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c != b[i]) return false;
  }
  return true;
}

bool starts_with_solid(const char* data, std::size_t size) {
  std::size_t i = 0;
  while (i < size && (is_blank(data[i]) || data[i] == '\n')) ++i;
  return size - i >= 5 && iequals(std::string_view(data + i, 5), "solid") &&
         (size - i == 5 || is_blank(data[i + 5]) || data[i + 5] == '\n');
}

// Collects triangles, welding their corners as they come.
class StlSink {
 public:
  StlSink(ReadReport& report, std::size_t expected_triangles)
      : report_(report), welder_(mesh_.vertices, expected_triangles / 2 + 16), sink_(mesh_, report, false) {
    mesh_.faces.reserve(expected_triangles);
  }
  void add(const Vec3& a, const Vec3& b, const Vec3& c) {
    Index tri[3] = {welder_.insert(a), welder_.insert(b), welder_.insert(c)};
    sink_.add(tri, 3, kUnmarked, 0, triangles_++);
  }
  SurfaceArrays finish() {
    report_.input_vertices = 3 * triangles_;
    report_.welded_vertices = 3 * triangles_ - mesh_.vertices.size();
    if (report_.degenerate_faces_dropped > 0) {
      // vertices used only by dropped triangles go too (STL has no unused vertices), order kept
      std::vector<Index> renum(mesh_.vertices.size(), kInvalidIndex);
      std::vector<Vec3> used;
      for (Triangle& t : mesh_.faces)
        for (Index& v : t) {
          if (renum[v] == kInvalidIndex) {
            renum[v] = static_cast<Index>(used.size());
            used.push_back(mesh_.vertices[v]);
          }
          v = renum[v];
        }
      mesh_.vertices.swap(used);
    }
    return std::move(mesh_);
  }
  std::size_t triangles() const { return triangles_; }

 private:
  ReadReport& report_;
  SurfaceArrays mesh_;
  Welder welder_;
  FaceSink sink_;
  std::size_t triangles_ = 0;
};

SurfaceArrays read_binary_stl(const char* data, const std::string& name, ReadReport& report) {
  report.encoding = "binary_little_endian";
  const bool swap = !host_is_little_endian();
  const std::uint32_t n = load_scalar<std::uint32_t>(data + 80, swap);
  StlSink sink(report, n);
  bool attributes = false;
  Vec3 c[3];
  for (std::uint32_t t = 0; t < n; ++t) {
    const char* rec = data + 84 + static_cast<std::size_t>(t) * 50;
    for (int k = 0; k < 3; ++k) {
      const char* v = rec + 12 + 12 * k;
      double x = load_scalar<float>(v, swap), y = load_scalar<float>(v + 4, swap), z = load_scalar<float>(v + 8, swap);
      if (!finite3(x, y, z))
        throw FileError(name, 0, "at byte offset " + std::to_string(v - data) + ": triangle " + std::to_string(t + 1) +
                                     " has a non-finite coordinate");
      c[k] = Vec3(x, y, z);
    }
    sink.add(c[0], c[1], c[2]);
    if (rec[48] != 0 || rec[49] != 0) attributes = true;
  }
  if (attributes) report.notes.push_back("attribute byte counts (colours) ignored");
  return sink.finish();
}

SurfaceArrays read_ascii_stl(const char* data, std::size_t size, const std::string& name, ReadReport& report) {
  report.encoding = "ascii";
  require_text(data, size, name, "ASCII STL");
  TextScanner s(data, size, name, 0);
  StlSink sink(report, size / 250 + 1);
  Vec3 c[3];
  std::size_t solids = 0;
  std::size_t facet = 0;
  auto keyword = [&](const char* kw, const char* extra = "") {
    std::string_view t = s.any_token();
    if (!iequals(t, kw)) {
      std::string what = std::string("'") + kw + "' in facet " + std::to_string(facet) + extra;
      if (t.empty()) s.missing_record(what);
      s.expected(what, t);
    }
  };
  for (;;) {
    std::string_view t = s.any_token();
    if (t.empty()) break;
    if (!iequals(t, "solid")) s.expected(solids ? "'solid' or the end of the file" : "'solid'", t);
    ++solids;
    s.next_line();  // the solid's name
    for (;;) {
      std::string_view k = s.any_token();
      if (k.empty()) s.missing_record("'facet' or 'endsolid'");
      if (iequals(k, "endsolid")) {
        s.next_line();
        break;
      }
      if (!iequals(k, "facet")) s.expected("'facet' or 'endsolid'", k);
      facet = sink.triangles() + 1;
      keyword("normal");
      for (int i = 0; i < 3; ++i) s.next_double("a normal component in facet", facet);
      keyword("outer");
      keyword("loop");
      for (int v = 0; v < 3; ++v) {
        keyword("vertex");
        double x = s.next_double("the x coordinate of a vertex in facet", facet);
        double y = s.next_double("the y coordinate of a vertex in facet", facet);
        double z = s.next_double("the z coordinate of a vertex in facet", facet);
        if (!finite3(x, y, z)) s.fail("non-finite coordinate in facet " + std::to_string(facet));
        c[v] = Vec3(x, y, z);
      }
      keyword("endloop", " (STL facets are triangles)");
      keyword("endfacet");
      sink.add(c[0], c[1], c[2]);
    }
  }
  if (solids == 0) s.missing_record("'solid'");
  if (solids > 1) report.notes.push_back(std::to_string(solids) + " solids merged into one mesh");
  return sink.finish();
}

}  // namespace

SurfaceArrays read_stl_buffer(const char* data, std::size_t size, const std::string& name, ReadReport* report_out) {
  ReadReport local;
  ReadReport& report = start_report(report_out, local, "stl");
  const bool text_like = starts_with_solid(data, size) && std::memchr(data, '\0', size) == nullptr;
  if (size >= 84) {
    const std::uint64_t n = load_scalar<std::uint32_t>(data + 80, !host_is_little_endian());
    const std::uint64_t expect = 84 + 50 * n;
    if (expect == size) return read_binary_stl(data, name, report);
    if (!text_like)
      throw FileError(name, 0,
                      "binary STL: the count at byte offset 80 says " + std::to_string(n) + " triangles, which needs " +
                          std::to_string(expect) + " bytes, but the file has " + std::to_string(size) +
                          " bytes (truncated or not an STL file)");
  } else if (!text_like) {
    throw FileError(name, 0, "not an STL file: " + std::to_string(size) +
                                 " bytes is too short for a binary STL (84 bytes at least) and the file does not "
                                 "start with 'solid'");
  }
  return read_ascii_stl(data, size, name, report);
}

SurfaceArrays read_stl(std::istream& in, const std::string& name, ReadReport* report) {
  std::string data = read_stream(in, name);
  return read_stl_buffer(data.data(), data.size(), name, report);
}

void write_stl(std::ostream& out, const SurfaceArrays& mesh, const std::string& name, bool binary) {
  check_writable(mesh, name);
  if (binary && mesh.faces.size() > 0xffffffffull)
    throw MeshError(name + ": too many faces for a binary STL");
  std::string buf;
  auto normal = [&](const Triangle& t) {
    const Vec3& a = mesh.vertices[t[0]];
    Vec3 n = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a);
    double len = n.norm();
    return len > 0 && std::isfinite(len) ? Vec3(n / len) : Vec3(0, 0, 0);
  };
  if (binary) {
    const bool swap = !host_is_little_endian();
    buf.reserve(84 + mesh.faces.size() * 50);
    std::string header = "GAMer binary STL (float32; no face markers)";
    header.resize(80, ' ');
    buf += header;
    store_scalar<std::uint32_t>(buf, static_cast<std::uint32_t>(mesh.faces.size()), swap);
    for (const Triangle& t : mesh.faces) {
      Vec3 n = normal(t);
      for (int k = 0; k < 3; ++k) store_scalar<float>(buf, static_cast<float>(n[k]), swap);
      for (int v = 0; v < 3; ++v)
        for (int k = 0; k < 3; ++k) store_scalar<float>(buf, static_cast<float>(mesh.vertices[t[v]][k]), swap);
      buf += '\0';
      buf += '\0';
    }
  } else {
    buf.reserve(32 + mesh.faces.size() * 260);
    buf += "solid gamer\n";
    for (const Triangle& t : mesh.faces) {
      Vec3 n = normal(t);
      buf += "  facet normal ";
      for (int k = 0; k < 3; ++k) {
        append_double(buf, n[k]);
        buf += k < 2 ? ' ' : '\n';
      }
      buf += "    outer loop\n";
      for (int v = 0; v < 3; ++v) {
        buf += "      vertex ";
        for (int k = 0; k < 3; ++k) {
          append_double(buf, mesh.vertices[t[v]][k]);
          buf += k < 2 ? ' ' : '\n';
        }
      }
      buf += "    endloop\n  endfacet\n";
    }
    buf += "endsolid gamer\n";
  }
  write_all(out, buf, name);
}

}  // namespace gamer
