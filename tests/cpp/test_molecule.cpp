#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "gamer/error.h"
#include "gamer/molecules/molecular_surface.h"
#include "gamer/molecules/molecule.h"
#include "molecule_mesh_checks.h"

using namespace gamer;
using gamer::testing::data_dir;
using gamer::testing::is_closed_oriented_manifold;
using gamer::testing::volume_of;

namespace {
std::string protein(const std::string& f) { return data_dir() + "/proteins/" + f; }

std::string temp_file(const std::string& name, const std::string& text) {
  const std::string p = ::testing::TempDir() + "gamer_molecule_" + name;
  std::ofstream(p) << text;
  return p;
}

template <class F>
std::string error_of(F f) {
  try {
    f();
  } catch (const FileError& e) {
    return e.what();
  } catch (const MeshError& e) {
    return std::string("MeshError: ") + e.what();
  }
  return "no error";
}

std::size_t count_records(const std::string& path, const std::string& rec) {
  std::ifstream in(path);
  std::size_t n = 0;
  for (std::string l; std::getline(in, l);) n += l.rfind(rec, 0) == 0;
  return n;
}
}  // namespace

TEST(MoleculeRead, EveryProteinFileReads) {
  for (const char* f : {"1CID.pdb", "1UBQ.pdb", "1crn.pdb", "2jho.pdb", "2jho_remediated.pdb", "ACE.pdb",
                        "1ajj.pqr", "2jho.pqr", "fas2.pqr", "lys1_charges.pqr", "ubq_charmm.pqr"}) {
    MoleculeReadOptions o;
    o.hetatm = true;
    o.water = true;
    o.all_altlocs = true;
    Molecule m = read_molecule(protein(f), o);
    EXPECT_EQ(m.atoms.size(), count_records(protein(f), "ATOM") + count_records(protein(f), "HETATM")) << f;
    for (const auto& a : m.atoms) {
      EXPECT_FALSE(a.element.empty()) << f << ":" << a.line;
      EXPECT_TRUE(a.position.allFinite());
    }
  }
}

TEST(MoleculeRead, PdbDefaultsAtomsOnlyFirstAltloc) {
  // 2JHO: 1227 protein ATOM records of which GLU 83 and ASN 132 have A/B altlocs.
  Molecule m = read_pdb(protein("2jho.pdb"));
  std::size_t atom_records = count_records(protein("2jho.pdb"), "ATOM");
  std::size_t b_records = 0;
  {
    std::ifstream in(protein("2jho.pdb"));
    for (std::string l; std::getline(in, l);)
      if (l.rfind("ATOM", 0) == 0 && l.size() > 16 && l[16] == 'B') ++b_records;
  }
  EXPECT_GT(b_records, 0u);
  EXPECT_EQ(m.atoms.size(), atom_records - b_records);
  for (const auto& a : m.atoms) EXPECT_FALSE(a.hetatm);
  // Remediated file orders the altloc atoms differently but keeps the same A atoms.
  Molecule r = read_pdb(protein("2jho_remediated.pdb"));
  EXPECT_EQ(r.atoms.size(), m.atoms.size());
  MoleculeReadOptions het;
  het.hetatm = true;
  Molecule h = read_pdb(protein("2jho.pdb"), het);
  std::size_t fe = 0, water = 0;
  for (const auto& a : h.atoms) {
    fe += a.element == "FE";
    water += a.resname == "HOH";
  }
  EXPECT_EQ(fe, 1u);
  EXPECT_EQ(water, 0u);  // waters need water = true
}

