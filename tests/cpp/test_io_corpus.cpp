// Every mesh file under shared/data (test_meshes/ and the surface meshes of cell_meshes/ and
// reference/gamer/): its vertex and face counts agree with the table in shared/data/README.md (counts
// as stored: polygons before triangulation, STL vertices after welding), and read -> write -> read
// gives identical arrays in every format that can hold them.
#include <cmath>

#include "io_test_util.h"

namespace gamer::io_test {
namespace {

struct Entry {
  const char* path;        // relative to shared/data
  std::size_t vertices;    // README "V"
  std::size_t faces;       // README "F" (records as stored)
};

// Copied by hand from shared/data/README.md (an independent count made with another program).
const Entry kTable[] = {
    {"test_meshes/classic/stanford-bunny.obj", 35947, 69451},
    {"test_meshes/classic/fandisk.obj", 6475, 12946},
    {"test_meshes/classic/spot.obj", 2930, 5856},
    {"test_meshes/classic/cow.obj", 2903, 5804},
    {"test_meshes/classic/rocker-arm.obj", 10044, 20088},
    {"test_meshes/classic/teapot.obj", 3644, 6320},
    {"test_meshes/classic/beetle.obj", 1148, 2053},
    {"test_meshes/classic/suzanne.obj", 507, 500},
    {"test_meshes/classic/libigl_armadillo.obj", 43243, 86482},
    {"test_meshes/classic/libigl_bunny.off", 3485, 6966},
    {"test_meshes/classic/libigl_3holes.off", 3596, 7200},
    {"test_meshes/classic/libigl_fertility.off", 4494, 9000},
    {"test_meshes/classic/libigl_camelhead.off", 11381, 22704},
    {"test_meshes/classic/libigl_decimated-knight.off", 502, 1000},
    {"test_meshes/classic/libigl_intersection_quads.off", 1726, 3328},
    {"test_meshes/classic/trimesh_torus.stl", 4350, 8700},
    {"test_meshes/classic/trimesh_unit_sphere.stl", 642, 1280},
    {"test_meshes/classic/trimesh_fixed_top.ply", 2374, 4772},
    {"test_meshes/defects/trimesh_bunny.ply", 8171, 16301},
    {"test_meshes/defects/trimesh_cycloidal.ply", 21384, 43368},
    {"test_meshes/defects/trimesh_featuretype.stl", 2010, 3476},
    {"test_meshes/defects/trimesh_soup.stl", 300, 100},
    {"test_meshes/defects/trimesh_joined_tetrahedra.obj", 5, 8},
    {"test_meshes/defects/trimesh_shared.stl", 14, 24},
    {"test_meshes/defects/trimesh_multibody.stl", 20, 32},
    {"test_meshes/defects/trimesh_tube.obj", 128, 120},
    {"test_meshes/defects/trimesh_whitespace.off", 8, 6},
    {"test_meshes/defects/trimesh_comments.off", 8, 6},
    {"test_meshes/defects/trimesh_wallhole.obj", 92, 13},
    {"test_meshes/defects/trimesh_notenoughindices.obj", 3, 2},
    {"test_meshes/defects/cgal_non_manifold_face_graph.off", 24, 11},
    {"test_meshes/defects/cgal_fused_vertices.off", 40, 45},
    {"test_meshes/defects/gamer_face_based_decimated.off", 1532, 2943},
    {"test_meshes/defects/gamer_edge_based_decimation.off", 532, 1057},
    {"test_meshes/gamer_small/tetra.off", 4, 4},
    {"test_meshes/gamer_small/proto.off", 4, 4},
    {"test_meshes/gamer_small/icosa.off", 12, 20},
    {"test_meshes/gamer_small/deformedicosa.off", 42, 80},
    {"test_meshes/gamer_small/sphere2.off", 258, 512},
    {"test_meshes/gamer_small/coffin.off", 8, 12},
    {"test_meshes/gamer_small/socket.off", 836, 1696},
    {"test_meshes/gamer_small/mctri.off", 405, 810},
    {"test_meshes/gamer_small/mctet.off", 668, 668},
    {"test_meshes/gamer_small/hexagon.off", 7, 6},
    {"test_meshes/gamer_small/fliptest.off", 4, 2},
    {"test_meshes/gamer_small/fliptest2.off", 4, 2},
    {"test_meshes/gamer_small/decimationtest.off", 6, 6},
    {"test_meshes/gamer_small/dectesthole.off", 6, 5},
    {"test_meshes/gamer_small/klein.off", 9, 18},
    {"cell_meshes/d001_dendrite.obj", 22276, 44576},
    {"cell_meshes/d001p_sy294_psd.obj", 161, 318},
    {"cell_meshes/d001_partial_tiles.obj", 1530, 2793},
    {"cell_meshes/bouton_1_scholl.obj", 15479, 30954},
    {"cell_meshes/cru_ttubule/tt-sr-mit.gamer_proc_1.T-Tub_1.obj", 23031, 46070},
    {"cell_meshes/cru_ttubule/single-TT.off", 4980, 9956},
    {"cell_meshes/cru_ttubule/complex-myocardial-surfacemesh.off", 35690, 71420},
    {"cell_meshes/spines/mushroom_spine.stl", 1408, 2812},
    {"cell_meshes/spines/mushroom_spine_apparatus.stl", 811, 1618},
    {"cell_meshes/mitochondria/mito5_inner_membrane_final.obj", 10324, 20660},
    {"cell_meshes/mitochondria/mito5_outer_membrane_final.obj", 4172, 8340},
    {"cell_meshes/nerve_terminal.vtk", 36195, 71808},
    {"cell_meshes/neuropil_mesh_tools/meshalyzer_example0.mesh", 5400, 10796},
    {"cell_meshes/neuropil_mesh_tools/meshalyzer_example2.mesh", 5311, 10618},
    {"cell_meshes/neuropil_mesh_tools/meshalyzer_example3.mesh", 3301, 6598},
    {"cell_meshes/neuropil_mesh_tools/meshalyzer_example1.mesh", 14, 5},
    {"cell_meshes/neuropil_mesh_tools/meshalyzer_bad1.mesh", 15, 6},
    {"cell_meshes/neuropil_mesh_tools/meshalyzer_bad_mesh_too.mesh", 760, 1397},
    {"cell_meshes/neuropil_mesh_tools/meshalyzerxxl_a001.mesh", 5842, 11680},
    {"cell_meshes/neuropil_mesh_tools/meshheal_a001.mesh", 3716, 6988},
    {"cell_meshes/neuropil_mesh_tools/meshheal_a003.mesh", 4106, 7966},
    {"cell_meshes/neuropil_mesh_tools/meshheal_a004.mesh", 1171, 2291},
    {"cell_meshes/neuropil_mesh_tools/meshheal_a023.mesh", 132, 224},
    {"cell_meshes/neuropil_mesh_tools/meshheal_a006.mesh", 3690, 1230},
    {"cell_meshes/neuropil_mesh_tools/meshheal_d000.mesh", 2100, 700},
    {"cell_meshes/neuropil_mesh_tools/meshfuse_g.mesh", 2324, 4488},
    {"reference/meshheal/meshheal_a001_healed.mesh", 3496, 6988},
    {"reference/meshheal/meshheal_a004_healed.mesh", 1148, 2292},
    {"volumes/mitograph/020714_1_61_surface.vtk", 10988, 21992},
    {"volumes/mitograph/123002002001_surface.vtk", 14860, 29760},
    {"reference/gamer/2jho_molsurf_coarsened.off", 4622, 9244},
    {"reference/gamer/1CID_molecularmesh_surf.off", 19535, 39062},
    {"reference/gamer/1CID.off", 45532, 91068},
    {"reference/gamer/d001_dendrite_gamer.obj", 32854, 65732},
};

class Corpus : public ::testing::TestWithParam<Entry> {};

void PrintTo(const Entry& e, std::ostream* os) { *os << e.path; }

TEST_P(Corpus, CountsMatchReadme) {
  const Entry& e = GetParam();
  ReadReport r;
  SurfaceArrays m = read_surface(data_dir() + "/" + e.path, {}, &r);
  EXPECT_EQ(m.vertices.size(), e.vertices);
  EXPECT_EQ(r.input_faces, e.faces);
  // every stored polygon became triangles or was dropped: F >= records - dropped
  // (.mesh: faces naming undefined vertex ids are dropped too)
  EXPECT_GE(m.faces.size() + r.degenerate_faces_dropped + r.missing_vertex_faces_dropped, r.input_faces);
  if (r.polygons_triangulated == 0 && r.degenerate_triangles_skipped == 0) {
    EXPECT_EQ(m.faces.size() + r.degenerate_faces_dropped + r.missing_vertex_faces_dropped, r.input_faces);
  }
  for (const Triangle& t : m.faces) {
    ASSERT_LT(t[0], m.vertices.size());
    ASSERT_LT(t[1], m.vertices.size());
    ASSERT_LT(t[2], m.vertices.size());
    ASSERT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
  }
  EXPECT_TRUE(m.markers.empty() || m.markers.size() == m.faces.size());
}

// Rounds to float32 and back. Through volatile because GCC 12.2 at -O2/-O3 miscompiles
// "double(float(x))" on neighbouring struct members (the SLP vectorizer drops the narrowing of x and y).
Vec3 to_float_precision(const Vec3& p) {
  volatile float f[3] = {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z())};
  return Vec3(f[0], f[1], f[2]);
}

// Per-face corner coordinates (what STL keeps).
::testing::AssertionResult same_corners(const SurfaceArrays& a, const SurfaceArrays& b, bool as_float) {
  if (a.faces.size() != b.faces.size())
    return ::testing::AssertionFailure() << "face counts " << a.faces.size() << " vs " << b.faces.size();
  for (std::size_t f = 0; f < a.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      Vec3 p = a.vertices[a.faces[f][k]];
      if (as_float) p = to_float_precision(p);
      if (p != b.vertices[b.faces[f][k]])  // by value: welding merges -0.0 with 0.0
        return ::testing::AssertionFailure() << "face " << f << " corner " << k << " differs: ("
                                             << p.transpose() << ") vs (" << b.vertices[b.faces[f][k]].transpose() << ")";
    }
  return ::testing::AssertionSuccess();
}

TEST_P(Corpus, RoundTripEveryFormat) {
  const Entry& e = GetParam();
  const SurfaceArrays m0 = read_surface(data_dir() + "/" + e.path);
  const std::string base = temp_path(gamer::testing::file_test_name(e.path));
  struct Case {
    const char* ext;
    bool binary;
  };
  for (Case c : {Case{"off", false}, Case{"obj", false}, Case{"ply", true}, Case{"ply", false}, Case{"mesh", false},
                 Case{"vtk", true}, Case{"vtk", false}}) {
    SCOPED_TRACE(std::string(c.ext) + (c.binary ? " binary" : " ascii"));
    const std::string p = base + (c.binary ? "_b." : "_a.") + c.ext;
    write_surface(p, m0, WriteOptions{c.binary});
    SurfaceArrays m1 = read_surface(p);
    SurfaceArrays expect = m0;
    if (std::string(c.ext) == "off" || std::string(c.ext) == "mesh") expect.markers.clear();  // no markers there
    EXPECT_TRUE(identical(expect, m1));
  }
  for (bool binary : {false, true}) {
    SCOPED_TRACE(binary ? "stl binary" : "stl ascii");
    const std::string p = base + (binary ? "_b.stl" : "_a.stl");
    write_surface(p, m0, WriteOptions{binary});
    ReadReport r1;
    SurfaceArrays m1 = read_surface(p, {}, &r1);
    EXPECT_EQ(r1.input_faces, m0.faces.size());
    if (r1.degenerate_faces_dropped == 0) {
      EXPECT_TRUE(same_corners(m0, m1, binary));
    }
    // STL -> STL is exact
    write_surface(p, m1, WriteOptions{binary});
    SurfaceArrays m2 = read_surface(p);
    EXPECT_TRUE(identical(m1, m2));
  }
}

INSTANTIATE_TEST_SUITE_P(SharedData, Corpus, ::testing::ValuesIn(kTable), gamer::testing::FileTestName());

// Files that must fail, with the documented error.
TEST(CorpusErrors, MeshhealA003HealedIsAnErrorText) {
  // meshheal's output for a003 is its error message, not a mesh (shared/data README)
  const std::string p = data_dir() + "/reference/meshheal/meshheal_a003_healed.mesh";
  std::uint64_t line = 0;
  EXPECT_TRUE(throws_file_error([&] { read_surface(p); }, "expected a 'Vertex <id> x y z' or 'Face <id> v1 v2 v3' record, found 'Edge::addFace:'", &line));
  EXPECT_EQ(line, 2u);  // line 1 is empty
}

// README: "faces reference 139 missing vertex ids"; the file also holds one cut record (".69 2951.15 5700",
// line 550) that is skipped. Independent count (awk over the Face lines): 267 faces name an undefined id.
TEST(CorpusErrors, BadMeshTooLoadsWithAReport) {
  ReadReport r;
  SurfaceArrays m = read_surface(data_dir() + "/cell_meshes/neuropil_mesh_tools/meshalyzer_bad_mesh_too.mesh", {}, &r);
  EXPECT_EQ(r.missing_vertex_ids, 139u);
  EXPECT_EQ(r.missing_vertex_faces_dropped, 267u);
  EXPECT_EQ(r.first_missing_vertex_line, 762u);
  EXPECT_EQ(r.unrecognized_lines_skipped, 1u);
  EXPECT_EQ(r.first_unrecognized_line, 550u);
  EXPECT_EQ(m.vertices.size(), 760u);
  EXPECT_EQ(m.faces.size() + r.degenerate_faces_dropped, 1397u - 267u);
}

TEST(CorpusErrors, ProjectiveOffHasFewerFacesThanItsHeader) {
  const std::string p = data_dir() + "/test_meshes/gamer_small/projective.off";
  std::uint64_t line = 0;
  EXPECT_TRUE(throws_file_error([&] { read_surface(p); }, "expected face 17 of 20", &line));
  EXPECT_EQ(line, 28u);  // 1 header + 1 counts + 9 vertices + 16 faces = 27 lines; the 17th face is due on 28
}

// The README table covers every mesh in test_meshes/ (a new file must be added to the table).
TEST(CorpusErrors, TableCoversTestMeshes) {
  std::size_t n = 0;
  for (auto& d : std::filesystem::recursive_directory_iterator(data_dir() + "/test_meshes")) {
    if (!d.is_regular_file()) continue;
    std::string rel = std::filesystem::relative(d.path(), data_dir()).string();
    if (rel.find("projective.off") != std::string::npos || d.path().extension() == ".md") continue;
    bool found = false;
    for (const Entry& e : kTable) found = found || rel == e.path;
    EXPECT_TRUE(found) << rel << " is not in the table";
    ++n;
  }
  EXPECT_EQ(n, 49u);
}

}  // namespace
}  // namespace gamer::io_test
