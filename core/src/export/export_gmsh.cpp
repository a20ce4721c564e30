// Gmsh MSH 4.1 ASCII writer (Gmsh reference manual, section "MSH file format", version 4.1).
#include <map>
#include <vector>

#include "export/export_common.h"
#include "gamer/export/tet_export.h"

namespace gamer {

namespace {
std::string quoted_name(const std::map<int, std::string>& names, int marker, const char* prefix) {
  auto it = names.find(marker);
  std::string s = it != names.end() ? it->second : prefix + std::to_string(marker);
  for (char& c : s)
    if (c == '"' || c == '\n') c = '_';
  return '"' + s + '"';
}

struct Entity {
  explicit Entity(int m) : marker(m) {}
  int marker;
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  std::vector<std::size_t> elements;
};

void write_entity(detail::TextOut& out, int tag, const Entity& e) {
  out.integer(tag);
  for (int k = 0; k < 3; ++k) out << ' ', out.real(e.lo[k]);
  for (int k = 0; k < 3; ++k) out << ' ', out.real(e.hi[k]);
  if (e.marker > 0) {
    out << " 1 ";
    out.integer(e.marker);
  } else {
    out << " 0";
  }
  out << " 0\n";  // no bounding entities
}
}  // namespace

std::vector<std::string> write_gmsh(const std::string& path, const TetArrays& m, const MarkerNames& names) {
  detail::check_mesh(path, m);
  std::map<int, Entity> volumes, surfaces;
  for (std::size_t c = 0; c < m.cells.size(); ++c) {
    const int mk = detail::cell_marker(m, c);
    if (mk < 0) throw FileError(path, 0, "cell " + std::to_string(c) + " has marker " + std::to_string(mk) +
                                             "; Gmsh physical tags must be positive");
    Entity& e = volumes.try_emplace(mk, Entity(mk)).first->second;
    e.elements.push_back(c);
    for (Index v : m.cells[c]) {
      e.lo = e.lo.cwiseMin(m.vertices[v]);
      e.hi = e.hi.cwiseMax(m.vertices[v]);
    }
  }
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const int mk = m.face_markers[f];
    if (mk == kUnmarked) continue;
    if (mk < 0) throw FileError(path, 0, "face " + std::to_string(f) + " has marker " + std::to_string(mk) +
                                             "; Gmsh physical tags must be positive");
    Entity& e = surfaces.try_emplace(mk, Entity(mk)).first->second;
    e.elements.push_back(f);
    for (Index v : m.faces[f]) {
      e.lo = e.lo.cwiseMin(m.vertices[v]);
      e.hi = e.hi.cwiseMax(m.vertices[v]);
    }
  }
  detail::TextOut out(path);
  out << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n";
  std::size_t nphys = 0;
  for (const auto& [mk, e] : surfaces) nphys += mk > 0;
  for (const auto& [mk, e] : volumes) nphys += mk > 0;
  out.integer(nphys) << '\n';
  for (const auto& [mk, e] : surfaces) {
    out << "2 ";
    out.integer(mk) << ' ' << quoted_name(names.faces, mk, "boundary_") << '\n';
  }
  for (const auto& [mk, e] : volumes) {
    if (mk <= 0) continue;
    out << "3 ";
    out.integer(mk) << ' ' << quoted_name(names.cells, mk, "domain_") << '\n';
  }
  out << "$EndPhysicalNames\n$Entities\n0 0 ";
  out.integer(surfaces.size()) << ' ';
  out.integer(volumes.size()) << '\n';
  int tag = 0;
  for (const auto& [mk, e] : surfaces) write_entity(out, ++tag, e);
  tag = 0;
  for (const auto& [mk, e] : volumes) write_entity(out, ++tag, e);
  out << "$EndEntities\n$Nodes\n";
  // All nodes in one block on the first volume.
  const std::size_t nv = m.vertices.size();
  out << (nv ? "1 " : "0 ");
  out.integer(nv) << ' ' << (nv ? "1 " : "0 ");
  out.integer(nv) << '\n';
  if (nv) {
    out << "3 1 0 ";
    out.integer(nv) << '\n';
    for (std::size_t v = 0; v < nv; ++v) out.integer(v + 1) << '\n';
    for (const Vec3& p : m.vertices) {
      out.real(p.x()) << ' ';
      out.real(p.y()) << ' ';
      out.real(p.z()) << '\n';
    }
  }
  std::size_t nel = 0;
  for (const auto& [mk, e] : surfaces) nel += e.elements.size();
  nel += m.cells.size();
  out << "$EndNodes\n$Elements\n";
  out.integer(surfaces.size() + volumes.size()) << ' ';
  out.integer(nel) << ' ' << (nel ? "1 " : "0 ");
  out.integer(nel) << '\n';
  std::size_t el = 0;
  tag = 0;
  for (const auto& [mk, e] : surfaces) {
    out << "2 ";
    out.integer(++tag) << " 2 ";
    out.integer(e.elements.size()) << '\n';
    for (std::size_t f : e.elements) {
      out.integer(++el);
      for (Index v : m.faces[f]) out << ' ', out.integer(std::size_t(v) + 1);
      out << '\n';
    }
  }
  tag = 0;
  for (const auto& [mk, e] : volumes) {
    out << "3 ";
    out.integer(++tag) << " 4 ";
    out.integer(e.elements.size()) << '\n';
    for (std::size_t c : e.elements) {
      out.integer(++el);
      for (Index v : m.cells[c]) out << ' ', out.integer(std::size_t(v) + 1);
      out << '\n';
    }
  }
  out << "$EndElements\n";
  out.close();
  return {path};
}

}  // namespace gamer
