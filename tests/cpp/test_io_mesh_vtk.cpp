// Stiles .mesh and VTK legacy POLYDATA: reading, writing, exact round trips, markers, reports, error
// messages, and malformed input (every prefix, random bytes, absurd counts).
#include <chrono>
#include <random>

#include "io_test_util.h"

namespace gamer::io_test {
namespace {

SurfaceArrays rmesh(const std::string& s, ReadReport* r = nullptr) { return read_mesh_buffer(s.data(), s.size(), "m.mesh", r); }
SurfaceArrays rvtk(const std::string& s, ReadReport* r = nullptr) { return read_vtk_buffer(s.data(), s.size(), "m.vtk", r); }

SurfaceArrays tet_mesh() {
  SurfaceArrays m;
  m.vertices = {Vec3(0, 0, 0), Vec3(0.1, 0, 0), Vec3(0, 1.0 / 3.0, 0), Vec3(-0.0, 0, -2.75e-300)};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  m.markers = {1, -7, 2, 2147483647};
  return m;
}

TEST(MeshFormat, NonContiguousIdsAreMapped) {
  ReadReport r;
  SurfaceArrays m = rmesh("Vertex 10 0 0 0\nVertex 3 1 0 0\nVertex 7 0 1 0\nFace 1 10 3 7\nFace 2 7 3 10\n", &r);
  ASSERT_EQ(m.vertices.size(), 3u);
  EXPECT_EQ(m.vertices[1], Vec3(1, 0, 0));
  ASSERT_EQ(m.faces.size(), 2u);
  EXPECT_EQ(m.faces[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(m.faces[1], (Triangle{2, 1, 0}));
  EXPECT_TRUE(m.markers.empty());
  EXPECT_EQ(r.format, "mesh");
  EXPECT_EQ(r.input_faces, 2u);
}

TEST(MeshFormat, MissingIdsDropFacesWithReport) {
  ReadReport r;
  SurfaceArrays m = rmesh("Vertex 1 0 0 0\nVertex 2 1 0 0\nVertex 3 0 1 0\nFace 1 1 2 3\nFace 2 1 2 9\nFace 3 9 8 1\nFace 4 1 1 2\n", &r);
  EXPECT_EQ(m.faces.size(), 1u);
  EXPECT_EQ(r.missing_vertex_faces_dropped, 2u);
  EXPECT_EQ(r.missing_vertex_ids, 2u);  // 8 and 9
  EXPECT_EQ(r.first_missing_vertex_line, 5u);
  EXPECT_EQ(r.degenerate_faces_dropped, 1u);
  EXPECT_EQ(r.first_degenerate_line, 7u);
  EXPECT_EQ(r.input_faces, 4u);
}

TEST(MeshFormat, CutLinesSkippedButNotLeadingJunk) {
  ReadReport r;
  SurfaceArrays m = rmesh("Vertex 1 0 0 0\n.5 2 3\nVertex 2 1 0 0\nVertex 3 0 1 0\nFace 1 1 2 3\n", &r);
  EXPECT_EQ(m.vertices.size(), 3u);
  EXPECT_EQ(r.unrecognized_lines_skipped, 1u);
  EXPECT_EQ(r.first_unrecognized_line, 2u);
  EXPECT_TRUE(throws_file_error([] { rmesh("hello\nVertex 1 0 0 0\n"); }, "m.mesh:1: expected a 'Vertex <id> x y z'"));
  EXPECT_TRUE(throws_file_error([] { rmesh(""); }, "m.mesh:1: expected a 'Vertex"));
  EXPECT_TRUE(throws_file_error([] { rmesh("Vertex 1 0 0 0\nVertex 1 1 1 1\n"); }, "m.mesh:2: vertex id 1 is defined twice"));
  EXPECT_TRUE(throws_file_error([] { rmesh("Vertex 1 0 zero 0\n"); }, "m.mesh:1: expected the y coordinate of vertex 1, found 'zero'"));
  EXPECT_TRUE(throws_file_error([] { rmesh("Vertex 1 0 0 0\nFace 1 1 2\n"); }, "m.mesh:2: expected vertex id 3, found end of line"));
  EXPECT_TRUE(throws_file_error([] { rmesh("Vertex 1 0 0 inf\n"); }, "non-finite"));
  EXPECT_TRUE(throws_file_error([] { rmesh(std::string("Vertex 1 0 0 0\0", 15)); }, "binary data"));
}

TEST(MeshFormat, RoundTripExact) {
  SurfaceArrays m = tet_mesh();
  const std::string p = temp_path("rt.mesh");
  write_surface(p, m);
  SurfaceArrays back = read_surface(p);
  m.markers.clear();  // .mesh holds no markers
  EXPECT_TRUE(identical(m, back));
  EXPECT_EQ(slurp(p).substr(0, 15), "Vertex 1 0 0 0\n");
}

const char* kVtkAscii =
    "# vtk DataFile Version 3.0\ntitle # with a hash\nASCII\nDATASET POLYDATA\n"
    "POINTS 5 float\n0 0 0 1 0 0 1 1 0\n0 1 0 2 2 2\n"
    "VERTICES 1 2\n1 4\n"
    "POLYGONS 2 9\n4 0 1 2 3\n3 0 2 4\n"
    "TRIANGLE_STRIPS 1 6\n5 0 1 4 2 3\n"
    "POINT_DATA 5\nSCALARS s float\nLOOKUP_TABLE default\n1 2 3 4 5\nNORMALS n float\n0 0 1 0 0 1 0 0 1 0 0 1 0 0 1\n"
    "CELL_DATA 4\nSCALARS Label int 1\nLOOKUP_TABLE default\n9 5 6 7\n";

TEST(VtkFormat, PolygonsStripsAndCellMarkers) {
  ReadReport r;
  SurfaceArrays m = rvtk(kVtkAscii, &r);
  ASSERT_EQ(m.vertices.size(), 5u);
  // quad fan (0 1 2)(0 2 3), triangle (0 2 4), strip 0 1 4 2 3: (0 1 4) (4 1 2)->odd reversed (1 4 2)? see below
  ASSERT_EQ(m.faces.size(), 6u);
  EXPECT_EQ(m.faces[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(m.faces[1], (Triangle{0, 2, 3}));
  EXPECT_EQ(m.faces[2], (Triangle{0, 2, 4}));
  // strip triangle i uses v_i v_i+1 v_i+2, odd i with the first two swapped (VTK strip winding)
  EXPECT_EQ(m.faces[3], (Triangle{0, 1, 4}));
  EXPECT_EQ(m.faces[4], (Triangle{4, 1, 2}));
  EXPECT_EQ(m.faces[5], (Triangle{4, 2, 3}));
  // cell ids: VERTICES cell 0 (marker 9), polygons 1 and 2, strip 3
  EXPECT_EQ(m.markers, (std::vector<int>{5, 5, 6, 7, 7, 7}));
  EXPECT_EQ(r.marker_property, "Label");
  EXPECT_EQ(r.non_surface_cells_skipped, 1u);
  EXPECT_EQ(r.input_faces, 3u);
  EXPECT_EQ(r.polygons_triangulated, 1u);
}

TEST(VtkFormat, ModernOffsetsConnectivity) {
  const std::string s =
      "# vtk DataFile Version 5.1\nt\nASCII\nDATASET POLYDATA\nPOINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\n"
      "POLYGONS 3 6\nOFFSETS vtktypeint64\n0 3 6\nCONNECTIVITY vtktypeint64\n0 2 1 0 1 3\n";
  SurfaceArrays m = rvtk(s);
  ASSERT_EQ(m.faces.size(), 2u);
  EXPECT_EQ(m.faces[1], (Triangle{0, 1, 3}));
}

TEST(VtkFormat, RoundTripExactAsciiAndBinary) {
  const SurfaceArrays m = tet_mesh();
  for (bool binary : {false, true}) {
    const std::string p = temp_path(binary ? "rt_b.vtk" : "rt_a.vtk");
    write_surface(p, m, WriteOptions{binary});
    ReadReport r;
    EXPECT_TRUE(identical(m, read_surface(p, {}, &r)));
    EXPECT_EQ(r.encoding, binary ? "binary_big_endian" : "ascii");
    EXPECT_EQ(r.marker_property, "marker");
    SurfaceArrays nomark = m;
    nomark.markers.clear();
    write_surface(p, nomark, WriteOptions{binary});
    EXPECT_TRUE(identical(nomark, read_surface(p)));
  }
  EXPECT_EQ(surface_format_from_path("a/B.VTK"), "vtk");
  EXPECT_EQ(surface_format_from_path("x.Mesh"), "mesh");
}

TEST(VtkFormat, Errors) {
  EXPECT_TRUE(throws_file_error([] { rvtk("hello"); }, "m.vtk:1: expected the VTK header"));
  EXPECT_TRUE(throws_file_error([] { rvtk("# vtk DataFile Version 3.0\nt\nXML\n"); }, "m.vtk:3: expected 'ASCII' or 'BINARY'"));
  EXPECT_TRUE(throws_file_error([] { rvtk("# vtk DataFile Version 3.0\nt\nASCII\nDATASET STRUCTURED_POINTS\n"); },
                                "m.vtk:4: DATASET STRUCTURED_POINTS is not a surface"));
  const std::string h = "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\n";
  EXPECT_TRUE(throws_file_error([&] { rvtk(h + "POINTS 3 float\n0 0 0 1 0 0 0 1 0\nPOLYGONS 1 4\n3 0 1 3\n"); },
                                "m.vtk:8: POLYGONS cell 0: point index 3 out of range (the file has 3 points"));
  EXPECT_TRUE(throws_file_error([&] { rvtk(h + "POINTS 3 float\n0 0 0 1 0 0 0 1 0\nPOLYGONS 1 5\n3 0 1 2 7\n"); },
                                "the cells hold 4 integers, the header says 5"));
  EXPECT_TRUE(throws_file_error([&] { rvtk(h + "POLYGONS 1 4\n3 0 1 2\n"); }, "POLYGONS before POINTS"));
  EXPECT_TRUE(throws_file_error([&] { rvtk(h + "POINTS 3 float\n0 0 0 1 0 x 0 1 0\n"); }, "m.vtk:6: expected a point coordinate, found 'x'"));
  EXPECT_TRUE(throws_file_error([&] { rvtk(h + "POINTS 3 float\n0 0 0 1 0 0 0 1 0\nBOGUS 1\n"); }, "m.vtk:7: 'BOGUS': unknown keyword"));
  EXPECT_TRUE(throws_file_error([&] { rvtk(h); }, "no POINTS section"));
  // binary: truncated points name the byte offset
  const std::string b = "# vtk DataFile Version 3.0\nt\nBINARY\nDATASET POLYDATA\nPOINTS 3 double\n" + std::string(40, '\0');
  EXPECT_TRUE(throws_file_error([&] { rvtk(b); }, "only 40 bytes left in the file"));
}

TEST(MeshVtkMalformed, EveryPrefixRandomBytesAbsurdCounts) {
  auto ok = [](auto reader, const std::string& bytes) {
    try {
      SurfaceArrays m = reader(bytes, nullptr);
      for (const Triangle& t : m.faces)
        for (Index v : t) EXPECT_LT(v, m.vertices.size());
      EXPECT_TRUE(m.markers.empty() || m.markers.size() == m.faces.size());
      return true;
    } catch (const FileError& e) {
      EXPECT_NE(std::string(e.what()).find("m."), std::string::npos) << e.what();
      return false;
    }
  };
  const SurfaceArrays m = tet_mesh();
  std::vector<std::pair<std::string, SurfaceArrays (*)(const std::string&, ReadReport*)>> samples;
  for (const char* ext : {"mesh", "vtk_a", "vtk_b"}) {
    std::string e(ext);
    const std::string p = temp_path("prefix." + e.substr(0, 3) + (e == "mesh" ? "h" : ""));
    write_surface(p, m, WriteOptions{e == "vtk_b"});
    samples.push_back({slurp(p), e == "mesh" ? rmesh : rvtk});
  }
  samples.push_back({kVtkAscii, rvtk});
  samples.push_back({slurp(data_dir() + "/cell_meshes/neuropil_mesh_tools/meshalyzer_bad1.mesh"), rmesh});
  for (auto& [bytes, reader] : samples) {
    ASSERT_TRUE(ok(reader, bytes));
    for (std::size_t n = 0; n < bytes.size(); ++n) ok(reader, bytes.substr(0, n));
  }
  // binary VTK: no proper prefix is a valid file except cuts inside the trailing newline / CELL_DATA
  std::mt19937 rng(4242);
  for (auto reader : {rmesh, rvtk})
    for (int trial = 0; trial < 300; ++trial) {
      std::string junk(16 + rng() % 2000, '\0');
      for (char& ch : junk) ch = static_cast<char>(rng() & 0xff);
      EXPECT_FALSE(ok(reader, junk));
    }
  const std::string h = "# vtk DataFile Version 3.0\nt\nBINARY\nDATASET POLYDATA\n";
  for (int trial = 0; trial < 300; ++trial) {
    std::string junk = h + (trial % 2 ? "POINTS 3 float\n" : "");
    for (std::size_t i = 0, n = rng() % 400; i < n; ++i) junk += static_cast<char>(rng() & 0xff);
    ok(rvtk, junk);
  }
  auto t0 = std::chrono::steady_clock::now();
  const std::string a = "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\n";
  for (const std::string& s : {a + "POINTS 4000000000 float\n0 0 0\n", a + "POINTS 3 float\n0 0 0 1 0 0 0 1 0\nPOLYGONS 2000000000 8000000000\n3 0 1 2\n",
                               h + "POINTS 2000000000 double\n", a + "POINTS 0 float\nPOINT_DATA 9223372036854775807\nTENSORS t float\n",
                               a + "POINTS 0 float\nCELL_DATA 1\nFIELD f 1\nmarker 1 9223372036854775807 int\n"})
    EXPECT_FALSE(ok(rvtk, s)) << s;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
}

}  // namespace
}  // namespace gamer::io_test
