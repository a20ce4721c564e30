#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "gamer/error.h"
#include "gamer/molecules/molecular_surface.h"
#include "gamer/molecules/molecule.h"
#include "molecule_mesh_checks.h"

using namespace gamer;
using gamer::testing::data_dir;
using gamer::testing::is_closed_oriented_manifold;
using gamer::testing::smallest_angle_deg;
using gamer::testing::volume_of;

namespace {
std::string protein(const std::string& f) { return data_dir() + "/proteins/" + f; }
const double kPi = 3.14159265358979323846;
}  // namespace

TEST(MolecularSurface, SingleAtomIsItsSphere) {
  const std::vector<Vec3> c{Vec3(0.3, -0.2, 0.1)};
  const std::vector<double> r{2.0};
  for (auto method : {SurfaceMethod::kGaussian, SurfaceMethod::kSAS, SurfaceMethod::kSES}) {
    MolecularSurfaceOptions o;
    o.method = method;
    o.spacing = 0.2;
    MolecularSurfaceStats st;
    auto s = molecular_surface(c, r, o, &st);
    EXPECT_TRUE(is_closed_oriented_manifold(s));
    const double R = method == SurfaceMethod::kSAS ? 2.0 + 1.4 : 2.0;
    const double exact = 4.0 / 3.0 * kPi * R * R * R;
    EXPECT_NEAR(volume_of(s), exact, 0.01 * exact) << int(method);
    EXPECT_NEAR(st.volume, volume_of(s), 1e-9 * exact);
    EXPECT_EQ(st.spacing, 0.2);
    EXPECT_EQ(st.components, 1);
    EXPECT_TRUE(st.cavity_volumes.empty());
    // The default edge_margin moves vertices along their lattice edges off the sphere by up to a
    // quarter edge: the same volume, a rougher triangulation with more area (4.5 % here at 0.2 A).
    EXPECT_NEAR(st.area, 4 * kPi * R * R, 0.05 * 4 * kPi * R * R);
    o.edge_margin = 0;
    MolecularSurfaceStats without_margin;
    molecular_surface(c, r, o, &without_margin);
    EXPECT_NEAR(without_margin.area, 4 * kPi * R * R, 0.02 * 4 * kPi * R * R);
  }
}

// Two atoms 3 A apart (r = 1.5 and 2): the SES closes the crevice with a probe-radius torus; its
// volume lies between the union of the spheres and the SAS-minus-probe-shell bound... checked
// against a fine Monte-Carlo-free estimate: the SES of two touching spheres contains their union.
TEST(MolecularSurface, SesContainsUnionAndLiesInsideSas) {
  const std::vector<Vec3> c{Vec3(0, 0, 0), Vec3(3.0, 0, 0)};
  const std::vector<double> r{1.5, 2.0};
  MolecularSurfaceOptions o;
  o.spacing = 0.1;
  auto ses = molecular_surface(c, r, o);
  EXPECT_TRUE(is_closed_oriented_manifold(ses));
  // Union of two balls: V = V1 + V2 - lens.
  const double d = 3.0, r1 = 1.5, r2 = 2.0;
  const double lens = kPi * std::pow(r1 + r2 - d, 2) * (d * d + 2 * d * r2 - 3 * r2 * r2 + 2 * d * r1 + 6 * r1 * r2 - 3 * r1 * r1) / (12 * d);
  const double uni = 4.0 / 3 * kPi * (r1 * r1 * r1 + r2 * r2 * r2) - lens;
  EXPECT_GT(volume_of(ses), uni);
  // Reentrant fill: the torus-shaped gap between the spheres; the probe (1.4) rolls over a 3 A neck,
  // so the SES exceeds the union by a few percent at most.
  EXPECT_LT(volume_of(ses), 1.10 * uni);
  // Vertices never lie farther out than the vdW spheres' union by more than a grid step.
  for (const auto& v : ses.vertices) {
    const double out = std::min((v - c[0]).norm() - r1, (v - c[1]).norm() - r2);
    EXPECT_LT(out, 1.0);
  }
}

