// Element symbols from atom names, and the van der Waals radius table (see gamer/molecules/molecule.h).
#include <cctype>
#include <cmath>
#include <map>

#include "gamer/error.h"
#include "gamer/molecules/molecule.h"
#include "molecules/molecule_common.h"

namespace gamer {

namespace {
const std::map<std::string, double>& radius_table() {
  static const std::map<std::string, double> t = {
      // Bondi 1964
      {"H", 1.20}, {"D", 1.20}, {"HE", 1.40}, {"C", 1.70}, {"N", 1.55}, {"O", 1.52}, {"F", 1.47},
      {"NE", 1.54}, {"SI", 2.10}, {"P", 1.80}, {"S", 1.80}, {"CL", 1.75}, {"AR", 1.88}, {"AS", 1.85},
      {"SE", 1.90}, {"BR", 1.85}, {"KR", 2.02}, {"TE", 2.06}, {"I", 1.98}, {"XE", 2.16},
      {"NI", 1.63}, {"CU", 1.40}, {"ZN", 1.39}, {"PD", 1.63}, {"AG", 1.72}, {"CD", 1.58}, {"PT", 1.75},
      {"AU", 1.66}, {"HG", 1.55},
      // Mantina et al. 2009
      {"LI", 1.81}, {"NA", 2.27}, {"K", 2.75}, {"MG", 1.73}, {"CA", 2.31}, {"B", 1.92},
      // no standard vdW value: 2.0 A
      {"FE", 2.00}, {"MN", 2.00}, {"CO", 2.00},
  };
  return t;
}
bool two_letter_element(const std::string& s) { return s.size() == 2 && radius_table().count(s); }
}  // namespace

std::string element_from_atom_name(const std::string& name, const std::string& resname, bool aligned) {
  using detail::trim;
  using detail::upper;
  const std::string t = upper(trim(name));
  const std::string res = upper(trim(resname));
  if (t.empty()) return "";
  // Ion residues: residue named like a two-letter element, atom named like it too (ZN ZN, CL CL).
  if (two_letter_element(res) && t.compare(0, 2, res) == 0) return res;
  if (aligned && name.size() >= 2 && std::isalpha(static_cast<unsigned char>(name[0])) &&
      std::isalpha(static_cast<unsigned char>(name[1]))) {
    const std::string two = upper(name.substr(0, 2));
    // "FE  " in HEM; but "HG21" (a hydrogen) is not mercury: the name must be exactly the element.
    if (two_letter_element(two) && t == two) return two;
  }
  for (char c : t)
    if (std::isalpha(static_cast<unsigned char>(c))) return std::string(1, c);
  return "";
}

double element_radius(const std::string& element, double default_radius) {
  auto it = radius_table().find(detail::upper(element));
  return it == radius_table().end() ? default_radius : it->second;
}

std::size_t assign_radii(Molecule& mol, const RadiusOptions& o) {
  if (!(o.scale > 0)) throw InvalidArgument("assign_radii: scale must be positive, got " + std::to_string(o.scale));
  if (!(o.default_radius > 0)) throw InvalidArgument("assign_radii: default_radius must be positive, got " + std::to_string(o.default_radius));
  for (const auto& [k, r] : o.overrides)
    if (!(r > 0)) throw MeshError("assign_radii: override '" + k + "' has non-positive radius");
  std::size_t fallback = 0;
  for (auto& a : mol.atoms) {
    if (o.keep_file_radii && a.radius > 0) {
      a.radius *= o.scale;
      continue;
    }
    double r = -1;
    for (const auto& [k, v] : o.overrides) {
      const std::string K = detail::upper(k);
      if (K == a.resname + ":" + a.name || K == "*:" + a.name) r = v;
    }
    if (r < 0)
      for (const auto& [k, v] : o.overrides)
        if (detail::upper(k) == a.element) r = v;
    if (r < 0) {
      auto it = radius_table().find(a.element);
      if (it != radius_table().end()) {
        r = it->second;
      } else {
        r = o.default_radius;
        ++fallback;
      }
    }
    a.radius = r * o.scale;
  }
  return fallback;
}

}  // namespace gamer
