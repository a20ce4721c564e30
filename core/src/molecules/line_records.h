#pragma once
// The loop the one-record-a-line readers (PDB, PQR) share (not installed): which lines are atoms,
// which model they belong to, which the options keep, and the messages for a file with none.
#include <string>
#include <utility>

#include "gamer/error.h"
#include "gamer/molecules/molecule.h"
#include "molecules/molecule_common.h"

namespace gamer::detail {

// Reads the molecule of `path` a line at a time. record(line, lineno) names the line's record:
// "MODEL" starts the next model, "ATOM" and "HETATM" are atoms, anything else is passed over; it
// may throw FileError for a record it cannot read in any model (PDB: too few columns).
// parse(line, lineno, atom) fills in the fields of an atom of the model asked for (line and hetatm
// are set) and returns its alternate location (' ' for none). The result has the path and
// `format`; FileError when the file has no ATOM or HETATM record, or when the options keep none.
template <class Record, class Parse>
Molecule read_line_records(const std::string& path, const char* format, const MoleculeReadOptions& options,
                           Record&& record, Parse&& parse) {
  auto in = open_text(path);
  Molecule mol;
  mol.path = path;
  mol.format = format;
  AtomFilter filter(options);
  std::string line;
  std::size_t lineno = 0;
  bool any_record = false;
  while (next_line(in, line, lineno)) {
    const std::string rec = record(line, lineno);
    if (rec == "MODEL") {
      filter.model_start();
      continue;
    }
    if (rec != "ATOM" && rec != "HETATM") continue;
    any_record = true;
    if (!filter.in_model()) continue;
    Atom a;
    a.line = lineno;
    a.hetatm = rec == "HETATM";
    const char altloc = parse(line, lineno, a);
    if (filter.keep(a, altloc)) mol.atoms.push_back(std::move(a));
  }
  if (!any_record) throw FileError(path, lineno, "no ATOM or HETATM records");
  filter.check_something_kept(mol, path);
  return mol;
}

}  // namespace gamer::detail
