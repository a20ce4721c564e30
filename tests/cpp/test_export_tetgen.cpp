// Writers checked in C++: TetGen files read back by TetGen's own reader (tetgenio::load_*), and the
// error paths shared by all writers. (The other formats are read back by their real readers in
// tests/python/test_export.py.)
#include <gtest/gtest.h>
#include <tetgen.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <unistd.h>

#include "gamer/error.h"
#include "gamer/export/tet_export.h"
#include "gamer/tetrahedralization/tetrahedralize.h"
#include "tet_test_meshes.h"

using namespace gamer;

namespace {
TetArrays sample_mesh() {
  Domain a, b;
  a.surface = gamer::test::box_surface({-2, -2, -2}, {2, 2, 2}, 10);
  a.surface.markers[0] = kUnmarked;
  a.marker = 1;
  b.surface = gamer::test::sphere_surface({0, 0, 0}, 1.0, 1, 20);
  b.marker = 2;
  return tetrahedralize({a, b}).mesh;
}
std::string tmp_dir() {
  auto dir = std::filesystem::temp_directory_path() / ("gamer_export_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir.string();
}
}  // namespace

TEST(ExportTetGen, ReadBackWithTetGenReader) {
  const TetArrays m = sample_mesh();
  const std::string base = tmp_dir() + "/mesh";
  const auto files = write_tetgen(base, m);
  ASSERT_EQ(files.size(), 3u);
  tetgenio io;
  std::vector<char> name(base.begin(), base.end());
  name.push_back('\0');
  ASSERT_TRUE(io.load_node(name.data()));
  ASSERT_TRUE(io.load_tet(name.data()));
  ASSERT_TRUE(io.load_face(name.data()));
  EXPECT_EQ(io.firstnumber, 0);
  ASSERT_EQ(std::size_t(io.numberofpoints), m.vertices.size());
  for (std::size_t v = 0; v < m.vertices.size(); ++v)
    for (int k = 0; k < 3; ++k) ASSERT_EQ(io.pointlist[3 * v + k], m.vertices[v][k]);  // full precision
  // The .node boundary marker column holds the vertex markers (box corners 10, sphere 20, interior 0).
  ASSERT_NE(io.pointmarkerlist, nullptr);
  std::set<int> values;
  for (std::size_t v = 0; v < m.vertices.size(); ++v) {
    ASSERT_EQ(io.pointmarkerlist[v], m.vertex_markers[v]);
    values.insert(m.vertex_markers[v]);
  }
  EXPECT_EQ(values, (std::set<int>{0, 10, 20}));
  ASSERT_EQ(std::size_t(io.numberoftetrahedra), m.cells.size());
  ASSERT_EQ(io.numberoftetrahedronattributes, 1);
  for (std::size_t c = 0; c < m.cells.size(); ++c) {
    for (int k = 0; k < 4; ++k) ASSERT_EQ(Index(io.tetrahedronlist[4 * c + k]), m.cells[c][k]);
    ASSERT_EQ(int(io.tetrahedronattributelist[c]), m.cell_markers[c]);
  }
  ASSERT_EQ(std::size_t(io.numberoftrifaces), m.faces.size());
  ASSERT_NE(io.trifacemarkerlist, nullptr);
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    for (int k = 0; k < 3; ++k) ASSERT_EQ(Index(io.trifacelist[3 * f + k]), m.faces[f][k]);
    ASSERT_EQ(io.trifacemarkerlist[f], m.face_markers[f]);
  }
  std::filesystem::remove_all(tmp_dir());
}

TEST(ExportTetGen, NoVertexMarkersNoMarkerColumn) {
  TetArrays m = sample_mesh();
  m.vertex_markers.clear();
  const std::string base = tmp_dir() + "/plain";
  write_tetgen(base, m);
  tetgenio io;
  std::vector<char> name(base.begin(), base.end());
  name.push_back('\0');
  ASSERT_TRUE(io.load_node(name.data()));
  EXPECT_EQ(std::size_t(io.numberofpoints), m.vertices.size());
  EXPECT_EQ(io.pointmarkerlist, nullptr);
  std::filesystem::remove_all(tmp_dir());
}