TEST(MoleculeRead, OldLayoutWithoutElementColumn) {
  Molecule u = read_pdb(protein("1UBQ.pdb"));
  EXPECT_EQ(u.atoms.size(), 602u);
  EXPECT_EQ(u.atoms[0].name, "N");
  EXPECT_EQ(u.atoms[1].element, "C");  // CA is carbon alpha, not calcium
  EXPECT_EQ(u.atoms[0].chain, "");
  EXPECT_NEAR(u.atoms[0].position.x(), 27.340, 1e-9);
  Molecule ace = read_pdb(protein("ACE.pdb"));
  EXPECT_EQ(ace.atoms.size(), 22u);
  EXPECT_EQ(ace.atoms[0].name, "1HH3");
  EXPECT_EQ(ace.atoms[0].element, "H");
  MoleculeReadOptions noh;
  noh.hydrogens = false;
  std::size_t heavy = 0;
  for (const auto& a : ace.atoms) heavy += a.element != "H";
  EXPECT_EQ(read_pdb(protein("ACE.pdb"), noh).atoms.size(), heavy);
}

TEST(MoleculeRead, ElementFromNames) {
  EXPECT_EQ(element_from_atom_name(" CA ", "ALA", true), "C");
  EXPECT_EQ(element_from_atom_name("CA  ", "CA", true), "CA");
  EXPECT_EQ(element_from_atom_name("FE  ", "HEM", true), "FE");
  EXPECT_EQ(element_from_atom_name("HG21", "THR", true), "H");
  EXPECT_EQ(element_from_atom_name("ZN", "ZN", false), "ZN");
  EXPECT_EQ(element_from_atom_name("CA", "GLY", false), "C");
  EXPECT_EQ(element_from_atom_name("1HH3", "ACE", false), "H");
}

TEST(MoleculeRead, PqrRadiiAndChargesAndFreeFormat) {
  Molecule m = read_pqr(protein("1ajj.pqr"));
  ASSERT_EQ(m.atoms.size(), 519u);
  EXPECT_EQ(m.atoms[0].name, "N");
  EXPECT_NEAR(m.atoms[0].position.x(), -0.169, 1e-12);
  EXPECT_NEAR(m.atoms[0].charge, -0.07, 1e-12);
  EXPECT_NEAR(m.atoms[0].radius, 1.85, 1e-12);
  EXPECT_NEAR(m.atoms[1].radius, 0.2245, 1e-12);
  Molecule l = read_pqr(protein("lys1_charges.pqr"));
  EXPECT_EQ(l.atoms.size(), 1323u);
  double q = 0;
  for (const auto& a : l.atoms) q += a.charge;
  EXPECT_NEAR(l.atoms[0].radius, 1.5, 1e-12);
  EXPECT_NEAR(l.atoms[0].charge, -0.32, 1e-12);
  // Fixed-column variant (coordinates running together) with a chain id.
  auto p = temp_file("fixed.pqr",
                     "ATOM      1  N   MET A   1    -127.340-124.430-102.614 -0.3000 1.8500\n"
                     "ATOM      2  CA  MET A   1      26.266  25.413   2.842  0.2100 1.9000\n");
  Molecule f = read_pqr(p);
  ASSERT_EQ(f.atoms.size(), 2u);
  EXPECT_NEAR(f.atoms[0].position.y(), -124.43, 1e-9);
  EXPECT_EQ(f.atoms[0].chain, "A");
  EXPECT_NEAR(f.atoms[0].radius, 1.85, 1e-12);
  EXPECT_EQ(f.atoms[1].chain, "A");
  EXPECT_NEAR(f.atoms[1].charge, 0.21, 1e-12);
}

TEST(MoleculeRead, ChainFilterAndModels) {
  auto p = temp_file("models.pdb",
                     "MODEL        1\n"
                     "ATOM      1  N   GLY A   1       1.000   2.000   3.000  1.00  0.00           N\n"
                     "ATOM      2  CA  GLY B   1       1.500   2.000   3.000  1.00  0.00           C\n"
                     "ENDMDL\n"
                     "MODEL        2\n"
                     "ATOM      1  N   GLY A   1       9.000   2.000   3.000  1.00  0.00           N\n"
                     "ATOM      2  CA  GLY B   1       9.500   2.000   3.000  1.00  0.00           C\n"
                     "ENDMDL\n");
  EXPECT_EQ(read_pdb(p).atoms.size(), 2u);
  EXPECT_EQ(read_pdb(p).atoms[0].position.x(), 1.0);
  MoleculeReadOptions o;
  o.model = 2;
  EXPECT_EQ(read_pdb(p, o).atoms[0].position.x(), 9.0);
  o.model = 0;
  EXPECT_EQ(read_pdb(p, o).atoms.size(), 4u);
  o.model = 1;
  o.chains = {"B"};
  auto b = read_pdb(p, o);
  ASSERT_EQ(b.atoms.size(), 1u);
  EXPECT_EQ(b.atoms[0].name, "CA");
}