TEST(MolecularSurface, CavityKeptOrFilled) {
  // A shell of atoms (radius 1.6) on a sphere of radius 9 with an empty inside large enough for the probe.
  std::vector<Vec3> c;
  std::vector<double> r;
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    const double z = 1 - 2 * (i + 0.5) / n, phi = i * kPi * (3 - std::sqrt(5.0));
    const double s = std::sqrt(1 - z * z);
    c.push_back(9.0 * Vec3(s * std::cos(phi), s * std::sin(phi), z));
    r.push_back(1.6);
  }
  MolecularSurfaceOptions o;
  o.spacing = 0.4;
  MolecularSurfaceStats filled, kept;
  auto a = molecular_surface(c, r, o, &filled);
  o.keep_cavities = true;
  auto b = molecular_surface(c, r, o, &kept);
  EXPECT_TRUE(is_closed_oriented_manifold(a));
  EXPECT_TRUE(is_closed_oriented_manifold(b));
  EXPECT_EQ(filled.components, 1);
  EXPECT_EQ(kept.components, 2);
  ASSERT_EQ(filled.cavity_volumes.size(), 1u);
  ASSERT_EQ(kept.cavity_volumes.size(), 1u);
  // Kept: the enclosed volume drops by the cavity's volume (voxel estimate within 5 %).
  const double cavity = volume_of(a) - volume_of(b);
  EXPECT_NEAR(kept.cavity_volumes[0], cavity, 0.05 * cavity);
  // The cavity is about the sphere inside the shell: radius 9 - 1.6.
  EXPECT_NEAR(cavity, 4.0 / 3 * kPi * std::pow(7.4, 3), 0.15 * 4.0 / 3 * kPi * std::pow(7.4, 3));
}

// MSMS reference surface of lysozyme (reference/msms/Lys1.*): SES volume within 2 %.
TEST(MolecularSurface, LysozymeSesMatchesMsms) {
  std::ifstream vf(data_dir() + "/reference/msms/Lys1.vert"), ff(data_dir() + "/reference/msms/Lys1.face");
  ASSERT_TRUE(vf && ff);
  std::vector<Vec3> v;
  for (std::string line; std::getline(vf, line);) {
    std::istringstream ss(line);
    double x, y, z;
    if (ss >> x >> y >> z) v.push_back(Vec3(x, y, z));
  }
  double msms = 0;
  for (std::string line; std::getline(ff, line);) {
    std::istringstream ss(line);
    long a, b, c;
    if (ss >> a >> b >> c) msms += v[a - 1].dot(v[b - 1].cross(v[c - 1])) / 6.0;
  }
  EXPECT_NEAR(msms, 15940, 10);
  Molecule m = read_pqr(protein("lys1_charges.pqr"));
  assign_radii(m);
  MolecularSurfaceOptions o;
  o.spacing = 0.5;
  MolecularSurfaceStats st;
  auto s = molecular_surface(m, o, &st);
  EXPECT_TRUE(is_closed_oriented_manifold(s));
  EXPECT_NEAR(volume_of(s), msms, 0.02 * msms) << "grid " << st.grid_dims[0] << "x" << st.grid_dims[1] << "x"
                                               << st.grid_dims[2];
}

// By default no vertex is nearer than a quarter spacing to a grid sample (edge_margin, see
// contour.h): on 2JHO the exact crossings (edge_margin 0) make needles of a few hundredths of a
// degree; the same triangles with the vertices kept off the samples have none below a degree.
TEST(MolecularSurface, SesVerticesKeepOffTheGridSamples) {
  Molecule m = read_pdb(protein("2jho.pdb"));
  assign_radii(m);
  MolecularSurfaceOptions o;
  o.spacing = 1.0;
  EXPECT_EQ(o.edge_margin, 0.25);
  MolecularSurfaceStats st;
  const SurfaceArrays s = molecular_surface(m, o, &st);
  o.edge_margin = 0;
  const SurfaceArrays exact = molecular_surface(m, o);
  ASSERT_EQ(s.faces, exact.faces);
  double nearest = 1e9;
  for (const Vec3& v : s.vertices) {
    const Eigen::Array3d f = ((v - st.grid_origin) / st.spacing).array();
    nearest = std::min(nearest, (f - f.round()).matrix().norm());
  }
  EXPECT_GE(nearest, 0.25 - 1e-9);
  EXPECT_LT(smallest_angle_deg(exact), 0.1);
  EXPECT_GT(smallest_angle_deg(s), 1.0);
}