TEST(ExportErrors, UnwritablePathAndBadArrays) {
  TetArrays m = sample_mesh();
  const std::string bad = "/nonexistent_dir_gamer/x";
  for (auto w : {&write_dolfin_xml, &write_xdmf, &write_vtu, &write_comsol_mphtxt}) {
    try {
      w(bad + ".out", m);
      FAIL();
    } catch (const FileError& e) {
      EXPECT_EQ(e.path().rfind("/nonexistent_dir_gamer/", 0), 0u) << e.what();
    }
  }
  EXPECT_THROW(write_gmsh(bad + ".msh", m), FileError);
  EXPECT_THROW(write_tetgen(bad, m), FileError);
  TetArrays broken = m;
  broken.cells[3][1] = 100000;
  try {
    write_dolfin_xml(tmp_dir() + "/b.xml", broken);
    FAIL();
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("cell 3 refers to vertex 100000"), std::string::npos);
  }
  broken = m;
  broken.face_markers.pop_back();
  EXPECT_THROW(write_vtu(tmp_dir() + "/b.vtu", broken), FileError);
  broken = m;
  broken.vertex_markers.pop_back();
  try {
    write_tetgen(tmp_dir() + "/b", broken);
    FAIL();
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("vertex_markers has " + std::to_string(m.vertices.size() - 1) +
                                         " entries for " + std::to_string(m.vertices.size()) + " vertices"),
              std::string::npos);
  }
  broken = m;
  broken.vertex_markers.push_back(3);  // a marked vertex in no cell: DOLFIN has nowhere to attach it
  broken.vertices.push_back({9, 9, 9});
  try {
    write_dolfin_xml(tmp_dir() + "/b.xml", broken);
    FAIL();
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("vertex " + std::to_string(m.vertices.size()) +
                                         " has marker 3 but belongs to no cell"),
              std::string::npos);
  }
  SurfaceArrays s = gamer::test::box_surface({0, 0, 0}, {1, 1, 1});
  EXPECT_THROW(write_mcell_mdl(tmp_dir() + "/b.mdl", s, "bad name"), FileError);
  std::filesystem::remove_all(tmp_dir());
}

TEST(ExportDolfinXml, LocalEntityIsOppositeSortedVertex) {
  // Independent check of the DOLFIN convention: for each facet entry, the cell's sorted vertices minus the
  // local_entity-th one are the facet's vertices.
  const TetArrays m = sample_mesh();
  const std::string path = tmp_dir() + "/m.xml";
  write_dolfin_xml(path, m);
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::set<std::array<Index, 3>> marked;
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    if (m.face_markers[f] != kUnmarked) {
      auto t = m.faces[f];
      std::sort(t.begin(), t.end());
      marked.insert(t);
    }
  std::size_t pos = text.find("\" dim=\"2\" size"), count = 0;
  const std::size_t end = text.find("\" dim=\"3\" size");
  ASSERT_NE(end, std::string::npos);
  while ((pos = text.find("<value cell_index=\"", pos)) != std::string::npos && pos < end) {
    unsigned cell = 0, local = 0;
    int value = 0;
    ASSERT_EQ(std::sscanf(text.c_str() + pos, "<value cell_index=\"%u\" local_entity=\"%u\" value=\"%d\"", &cell,
                          &local, &value), 3);
    auto t = m.cells[cell];
    std::sort(t.begin(), t.end());
    std::array<Index, 3> facet;
    for (unsigned k = 0, j = 0; k < 4; ++k)
      if (k != local) facet[j++] = t[k];
    ASSERT_TRUE(marked.count(facet)) << "entry " << count;
    ++count;
    ++pos;
  }
  EXPECT_EQ(count, marked.size());
  std::filesystem::remove_all(tmp_dir());
}
