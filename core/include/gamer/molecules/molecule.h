#pragma once
// Atomic structures: PDB, PQR and mmCIF readers, and the atomic radius table.
//
// Formats:
// * PDB: wwPDB "Atomic Coordinate Entry Format" v3.3 (fixed columns: name 13-16, altLoc 17, resName
//   18-20, chainID 22, resSeq 23-26, iCode 27, x/y/z 31-38/39-46/47-54, occupancy 55-60, B 61-66,
//   element 77-78, charge 79-80). Old (pre-1996) files without the element column, with the entry id in
//   columns 73-80, are read too: the element is then derived from the atom name (see below).
// * PQR: as written by PDB2PQR and APBS: "ATOM serial name resName [chainID] resSeq x y z charge
//   radius", whitespace separated (free format, any number of decimals). Lines that do not split into
//   10 or 11 fields (e.g. coordinates running together) are read by PDB columns for everything up to
//   column 54, then charge and radius as the last two fields.
// * mmCIF: the atom_site loop (PDBx/mmCIF dictionary): group_PDB, type_symbol, label_/auth_ atom,
//   residue, chain and sequence ids, label_alt_id, Cartn_x/y/z, occupancy, pdbx_PDB_model_num.
//
// Element from an atom name (no element column, or PQR): a two-letter element (FE, ZN, CL, MG, ...)
// when the residue is named like it (ion residues) or, in PDB columns, when the name starts in column 13
// and is exactly the element ("FE  " in HEM); otherwise leading digits are skipped and the first letter
// is the element (" CA " is carbon, "1HH3" and "HG21" hydrogen).
#include <array>
#include <string>
#include <vector>

#include "gamer/types.h"

namespace gamer {

struct Atom {
  Vec3 position = Vec3::Zero();  // Angstrom
  double radius = 0.0;           // Angstrom; 0 = not set by the file (assign_radii fills it)
  double charge = 0.0;           // PQR charge (e), else formal charge or 0
  double occupancy = 1.0;
  std::string element;   // upper case, e.g. "C", "FE"
  std::string name;      // atom name, trimmed, e.g. "CA"
  std::string resname;   // residue name, trimmed
  std::string chain;     // chain id ("" if none)
  int resseq = 0;
  bool hetatm = false;
  int serial = 0;
  std::size_t line = 0;  // line of the file the atom was read from
};

struct MoleculeReadOptions {
  bool hetatm = false;           // also read HETATM records (ligands, ions, water)
  bool water = false;            // with hetatm: also keep HOH/WAT/DOD/TIP3 waters
  bool all_altlocs = false;      // false: keep the first alternate location of each atom only
  int model = 1;                 // model number to read (1 = first); 0 = all models
  std::vector<std::string> chains;  // keep only these chain ids (empty = all)
  bool hydrogens = true;         // false: drop H (and D) atoms
};

struct Molecule {
  std::vector<Atom> atoms;
  std::string path;
  std::string format;  // "pdb", "pqr" or "cif"
  bool has_radii = false;  // radii came from the file (PQR)
};

// Readers. Every malformed record throws FileError naming the file and line (what() = "path:line: ...").
Molecule read_pdb(const std::string& path, const MoleculeReadOptions& options = {});
Molecule read_pqr(const std::string& path, const MoleculeReadOptions& options = {});
Molecule read_mmcif(const std::string& path, const MoleculeReadOptions& options = {});
// By extension: .pdb/.ent -> PDB, .pqr -> PQR, .cif/.mmcif -> mmCIF (case-insensitive).
Molecule read_molecule(const std::string& path, const MoleculeReadOptions& options = {});

// Element symbol derived from an atom name and residue name. aligned = name is the raw 4-character
// PDB field (columns 13-16), where a two-letter element starts in column 13; otherwise (PQR tokens,
// mmCIF) only a residue named like the element (ZN, CL, NA, ...) gives a two-letter element.
std::string element_from_atom_name(const std::string& name, const std::string& resname, bool aligned = false);

struct RadiusOptions {
  bool keep_file_radii = true;  // keep radii read from a PQR (> 0); false: always use the table
  double default_radius = 1.8;  // element not in the table (and no override)
  // Overrides, tried first: element symbol ("FE"), "RES:NAME" ("HEM:FE") or "*:NAME" (any residue).
  std::vector<std::pair<std::string, double>> overrides;
  double scale = 1.0;  // multiply every radius (e.g. to use a fraction of vdW)
};

// Radius table: Bondi (J. Phys. Chem. 68, 441, 1964) van der Waals radii for H C N O F P S Cl Se Br I
// and noble gases; Mantina et al. (J. Phys. Chem. A 113, 5806, 2009) for the main-group metals
// Li Na K Mg Ca; Bondi's values for Ni Cu Zn; 2.0 A for Fe and Mn (no standard vdW value). Unknown
// elements get RadiusOptions::default_radius.
double element_radius(const std::string& element, double default_radius = RadiusOptions{}.default_radius);

// Fills atom.radius for every atom whose radius is 0 (all atoms if !keep_file_radii). Returns the number
// of atoms that fell back to default_radius. Throws MeshError for a non-positive override or scale.
std::size_t assign_radii(Molecule& molecule, const RadiusOptions& options = {});

}  // namespace gamer