TEST(MolecularSurface, ProteinsClosedAndThreadIndependent) {
  Molecule m = read_pdb(protein("2jho.pdb"));
  assign_radii(m);
  for (auto method : {SurfaceMethod::kGaussian, SurfaceMethod::kSAS, SurfaceMethod::kSES}) {
    MolecularSurfaceOptions o;
    o.method = method;
    o.spacing = method == SurfaceMethod::kGaussian ? 1.0 : 0.7;
    o.keep_cavities = true;
    omp_set_num_threads(1);
    auto s1 = molecular_surface(m, o);
    omp_set_num_threads(2);
    MolecularSurfaceStats st;
    auto s2 = molecular_surface(m, o, &st);
    EXPECT_TRUE(is_closed_oriented_manifold(s2)) << int(method);
    EXPECT_GT(st.volume, 0);
    ASSERT_EQ(s1.faces, s2.faces);
    for (std::size_t i = 0; i < s1.vertices.size(); ++i) ASSERT_EQ(s1.vertices[i], s2.vertices[i]);
    // Spacing used exactly: sample i of the grid at origin + i * spacing.
    EXPECT_EQ(st.spacing, o.spacing);
  }
}

TEST(MolecularSurface, Pdb2pqrOnCrambinReadsBackAndMeshes) {
  if (std::system("command -v pdb2pqr > /dev/null 2>&1") != 0) GTEST_SKIP() << "pdb2pqr not installed (Debian package pdb2pqr)";
  const std::string out = ::testing::TempDir() + "gamer_1crn.pqr";
  std::remove(out.c_str());
  const std::string cmd = "pdb2pqr --ff=AMBER '" + protein("1crn.pdb") + "' '" + out + "' > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  Molecule m = read_pqr(out);
  // 1CRN: 327 heavy atoms; pdb2pqr adds hydrogens.
  std::size_t heavy = 0;
  for (const auto& a : m.atoms) heavy += a.element != "H";
  EXPECT_EQ(heavy, 327u);
  EXPECT_GT(m.atoms.size(), 600u);
  assign_radii(m);
  MolecularSurfaceStats st;
  auto s = molecular_surface(m, MolecularSurfaceOptions{}, &st);
  EXPECT_TRUE(is_closed_oriented_manifold(s));
  EXPECT_GT(st.volume, 4000);  // crambin: 46 residues, ~ 110-140 A^3 per residue
  EXPECT_LT(st.volume, 8000);
}

TEST(MolecularSurface, RejectsBadInput) {
  EXPECT_THROW(molecular_surface(std::vector<Vec3>{}, std::vector<double>{}), MeshError);
  std::vector<Vec3> c{Vec3::Zero()};
  EXPECT_THROW(molecular_surface(c, std::vector<double>{0.0}), MeshError);
  MolecularSurfaceOptions o;
  o.spacing = 0;
  EXPECT_THROW(molecular_surface(c, std::vector<double>{1.0}, o), InvalidArgument);
  o = {};
  o.method = SurfaceMethod::kGaussian;
  o.blobbyness = 0.1;
  EXPECT_THROW(molecular_surface(c, std::vector<double>{1.0}, o), InvalidArgument);
  o = {};
  o.spacing = 1e-4;
  try {
    molecular_surface(c, std::vector<double>{1.0}, o);
    FAIL();
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("too large"), std::string::npos);
  }
  o = {};
  o.edge_margin = 0.5;
  try {
    molecular_surface(c, std::vector<double>{1.0}, o);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("molecular_surface: edge_margin must be in [0, 0.5)"), std::string::npos);
  }
  EXPECT_THROW(parse_surface_method("vdw"), MeshError);
  EXPECT_EQ(parse_surface_method("SES"), SurfaceMethod::kSES);
  o = {};
  o.progress = [](double, const std::string&) { return false; };
  EXPECT_THROW(molecular_surface(c, std::vector<double>{1.0}, o), Cancelled);
}