// mmCIF made from 1crn.pdb (the same atoms, written as an atom_site loop with quoted names and '?').
TEST(MoleculeRead, MmcifMatchesPdb) {
  Molecule pdb = read_pdb(protein("1crn.pdb"));
  std::ostringstream cif;
  cif << "data_1CRN\n#\n_entry.id 1CRN\n#\nloop_\n_atom_site.group_PDB\n_atom_site.id\n_atom_site.type_symbol\n"
         "_atom_site.label_atom_id\n_atom_site.label_alt_id\n_atom_site.label_comp_id\n_atom_site.label_asym_id\n"
         "_atom_site.auth_seq_id\n_atom_site.pdbx_PDB_ins_code\n_atom_site.Cartn_x\n_atom_site.Cartn_y\n"
         "_atom_site.Cartn_z\n_atom_site.occupancy\n_atom_site.auth_asym_id\n_atom_site.pdbx_PDB_model_num\n";
  for (const auto& a : pdb.atoms) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "ATOM %d %s \"%s\" . %s A %d ? %.3f %.3f %.3f %.2f %s 1\n", a.serial,
                  a.element.c_str(), a.name.c_str(), a.resname.c_str(), a.resseq, a.position.x(), a.position.y(),
                  a.position.z(), a.occupancy, a.chain.c_str());
    cif << buf;
  }
  cif << "#\nloop_\n_other.x\n1\n";
  Molecule m = read_molecule(temp_file("1crn.cif", cif.str()));
  ASSERT_EQ(m.atoms.size(), pdb.atoms.size());
  for (std::size_t i = 0; i < m.atoms.size(); ++i) {
    EXPECT_EQ(m.atoms[i].name, pdb.atoms[i].name);
    EXPECT_EQ(m.atoms[i].element, pdb.atoms[i].element);
    EXPECT_EQ(m.atoms[i].chain, pdb.atoms[i].chain);
    EXPECT_EQ(m.atoms[i].resseq, pdb.atoms[i].resseq);
    EXPECT_NEAR((m.atoms[i].position - pdb.atoms[i].position).norm(), 0, 1e-9);
  }
}

// Found by fuzzing (tests/fuzz/regressions/mmcif): a tag of another category inside the atom_site
// loop, shorter than "_atom_site.", was cut at column 11 (std::out_of_range)...
TEST(MoleculeRead, MmcifTagOfAnotherCategoryAndNamelessAtom) {
  const std::string p = temp_file("mixed.cif", "data_X\nloop_\n_atom_site.id\n_x\n_atom_site.Cartn_x\n1 2 3\n");
  EXPECT_EQ(error_of([&] { read_mmcif(p); }), p + ":4: atom_site loop has the tag _x of another category");
  // ... and a row whose atom name is absent gave a nameless atom (PDB refuses an empty name too)
  const std::string q = temp_file("noname.cif", "data_X\nloop_\n_atom_site.label_atom_id\n_atom_site.type_symbol\n"
                                                "_atom_site.Cartn_x\n_atom_site.Cartn_y\n_atom_site.Cartn_z\n"
                                                "CA C 1 2 3\n? C 1 2 3\n");
  EXPECT_EQ(error_of([&] { read_mmcif(q); }), q + ":9: atom_site row has no atom name ('.' or '?')");
}

