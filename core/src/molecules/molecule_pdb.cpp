// PDB reader (wwPDB format v3.3 fixed columns; old layouts without the element column).
#include <algorithm>
#include <cctype>

#include "gamer/molecules/molecule.h"
#include "molecules/line_records.h"
#include "molecules/molecule_common.h"

namespace gamer {

namespace {
std::string column(const std::string& line, std::size_t first, std::size_t last) {  // 1-based, inclusive
  if (line.size() < first) return "";
  return line.substr(first - 1, std::min(last, line.size()) - first + 1);
}
}  // namespace

Molecule read_pdb(const std::string& path, const MoleculeReadOptions& options) {
  using namespace detail;
  const auto record = [&](const std::string& line, std::size_t lineno) -> std::string {
    const std::string rec = column(line, 1, 6);
    if (rec == "MODEL " || rec == "MODEL") return "MODEL";
    const bool atom = rec == "ATOM  " || rec == "ATOM";
    if (!atom && rec != "HETATM") return "";
    if (line.size() < 54)
      throw FileError(path, lineno, trim(rec) + " record has " + std::to_string(line.size()) +
                                        " columns, coordinates need 54 (x 31-38, y 39-46, z 47-54)");
    return atom ? "ATOM" : "HETATM";
  };
  const auto parse = [&](const std::string& line, std::size_t lineno, Atom& a) {
    const std::string serial = trim(column(line, 7, 11));
    a.serial = serial.empty() ? 0 : std::atoi(serial.c_str());
    const std::string name_field = column(line, 13, 16);
    a.name = trim(name_field);
    if (a.name.empty()) throw FileError(path, lineno, "empty atom name (columns 13-16)");
    const char altloc = column(line, 17, 17)[0];
    a.resname = trim(column(line, 18, 20));
    a.chain = trim(column(line, 22, 22));
    const std::string rs = trim(column(line, 23, 26));
    a.resseq = rs.empty() ? 0 : parse_int(rs, path, lineno, "residue number (columns 23-26)");
    a.position = Vec3(parse_double(column(line, 31, 38), path, lineno, "x coordinate (columns 31-38)"),
                      parse_double(column(line, 39, 46), path, lineno, "y coordinate (columns 39-46)"),
                      parse_double(column(line, 47, 54), path, lineno, "z coordinate (columns 47-54)"));
    const std::string occ = trim(column(line, 55, 60));
    if (!occ.empty()) a.occupancy = parse_double(occ, path, lineno, "occupancy (columns 55-60)");
    std::string el = upper(trim(column(line, 77, 78)));
    // Old files put the entry id in columns 73-80: an "element" must be letters only.
    if (!el.empty() && !std::all_of(el.begin(), el.end(), [](char c) { return std::isalpha(c); })) el.clear();
    a.element = el.empty() ? element_from_atom_name(name_field, a.resname, true) : el;
    if (a.element.empty())
      throw FileError(path, lineno, "cannot tell the element of atom '" + a.name + "'");
    const std::string ch = trim(column(line, 79, 80));
    if (ch.size() == 2 && std::isdigit(ch[0]) && (ch[1] == '+' || ch[1] == '-'))
      a.charge = (ch[1] == '-' ? -1 : 1) * (ch[0] - '0');
    return altloc;
  };
  return read_line_records(path, "pdb", options, record, parse);
}

Molecule read_molecule(const std::string& path, const MoleculeReadOptions& options) {
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : detail::upper(path.substr(dot + 1));
  if (ext == "PDB" || ext == "ENT") return read_pdb(path, options);
  if (ext == "PQR") return read_pqr(path, options);
  if (ext == "CIF" || ext == "MMCIF") return read_mmcif(path, options);
  throw FileError(path, 0, "unknown molecule file extension '." + (dot == std::string::npos ? std::string() : path.substr(dot + 1)) +
                               "' (expected .pdb, .ent, .pqr, .cif or .mmcif)");
}

}  // namespace gamer
