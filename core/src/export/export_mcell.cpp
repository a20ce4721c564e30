// MCell 3 MDL geometry writer (MCell Reference Guide: POLYGON_LIST, VERTEX_LIST, ELEMENT_CONNECTIONS,
// DEFINE_SURFACE_REGIONS with ELEMENT_LIST).
#include <cctype>
#include <map>
#include <vector>

#include "export/export_common.h"
#include "gamer/export/tet_export.h"

namespace gamer {

namespace {
bool valid_mdl_name(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}
}  // namespace

std::vector<std::string> write_mcell_mdl(const std::string& path, const SurfaceArrays& s,
                                         const std::string& object_name, const MarkerNames& names) {
  if (!s.markers.empty() && s.markers.size() != s.faces.size())
    throw FileError(path, 0, "markers has " + std::to_string(s.markers.size()) + " entries for " +
                                 std::to_string(s.faces.size()) + " faces");
  if (!valid_mdl_name(object_name)) throw FileError(path, 0, "invalid MDL object name '" + object_name + "'");
  for (std::size_t f = 0; f < s.faces.size(); ++f)
    for (Index v : s.faces[f])
      if (v >= s.vertices.size())
        throw FileError(path, 0, "face " + std::to_string(f) + " refers to vertex " + std::to_string(v));
  std::map<int, std::vector<std::size_t>> regions;
  for (std::size_t f = 0; f < s.markers.size(); ++f)
    if (s.markers[f] != kUnmarked) regions[s.markers[f]].push_back(f);
  std::map<int, std::string> region_names;
  for (const auto& [marker, faces] : regions) {
    auto it = names.faces.find(marker);
    std::string name = it != names.faces.end() ? it->second
                                               : "boundary_" + std::string(marker < 0 ? "m" : "") + std::to_string(std::abs(marker));
    if (!valid_mdl_name(name)) throw FileError(path, 0, "invalid MDL region name '" + name + "'");
    region_names[marker] = name;
  }
  detail::TextOut out(path);
  out << object_name << " POLYGON_LIST\n{\n  VERTEX_LIST\n  {\n";
  for (const Vec3& p : s.vertices) {
    out << "    [ ";
    out.real(p.x()) << ", ";
    out.real(p.y()) << ", ";
    out.real(p.z()) << " ]\n";
  }
  out << "  }\n  ELEMENT_CONNECTIONS\n  {\n";
  for (const Triangle& t : s.faces) {
    out << "    [ ";
    out.integer(t[0]) << ", ";
    out.integer(t[1]) << ", ";
    out.integer(t[2]) << " ]\n";
  }
  out << "  }\n";
  if (!regions.empty()) {
    out << "  DEFINE_SURFACE_REGIONS\n  {\n";
    for (const auto& [marker, faces] : regions) {
      out << "    " << region_names[marker] << "\n    {\n      ELEMENT_LIST = [";
      for (std::size_t k = 0; k < faces.size(); ++k) {
        if (k) out << ", ";
        out.integer(faces[k]);
      }
      out << "]\n    }\n";
    }
    out << "  }\n";
  }
  out << "}\n";
  out.close();
  return {path};
}

}  // namespace gamer