// A ligand-only file (HETATM records) and a file of waters are valid, but read with the default
// options they would give no atom: the error names the option that reads them, in all three formats.
TEST(MoleculeRead, OnlyHetatmOrWaterNamesTheOptionThatReadsThem) {
  const std::string zn = "HETATM    1 ZN    ZN A 201      10.000  11.000  12.000  1.00  0.00          ZN\n";
  const std::string hoh = "HETATM    2  O   HOH A 301       1.000   2.000   3.000  1.00  0.00           O\n";
  const std::string p = temp_file("ligand.pdb", "HEADER    ligand\n" + zn + hoh);
  EXPECT_EQ(error_of([&] { read_pdb(p); }),
            p + ":2: no ATOM records, only 2 HETATM records (ligands, ions, waters), which are read only with "
                "the hetatm option on (pygamer: hetatm=True; Blender: Import Molecule > HETATM Records)");
  MoleculeReadOptions het;
  het.hetatm = true;
  EXPECT_EQ(read_pdb(p, het).atoms.size(), 1u);  // the zinc; the water needs water = true
  const std::string w = temp_file("water.pdb", hoh);
  EXPECT_EQ(error_of([&] { read_pdb(w, het); }),
            w + ":1: every atom left is in a water (1 atom of HOH, WAT, ...), and waters are read only with the "
                "water option on (pygamer: water=True; Blender: Import Molecule > Waters)");
  het.water = true;
  EXPECT_EQ(read_pdb(w, het).atoms.size(), 1u);
  const std::string q = temp_file("ligand.pqr", "HETATM 1 ZN ZN 201 10.0 11.0 12.0 2.0 1.39\n");
  EXPECT_NE(error_of([&] { read_pqr(q); }).find(q + ":1: no ATOM records, only 1 HETATM record (ligands"), std::string::npos);
  const std::string c = temp_file("ligand.cif",
                                  "data_x\nloop_\n_atom_site.group_PDB\n_atom_site.type_symbol\n_atom_site.label_atom_id\n"
                                  "_atom_site.label_comp_id\n_atom_site.Cartn_x\n_atom_site.Cartn_y\n_atom_site.Cartn_z\n"
                                  "HETATM ZN ZN ZN 10.0 11.0 12.0\n");
  EXPECT_NE(error_of([&] { read_mmcif(c); }).find(c + ":10: no ATOM records, only 1 HETATM record (ligands"), std::string::npos);
  // ATOM records that other options leave out (another chain) keep giving an empty molecule.
  MoleculeReadOptions chain_z;
  chain_z.chains = {"Z"};
  const std::string a = temp_file("atom_and_ligand.pdb",
                                  "ATOM      1  N   GLY A   1       1.000   2.000   3.000  1.00  0.00           N\n" + zn);
  EXPECT_TRUE(read_pdb(a, chain_z).atoms.empty());
}

