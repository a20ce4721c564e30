// PQR reader: whitespace-separated fields as PDB2PQR and APBS write them, with a fixed-column fallback.
#include <sstream>
#include <vector>

#include "gamer/molecules/molecule.h"
#include "molecules/line_records.h"
#include "molecules/molecule_common.h"

namespace gamer {

Molecule read_pqr(const std::string& path, const MoleculeReadOptions& options) {
  using namespace detail;
  std::vector<std::string> tok;  // the whitespace-separated fields of the line that record() named
  const auto record = [&](const std::string& line, std::size_t) -> std::string {
    std::istringstream ss(line);
    tok.clear();
    for (std::string t; ss >> t;) tok.push_back(t);
    return tok.empty() ? "" : upper(tok[0]);
  };
  const auto parse = [&](const std::string& line, std::size_t lineno, Atom& a) {
    char altloc = ' ';
    bool ok = false;
    if (tok.size() == 10 || tok.size() == 11) {
      // ATOM serial name resName [chain] resSeq x y z charge radius
      const bool chain = tok.size() == 11;
      char* end = nullptr;
      std::strtod(tok[chain ? 6 : 5].c_str(), &end);
      if (*end == '\0') {
        a.serial = std::atoi(tok[1].c_str());
        a.name = tok[2];
        a.resname = tok[3];
        if (chain) a.chain = tok[4];
        const std::size_t r = chain ? 5 : 4;
        a.resseq = parse_int(tok[r], path, lineno, "residue number", true);
        a.position = Vec3(parse_double(tok[r + 1], path, lineno, "x coordinate"),
                          parse_double(tok[r + 2], path, lineno, "y coordinate"),
                          parse_double(tok[r + 3], path, lineno, "z coordinate"));
        a.charge = parse_double(tok[r + 4], path, lineno, "charge");
        a.radius = parse_double(tok[r + 5], path, lineno, "radius");
        ok = true;
      }
    }
    if (!ok) {
      // Fixed columns up to 54 (as PDB), then charge and radius as the last two fields.
      if (line.size() < 54 || tok.size() < 3)
        throw FileError(path, lineno, "PQR record needs 10 or 11 whitespace-separated fields (ATOM serial name "
                                      "resName [chain] resSeq x y z charge radius) or PDB columns; found " +
                                          std::to_string(tok.size()) + " fields");
      a.name = trim(line.substr(12, 4));
      altloc = line[16];
      a.resname = trim(line.substr(17, 3));
      a.chain = trim(line.substr(21, 1));
      a.resseq = parse_int(line.substr(22, 4), path, lineno, "residue number (columns 23-26)", true);
      a.position = Vec3(parse_double(line.substr(30, 8), path, lineno, "x coordinate (columns 31-38)"),
                        parse_double(line.substr(38, 8), path, lineno, "y coordinate (columns 39-46)"),
                        parse_double(line.substr(46, 8), path, lineno, "z coordinate (columns 47-54)"));
      std::istringstream rest(line.substr(54));
      std::vector<std::string> r;
      for (std::string t; rest >> t;) r.push_back(t);
      if (r.size() < 2) throw FileError(path, lineno, "PQR record has no charge and radius after column 54");
      a.charge = parse_double(r[r.size() - 2], path, lineno, "charge");
      a.radius = parse_double(r[r.size() - 1], path, lineno, "radius");
    }
    if (a.radius < 0) throw FileError(path, lineno, "negative radius " + std::to_string(a.radius));
    a.element = element_from_atom_name(a.name, a.resname, false);
    if (a.element.empty()) throw FileError(path, lineno, "cannot tell the element of atom '" + a.name + "'");
    return altloc;
  };
  Molecule mol = read_line_records(path, "pqr", options, record, parse);
  mol.has_radii = true;
  return mol;
}

}  // namespace gamer