TEST(MoleculeRead, MalformedLinesNameFileAndLine) {
  auto p = temp_file("bad.pdb",
                     "HEADER    test\n"
                     "ATOM      1  N   GLY A   1       1.000   2.000   3.000  1.00  0.00           N\n"
                     "ATOM      2  CA  GLY A   1       1.500   x.000   3.000  1.00  0.00           C\n");
  EXPECT_EQ(error_of([&] { read_pdb(p); }), p + ":3: bad y coordinate (columns 39-46) 'x.000'");
  auto s = temp_file("short.pdb", "ATOM      1  N   GLY A   1       1.000   2.000\n");
  EXPECT_NE(error_of([&] { read_pdb(s); }).find(s + ":1: ATOM record has 46 columns"), std::string::npos);
  auto e = temp_file("empty.pdb", "HEADER only\n");
  EXPECT_EQ(error_of([&] { read_pdb(e); }), e + ":1: no ATOM or HETATM records");
  auto q = temp_file("bad.pqr", "REMARK x\nATOM 1 N GLY 1 1.0 2.0 3.0 -0.3\n");
  EXPECT_NE(error_of([&] { read_pqr(q); }).find(q + ":2: PQR record needs 10 or 11"), std::string::npos);
  auto q2 = temp_file("bad2.pqr", "ATOM 1 N GLY 1 1.0 2.0 3.0 -0.3 abc\n");
  EXPECT_EQ(error_of([&] { read_pqr(q2); }), q2 + ":1: bad radius 'abc'");
  auto q3 = temp_file("bad3.pqr", "ATOM 1 N GLY 1 1.0 2.0 3.0 -0.3 -1.5\n");
  EXPECT_NE(error_of([&] { read_pqr(q3); }).find(q3 + ":1: negative radius"), std::string::npos);
  auto c = temp_file("bad.cif",
                     "data_x\nloop_\n_atom_site.group_PDB\n_atom_site.label_atom_id\n_atom_site.Cartn_x\n"
                     "_atom_site.Cartn_y\n_atom_site.Cartn_z\nATOM N 1.0 2.0 3.0\nATOM CA 1.0 zz 3.0\n");
  EXPECT_EQ(error_of([&] { read_mmcif(c); }), c + ":9: bad atom_site Cartn_y 'zz'");
  auto c2 = temp_file("bad2.cif", "data_x\nloop_\n_atom_site.group_PDB\n_atom_site.Cartn_x\nATOM 1\n");
  EXPECT_NE(error_of([&] { read_mmcif(c2); }).find(c2 + ":2: atom_site loop has no _atom_site.Cartn_y"),
            std::string::npos);
  auto c3 = temp_file("bad3.cif", "data_x\n_cell.a 1\n");
  EXPECT_EQ(error_of([&] { read_mmcif(c3); }), c3 + ":0: no atom_site loop (loop_ with _atom_site.* tags)");
  auto c4 = temp_file("bad4.cif",
                      "data_x\nloop_\n_atom_site.label_atom_id\n_atom_site.Cartn_x\n_atom_site.Cartn_y\n"
                      "_atom_site.Cartn_z\nN 1 2 3\nCA 1 2\n");
  EXPECT_NE(error_of([&] { read_mmcif(c4); }).find(c4 + ":8: atom_site loop ends with an incomplete row"),
            std::string::npos);
  EXPECT_EQ(error_of([&] { read_molecule("/nonexistent/x.pdb"); }), "/nonexistent/x.pdb:0: cannot open file");
  EXPECT_NE(error_of([&] { read_molecule("x.xyz"); }).find("unknown molecule file extension '.xyz'"),
            std::string::npos);
}

TEST(MoleculeRadii, TableOverridesAndFallback) {
  Molecule m = read_pdb(protein("2jho.pdb"), MoleculeReadOptions{true, false, false, 1, {}, true});
  RadiusOptions o;
  o.overrides = {{"HEM:FE", 1.5}, {"S", 1.9}};
  EXPECT_EQ(assign_radii(m, o), 0u);
  for (const auto& a : m.atoms) {
    if (a.element == "C") { EXPECT_EQ(a.radius, 1.70); }
    if (a.element == "N") { EXPECT_EQ(a.radius, 1.55); }
    if (a.element == "O") { EXPECT_EQ(a.radius, 1.52); }
    if (a.element == "S") { EXPECT_EQ(a.radius, 1.9); }
    if (a.element == "FE") { EXPECT_EQ(a.radius, 1.5); }
    if (a.element == "ZN") { EXPECT_EQ(a.radius, 1.39); }
  }
  Molecule p = read_pqr(protein("1ajj.pqr"));
  assign_radii(p);
  EXPECT_NEAR(p.atoms[0].radius, 1.85, 1e-12);  // file radius kept
  RadiusOptions table;
  table.keep_file_radii = false;
  assign_radii(p, table);
  EXPECT_EQ(p.atoms[0].radius, 1.55);
  Molecule x;
  x.atoms.resize(1);
  x.atoms[0].element = "XX";
  EXPECT_EQ(assign_radii(x), 1u);
  EXPECT_EQ(x.atoms[0].radius, 1.8);
  RadiusOptions bad;
  bad.overrides = {{"C", -1.0}};
  EXPECT_THROW(assign_radii(x, bad), MeshError);
}
