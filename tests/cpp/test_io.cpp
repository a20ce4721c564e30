// Unit tests of the surface mesh readers and writers (core/include/gamer/io/io.h): every format feature
// the issue lists, and every error path with its message.
#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "io_test_util.h"

namespace gamer::io_test {
namespace {

SurfaceArrays off(const std::string& text, ReadReport* r = nullptr) {
  return read_off_buffer(text.data(), text.size(), "t.off", r);
}
SurfaceArrays obj(const std::string& text, ReadReport* r = nullptr, ReadOptions o = {}) {
  return read_obj_buffer(text.data(), text.size(), "t.obj", o, r);
}
SurfaceArrays ply(const std::string& text, ReadReport* r = nullptr) {
  return read_ply_buffer(text.data(), text.size(), "t.ply", r);
}
SurfaceArrays stl(const std::string& text, ReadReport* r = nullptr) {
  return read_stl_buffer(text.data(), text.size(), "t.stl", r);
}

const std::vector<Triangle> kQuadFan = {{0, 1, 2}, {0, 2, 3}};

// ------------------------------------------------------------------------------------------ OFF
TEST(ReadOff, PlainTriangles) {
  ReadReport r;
  SurfaceArrays m = off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", &r);
  ASSERT_EQ(m.vertices.size(), 3u);
  EXPECT_EQ(m.vertices[1], Vec3(1, 0, 0));
  ASSERT_EQ(m.faces.size(), 1u);
  EXPECT_EQ(m.faces[0], (Triangle{0, 1, 2}));
  EXPECT_TRUE(m.markers.empty());
  EXPECT_EQ(r.format, "off");
  EXPECT_EQ(r.input_faces, 1u);
}

TEST(ReadOff, HeaderVariantsCommentsCrlf) {
  const std::string body = "0 0 0\r\n1 0 0 # a comment\r\n\r\n0 1 0\r\n1 1 0\r\n4 0 1 2 3\r\n";
  for (std::string head : {"OFF\r\n4 1 0\r\n", "'OFF'\r\n4 1 0\r\n", "\"OFF\"\n4 1 0\n", "OFF 4 1 0\r\n",
                           "# leading comment\n  \tOFF4 1 12 # trailing\n", "OFF\n# c\n4 1\n", "4 1 0\n",
                           "OFF\n4\n1 0\n"}) {
    SCOPED_TRACE(head);
    ReadReport r;
    SurfaceArrays m = off(head + body, &r);
    EXPECT_EQ(m.vertices.size(), 4u);
    EXPECT_EQ(m.faces, kQuadFan);
    EXPECT_EQ(r.polygons_triangulated, 1u);
  }
}

TEST(ReadOff, ColouredAndNormalVariants) {
  ReadReport r;
  SurfaceArrays m = off("COFF\n3 1 0\n0 0 0 1 0 0 1\n1 0 0 0 1 0 1\n0 1 0 0 0 1 1\n3 0 1 2 255 0 0\n", &r);
  EXPECT_EQ(m.vertices[2], Vec3(0, 1, 0));
  EXPECT_EQ(m.faces.size(), 1u);
  ASSERT_GE(r.notes.size(), 2u);
  m = off("NOFF\n3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1 0 0 0 1\n3 0 1 2\n");
  EXPECT_EQ(m.vertices[1], Vec3(1, 0, 0));
  m = off("STCNOFF\n3 1 0\n0 0 0 0 0 1 1 1 1 1 0.5 0.5\n1 0 0 0 0 1 1 1 1 1 0.5 0.5\n0 1 0 0 0 1 1 1 1 1 0 0\n3 2 1 0\n");
  EXPECT_EQ(m.faces[0], (Triangle{2, 1, 0}));
}

TEST(ReadOff, TwoVertexFaceIsDroppedAndReported) {
  ReadReport r;
  SurfaceArrays m = off("OFF\n3 3 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n2 0 1\n3 0 0 1\n", &r);
  EXPECT_EQ(m.faces.size(), 1u);
  EXPECT_EQ(r.input_faces, 3u);
  EXPECT_EQ(r.degenerate_faces_dropped, 2u);
  EXPECT_EQ(r.first_degenerate_line, 7u);
  EXPECT_EQ(r.first_degenerate_face, 1u);
}

TEST(ReadOff, GamerDectestholeDropsItsTwoVertexFace) {
  ReadReport r;
  SurfaceArrays m = read_surface(data_dir() + "/test_meshes/gamer_small/dectesthole.off", {}, &r);
  EXPECT_EQ(m.vertices.size(), 6u);
  EXPECT_EQ(m.faces.size(), 4u);
  EXPECT_EQ(r.degenerate_faces_dropped, 1u);
  EXPECT_EQ(r.first_degenerate_line, 10u);  // "2 3 4" is line 10 of the file
}

TEST(ReadOff, Errors) {
  EXPECT_TRUE(throws_file_error([] { off(""); }, "t.off:1: expected an OFF header"));
  EXPECT_TRUE(throws_file_error([] { off("PLY\n"); }, "t.off:1: expected an OFF header"));
  EXPECT_TRUE(throws_file_error([] { off("4OFF\n1 0 0\n0 0 0 0\n"); }, "4-dimensional"));
  EXPECT_TRUE(throws_file_error([] { off("OFF BINARY\n"); }, "binary OFF is not supported"));
  EXPECT_TRUE(throws_file_error([] { off("OFF\n-1 0 0\n"); }, "t.off:2: expected the vertex count"));
  EXPECT_TRUE(throws_file_error([] { off("OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n"); },
                                "t.off:4: expected the z coordinate of vertex 2, found end of line"));
  EXPECT_TRUE(throws_file_error([] { off("OFF\n3 1 0\n0 0 0\n1 0 x\n"); }, "t.off:4: expected the z coordinate of vertex 2, found 'x'"));
  EXPECT_TRUE(throws_file_error([] { off("OFF\n3 1 0\n0 0 0\n1 0 0\n"); }, "t.off:5: expected vertex 3 of 3"));
  EXPECT_TRUE(throws_file_error([] { off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 nan\n3 0 1 2\n"); }, "t.off:5: vertex 3 has a non-finite"));
  EXPECT_TRUE(throws_file_error([] { off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"); },
                                "t.off:6: face 1: vertex index 3 out of range (the file has 3 vertices"));
  EXPECT_TRUE(throws_file_error([] { off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"); }, "t.off:6: face 1: vertex index -1"));
  EXPECT_TRUE(throws_file_error([] { off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n"); },
                                "t.off:6: expected vertex index 3 of 3 of face 1, found end of line"));
  EXPECT_TRUE(throws_file_error([] { off("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2"); },
                                "t.off:7: expected face 2 of 2 (the header says 2 faces), found end of file"));
  EXPECT_TRUE(throws_file_error([] { off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n-3 0 1 2\n"); }, "negative vertex count"));
  EXPECT_TRUE(throws_file_error([] { off(std::string("OFF\n3 1 0\n0 0\0 0\n", 17)); }, "binary data"));
}

TEST(ReadOff, AbsurdCountsFailFastWithoutAllocating) {
  auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(throws_file_error([] { off("OFF 2000000000 1 0\n"); }, "t.off:2: expected vertex 1 of 2000000000"));
  EXPECT_TRUE(throws_file_error([] { off("OFF 1 2000000000 0\n0 0 0\n"); }, "expected face 1 of 2000000000"));
  EXPECT_TRUE(throws_file_error([] { off("OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n2000000000 0 1 2\n"); }, "expected vertex index 4 of 2000000000"));
  EXPECT_TRUE(throws_file_error([] { off("OFF 99999999999999 1 0\n"); }, "larger than GAMer supports"));
  EXPECT_TRUE(throws_file_error([] { off("OFF 99999999999999999999999 1 0\n"); }, "expected the vertex count"));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.5);
}

// ------------------------------------------------------------------------------------------ OBJ
TEST(ReadObj, FaceFormsAndNegativeIndices) {
  const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n";
  for (std::string f : {"f 1 2 3\n", "f 1/1 2/2 3/3\n", "f 1//1 2//1 3//1\n", "f 1/1/1 2/2/1 3/3/1\n", "f -3 -2 -1\n",
                        "f -3/-3/-1 -2/-2/-1 -1/-1/-1\n", "f 1 \\\n 2 \\\r\n 3\n"}) {
    SCOPED_TRACE(f);
    ReadReport r;
    SurfaceArrays m = obj(v + f, &r);
    ASSERT_EQ(m.faces.size(), 1u);
    EXPECT_EQ(m.faces[0], (Triangle{0, 1, 2}));
    EXPECT_TRUE(m.markers.empty());
  }
  // negative indices are relative to the vertices read so far
  SurfaceArrays m = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -3\nv 5 5 5\nf -1 -2 -3\n");
  ASSERT_EQ(m.faces.size(), 2u);
  EXPECT_EQ(m.faces[0], (Triangle{2, 1, 0}));
  EXPECT_EQ(m.faces[1], (Triangle{3, 2, 1}));
}

TEST(ReadObj, PolygonsAreFanTriangulatedAndCounted) {
  ReadReport r;
  SurfaceArrays m = obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 2 0\nf 1 2 3 4\nf 1 2 3 4 5\nf 1 2 3\n", &r);
  EXPECT_EQ(m.faces.size(), 2u + 3u + 1u);
  EXPECT_EQ(m.faces[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(m.faces[1], (Triangle{0, 2, 3}));
  EXPECT_EQ(m.faces[4], (Triangle{0, 3, 4}));
  EXPECT_EQ(r.polygons_triangulated, 2u);
  EXPECT_EQ(r.input_faces, 3u);
}

TEST(ReadObj, GroupsBecomeMarkersInOrderOfFirstFace) {
  const std::string text =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\ng empty\ng top\nf 1 2 3\nusemtl red\nf 1 2 3\ng top\nf 1 2 3\ng\nf 1 2 3\n";
  ReadReport r;
  SurfaceArrays m = obj(text, &r);
  EXPECT_EQ(m.markers, (std::vector<int>{0, 1, 2, 1, 0}));
  EXPECT_EQ(r.group_names, (std::vector<std::string>{"top", "red"}));
  EXPECT_EQ(r.group_markers, (std::vector<int>{1, 2}));
  m = obj(text, &r, ReadOptions{false});
  EXPECT_TRUE(m.markers.empty());
  EXPECT_EQ(m.faces.size(), 5u);
}

TEST(ReadObj, GamerMarkerGroupsGiveTheirValuesBack) {
  ReadReport r;
  SurfaceArrays m = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\ng marker_30\nf 1 2 3\ng marker_-1\nf 1 2 3\ng marker_0\nf 1 2 3\n", &r);
  EXPECT_EQ(m.markers, (std::vector<int>{30, -1, 0}));
  EXPECT_EQ(r.group_markers, (std::vector<int>{30, -1, 0}));
  // one foreign group name: all groups are numbered 1, 2, ...
  m = obj("v 0 0 0\nv 1 0 0\nv 0 1 0\ng marker_30\nf 1 2 3\ng skin\nf 1 2 3\n");
  EXPECT_EQ(m.markers, (std::vector<int>{1, 2}));
}

TEST(ReadObj, NotEnoughIndicesFileDropsTheTwoIndexFace) {
  ReadReport r;
  SurfaceArrays m = read_surface(data_dir() + "/test_meshes/defects/trimesh_notenoughindices.obj", {}, &r);
  EXPECT_EQ(m.vertices.size(), 3u);
  EXPECT_EQ(m.faces.size(), 1u);
  EXPECT_EQ(r.degenerate_faces_dropped, 1u);
  EXPECT_EQ(r.first_degenerate_line, 9u);  // "f 1// 2//" is line 9
  EXPECT_EQ(r.group_names, std::vector<std::string>{"Material"});  // usemtl Material
}

TEST(ReadObj, WallholeContinuationLines) {
  const std::string path = data_dir() + "/test_meshes/defects/trimesh_wallhole.obj";
  ReadReport r;
  SurfaceArrays m = read_surface(path, {}, &r);
  EXPECT_EQ(r.input_faces, 13u);
  EXPECT_EQ(r.polygons_triangulated, 13u);  // 6 to 11 sides each
  // independent count: join "\<newline>" continuations, a k-gon gives k - 2 triangles
  std::string text = slurp(path), joined;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\\' && text.compare(i + 1, 2, "\r\n") == 0) {  // the file has CRLF line ends
      i += 2;
      joined += ' ';
    } else {
      joined += text[i];
    }
  }
  std::istringstream lines(joined);
  std::string line;
  std::size_t triangles = 0;
  while (std::getline(lines, line)) {
    std::istringstream ls(line);
    std::string kw, tok;
    ls >> kw;
    if (kw != "f") continue;
    std::size_t k = 0;
    while (ls >> tok) ++k;
    triangles += k - 2;
  }
  EXPECT_EQ(m.faces.size(), triangles);
  EXPECT_GT(triangles, 13u * 3);
}

TEST(ReadObj, ForwardReferencesAreCheckedAtTheEnd) {
  SurfaceArrays m = obj("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_EQ(m.faces.size(), 1u);
  EXPECT_TRUE(throws_file_error([] { obj("v 0 0 0\nf 1 2 4\nv 1 0 0\nv 0 1 0\n"); },
                                "t.obj:2: vertex index 4 out of range (the file has 3 vertices)"));
}

TEST(ReadObj, Errors) {
  EXPECT_TRUE(throws_file_error([] { obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"); }, "t.obj:4: face 1: vertex index 0 (OBJ indices start at 1)"));
  EXPECT_TRUE(throws_file_error([] { obj("v 0 0 0\nv 1 0 0\nf -3 -1 -2\n"); }, "t.obj:3: face 1: relative vertex index -3 out of range"));
  EXPECT_TRUE(throws_file_error([] { obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n"); }, "t.obj:4: expected a vertex reference"));
  EXPECT_TRUE(throws_file_error([] { obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/a 2 3\n"); }, "t.obj:4: expected a vertex reference"));
  EXPECT_TRUE(throws_file_error([] { obj("v 0 0\n"); }, "t.obj:1: expected the z coordinate of a vertex"));
  EXPECT_TRUE(throws_file_error([] { obj("v 0 0 inf\n"); }, "t.obj:1: vertex 1 has a non-finite coordinate"));
  EXPECT_TRUE(throws_file_error([] { obj("v 0 0 0\nhello world\n"); }, "t.obj:2: unknown OBJ statement 'hello'"));
  EXPECT_TRUE(throws_file_error([] { obj("v 0 0 0\n\x7f\x45LF\n"); }, "t.obj:2: unknown OBJ statement '\\x7fELF'"));
  EXPECT_TRUE(throws_file_error([] { obj("v 1 2 3\nf 1 2 99999999999\n"); }, "t.obj:2: face 1: vertex index 99999999999 out of range"));
}

// ------------------------------------------------------------------------------------------ PLY
// Independent little helpers to build binary PLY bodies byte by byte.
template <class T>
void put(std::string& s, T v, bool big) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big) std::reverse(b, b + sizeof(T));
  s.append(reinterpret_cast<char*>(b), sizeof(T));
}

std::string binary_ply(bool big) {
  std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\ncomment test\nelement vertex 4\nproperty float x\nproperty double y\nproperty int16 z\n"
                  "property list uchar float junk\nproperty uchar red\n"
                  "element face 2\nproperty uint8 flags\nproperty list uchar uint vertex_indices\nproperty short label\n"
                  "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  const double xyz[4][3] = {{0, 0, 0}, {1.5, 0, 0}, {1.5, 0.25, 1}, {0, 0.25, -2}};
  for (int i = 0; i < 4; ++i) {
    put<float>(s, static_cast<float>(xyz[i][0]), big);
    put<double>(s, xyz[i][1], big);
    put<std::int16_t>(s, static_cast<std::int16_t>(xyz[i][2]), big);
    put<std::uint8_t>(s, static_cast<std::uint8_t>(i), big);  // junk list of i floats
    for (int k = 0; k < i; ++k) put<float>(s, 9.5f, big);
    put<std::uint8_t>(s, 200, big);
  }
  put<std::uint8_t>(s, 7, big);
  put<std::uint8_t>(s, 3, big);
  for (std::uint32_t v : {0u, 1u, 2u}) put<std::uint32_t>(s, v, big);
  put<std::int16_t>(s, -5, big);
  put<std::uint8_t>(s, 7, big);
  put<std::uint8_t>(s, 4, big);
  for (std::uint32_t v : {3u, 2u, 1u, 0u}) put<std::uint32_t>(s, v, big);
  put<std::int16_t>(s, 300, big);
  put<std::int32_t>(s, 0, big);
  put<std::int32_t>(s, 1, big);
  return s;
}

TEST(ReadPly, BinaryBothEndiannessesExtraPropertiesSkippedByType) {
  for (bool big : {false, true}) {
    SCOPED_TRACE(big ? "big endian" : "little endian");
    ReadReport r;
    SurfaceArrays m = ply(binary_ply(big), &r);
    EXPECT_EQ(r.encoding, big ? "binary_big_endian" : "binary_little_endian");
    ASSERT_EQ(m.vertices.size(), 4u);
    EXPECT_EQ(m.vertices[2], Vec3(1.5, 0.25, 1));
    EXPECT_EQ(m.vertices[3], Vec3(0, 0.25, -2));
    ASSERT_EQ(m.faces.size(), 3u);
    EXPECT_EQ(m.faces[0], (Triangle{0, 1, 2}));
    EXPECT_EQ(m.faces[1], (Triangle{3, 2, 1}));
    EXPECT_EQ(m.faces[2], (Triangle{3, 1, 0}));
    EXPECT_EQ(m.markers, (std::vector<int>{-5, 300, 300}));
    EXPECT_EQ(r.marker_property, "label");
    EXPECT_EQ(r.polygons_triangulated, 1u);
  }
}

TEST(ReadPly, AsciiWithExtraPropertiesAndMarker) {
  ReadReport r;
  SurfaceArrays m = ply(
      "ply\r\nformat ascii 1.0\r\nelement vertex 3\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\n"
      "property list uchar int nb\r\nproperty float confidence\r\nelement face 1\r\n"
      "property list uchar int vertex_indices\r\nproperty int marker\r\nend_header\r\n"
      "0 0 0 2 7 7 0.5\r\n1 0 0 0 0.5\r\n0 1 0 1 3 1\r\n3 0 1 2 42\r\n",
      &r);
  EXPECT_EQ(r.encoding, "ascii");
  ASSERT_EQ(m.vertices.size(), 3u);
  EXPECT_EQ(m.vertices[2], Vec3(0, 1, 0));
  EXPECT_EQ(m.faces[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(m.markers, std::vector<int>{42});
  // no marker property: markers empty; float "marker" is not taken
  m = ply("ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
          "element face 1\nproperty list uchar int vertex_index\nproperty float marker\nend_header\n"
          "0 0 0\n1 0 0\n0 1 0\n3 0 1 2 1.5\n");
  EXPECT_TRUE(m.markers.empty());
  EXPECT_EQ(m.faces.size(), 1u);
}

TEST(ReadPly, Errors) {
  const std::string h = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                        "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  EXPECT_TRUE(throws_file_error([] { ply("PLY\n"); }, "t.ply:1: expected 'ply' as the first line"));
  EXPECT_TRUE(throws_file_error([] { ply("ply\nformat ascii 1.0\nelement vertex 1\n"); }, "t.ply:4: expected 'end_header'"));
  EXPECT_TRUE(throws_file_error([] { ply("ply\nformat binary 1.0\n"); }, "t.ply:2: expected ascii, binary_little_endian or binary_big_endian"));
  EXPECT_TRUE(throws_file_error([] { ply("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n"); },
                                "t.ply:4: expected a property type"));
  EXPECT_TRUE(throws_file_error([] { ply("ply\nformat ascii 1.0\nproperty float x\nend_header\n"); }, "t.ply:3: 'property' before any 'element'"));
  EXPECT_TRUE(throws_file_error([] { ply("ply\nformat ascii 1.0\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n"); },
                                "no 'vertex' element"));
  EXPECT_TRUE(throws_file_error([] { ply("ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nend_header\n"); },
                                "no 'face' element"));
  EXPECT_TRUE(throws_file_error([] { ply("ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nelement face 0\nend_header\n"); },
                                "t.ply:3: element 'vertex' has no scalar property 'z'"));
  EXPECT_TRUE(throws_file_error([] { ply("ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nelement face 0\nend_header\n"); },
                                "t.ply:7: element 'face' has no list property 'vertex_indices'"));
  EXPECT_TRUE(throws_file_error([&] { ply(h + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"); }, "t.ply:13: face 1: vertex index 3 out of range"));
  EXPECT_TRUE(throws_file_error([&] { ply(h + "0 0 0\n1 0 0\n0 1 0\n"); }, "t.ply:13: expected face 1 of 1, found end of file"));
  EXPECT_TRUE(throws_file_error([&] { ply(h + "0 0 0\n1 0 0\n0 1\n"); }, "expected property 'z' of vertex 3"));
  EXPECT_TRUE(throws_file_error([&] { ply(h + "0 0 0\n1 0 0\n0 1 z\n3 0 1 2\n"); }, "t.ply:12: expected property 'z' of vertex 3 (a number), found 'z'"));
  EXPECT_TRUE(throws_file_error([&] { ply(h + "0 0 0\n1 0 0\n0 1 nan\n3 0 1 2\n"); }, "t.ply:12: vertex 3 has a non-finite coordinate"));
}

TEST(ReadPly, BinaryErrorsNameTheByteOffset) {
  std::string good = binary_ply(false);
  const std::size_t header = good.find("end_header\n") + 11;
  // truncated inside the face element
  EXPECT_TRUE(throws_file_error([&] { ply(good.substr(0, good.size() - 12)); }, "at byte offset"));
  // an index out of range: patch the first face's second index (after flags byte and count byte)
  std::string bad = good;
  std::size_t face0 = header + 4 * (4 + 8 + 2 + 1 + 1) + 4 * (0 + 1 + 2 + 3);
  bad[face0 + 2 + 4] = 9;
  EXPECT_TRUE(throws_file_error([&] { ply(bad); }, "t.ply:0: at byte offset " + std::to_string(face0 + 6) +
                                                       ": face 1: vertex index 9 out of range"));
  // absurd count in a tiny file: refused before anything is allocated
  std::string absurd = "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
                       "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  auto t0 = std::chrono::steady_clock::now();
  EXPECT_TRUE(throws_file_error([&] { ply(absurd); }, "element 'vertex' declares 4000000000 entries of at least 12 bytes, but only 0 bytes"));
  absurd = "ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
           "property float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n\xff\xff\xff\xff";
  EXPECT_TRUE(throws_file_error([&] { ply(absurd); }, "expected face 1 of 1, found end of file"));
  absurd = "ply\nformat ascii 1.0\nelement vertex 5000000000\nproperty float x\nproperty float y\n"
           "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  EXPECT_TRUE(throws_file_error([&] { ply(absurd); }, "t.ply:3: vertex count 5000000000 is larger than GAMer supports"));
  absurd = "ply\nformat ascii 1.0\nelement vertex 400000000\nproperty float x\nproperty float y\n"
           "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n";
  EXPECT_TRUE(throws_file_error([&] { ply(absurd); }, "t.ply:11: expected vertex 2 of 400000000, found end of file"));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.5);
}

// ------------------------------------------------------------------------------------------ STL
const char* kAsciiStl =
    "solid two\n"
    " facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 1 0\n  endloop\n endfacet\n"
    " FACET NORMAL 0 0 1\n  OUTER LOOP\n   VERTEX 1 0 0\n   VERTEX 1 1 0\n   VERTEX 0 1 0\n  ENDLOOP\n ENDFACET\n"
    "endsolid two\n";

TEST(ReadStl, AsciiWeldsIdenticalCoordinates) {
  ReadReport r;
  SurfaceArrays m = stl(kAsciiStl, &r);
  EXPECT_EQ(r.encoding, "ascii");
  ASSERT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(r.welded_vertices, 2u);
  EXPECT_EQ(r.input_vertices, 6u);
  EXPECT_EQ(m.faces[0], (Triangle{0, 1, 2}));
  EXPECT_EQ(m.faces[1], (Triangle{1, 3, 2}));
  // two solids in a row
  m = stl(std::string(kAsciiStl) + kAsciiStl, &r);
  EXPECT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(m.faces.size(), 4u);
}

std::string binary_stl(const std::string& header80, std::uint32_t n, const std::vector<float>& coords) {
  std::string s = header80;
  s.resize(80, ' ');
  put<std::uint32_t>(s, n, false);
  for (std::uint32_t t = 0; t < n; ++t) {
    for (int k = 0; k < 3; ++k) put<float>(s, 0.f, false);
    for (int k = 0; k < 9; ++k) put<float>(s, coords[t * 9 + k], false);
    put<std::uint16_t>(s, 0, false);
  }
  return s;
}

TEST(ReadStl, BinaryEvenWithSolidHeader) {
  const std::vector<float> c = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 0, -0.f, 0, 0, 0, 0, 0};
  ReadReport r;
  SurfaceArrays m = stl(binary_stl("solid looks like text", 3, c), &r);
  EXPECT_EQ(r.encoding, "binary_little_endian");
  EXPECT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(m.faces.size(), 2u);
  EXPECT_EQ(r.input_faces, 3u);
  EXPECT_EQ(r.degenerate_faces_dropped, 1u);  // all three corners weld into one vertex (-0 == 0)
  EXPECT_EQ(r.first_degenerate_face, 2u);
  EXPECT_EQ(r.welded_vertices, 5u);
}

TEST(ReadStl, Errors) {
  const std::vector<float> c(9, 1.0f);
  std::string b = binary_stl("bin", 1, c);
  EXPECT_TRUE(throws_file_error([&] { stl(b.substr(0, 120)); },
                                "t.stl:0: binary STL: the count at byte offset 80 says 1 triangles, which needs 134 bytes, but the file has 120"));
  EXPECT_TRUE(throws_file_error([&] { stl(b + "x"); }, "the file has 135 bytes"));
  EXPECT_TRUE(throws_file_error([] { stl("hello"); }, "not an STL file: 5 bytes"));
  std::string huge = binary_stl("bin", 0, {});
  huge[80] = huge[81] = huge[82] = huge[83] = '\xff';
  EXPECT_TRUE(throws_file_error([&] { stl(huge); }, "says 4294967295 triangles"));
  std::vector<float> nanc(9, 1.0f);
  nanc[4] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(throws_file_error([&] { stl(binary_stl("bin", 1, nanc)); }, "at byte offset 108: triangle 1 has a non-finite"));
  EXPECT_TRUE(throws_file_error([] { stl("solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0 0\n vertex 0 1 0\n vertex 1 1 0\n"); },
                                "t.stl:7: expected 'endloop' in facet 1 (STL facets are triangles), found 'vertex'"));
  EXPECT_TRUE(throws_file_error([] { stl("solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 0 0\n"); },
                                "t.stl:6: expected 'vertex' in facet 1, found end of file"));
  EXPECT_TRUE(throws_file_error([] { stl("solid x\n facet normal 0 0 1\n outer loop\n vertex 0 0 0\n vertex 1 q 0\n"); },
                                "t.stl:5: expected the y coordinate of a vertex in facet 1, found 'q'"));
  EXPECT_TRUE(throws_file_error([] { stl("solid x\n facet normal 0 0 1\n"); }, "t.stl:3: expected 'outer' in facet 1, found end of file"));
  EXPECT_TRUE(throws_file_error([] { stl("solid x\n"); }, "t.stl:2: expected 'facet' or 'endsolid', found end of file"));
  EXPECT_TRUE(throws_file_error([] { stl("solid x\nendsolid\ngarbage\n"); }, "t.stl:3: expected 'solid' or the end of the file, found 'garbage'"));
}

// ------------------------------------------------------------------------------------------ writers
SurfaceArrays tetra() {
  SurfaceArrays m;
  m.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
  m.markers = {1, 2, -7, 2};
  return m;
}

TEST(WriteSurface, TextCoordinatesRoundTripExactly) {
  SurfaceArrays m = tetra();
  m.vertices = {Vec3(0.1, 1.0 / 3.0, -0.0), Vec3(1e308, -4.9e-324, 2.2250738585072014e-308),
                Vec3(123456789.123456789, std::nextafter(1.0, 2.0), -1e-300), Vec3(M_PI, M_E, -M_SQRT2)};
  for (const char* ext : {"off", "obj", "ply"})
    for (bool binary : {false, true}) {
      SCOPED_TRACE(std::string(ext) + (binary ? " binary" : " ascii"));
      const std::string p = temp_path(std::string("exact.") + ext);
      write_surface(p, m, WriteOptions{binary});
      SurfaceArrays back = read_surface(p);
      SurfaceArrays expect = m;
      if (std::string(ext) == "off") expect.markers.clear();
      EXPECT_TRUE(identical(expect, back));
    }
  // ASCII STL is exact too (the mesh's vertex order is already first-use order)
  const std::string p = temp_path("exact.stl");
  write_surface(p, m, WriteOptions{false});
  SurfaceArrays back = read_surface(p);
  ASSERT_EQ(back.vertices.size(), 4u);
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(same_bits(back.vertices[back.faces[f][k]], m.vertices[m.faces[f][k]]));
}

TEST(WriteSurface, WindingIsPreservedAndObjOffAgree) {
  SurfaceArrays m = tetra();
  write_surface(temp_path("w.obj"), m);
  write_surface(temp_path("w.off"), m);
  const std::string o = slurp(temp_path("w.obj"));
  EXPECT_NE(o.find("\nf 1 3 2\n"), std::string::npos) << o;  // face (0,2,1), 1-based, same order
  EXPECT_NE(o.find("g marker_-7\nf 1 4 3\n"), std::string::npos) << o;
  const std::string f = slurp(temp_path("w.off"));
  EXPECT_NE(f.find("\n3 0 2 1\n"), std::string::npos) << f;
  EXPECT_EQ(read_surface(temp_path("w.obj")).faces, read_surface(temp_path("w.off")).faces);
  // binary STL normals point along (b-a)x(c-a)
  write_surface(temp_path("w.stl"), m);
  const std::string s = slurp(temp_path("w.stl"));
  ASSERT_EQ(s.size(), 84u + 4 * 50);
  EXPECT_NE(s.substr(0, 5), "solid");
  float nz;
  std::memcpy(&nz, s.data() + 84 + 8, 4);
  EXPECT_EQ(nz, -1.0f);  // face (0,2,1) lies in z = 0 and faces down
}

// Readers that know no comments (Debian's tetgen aborts on '#') need the header right after OFF;
// tests/python/test_foreign_readers.py runs tetgen itself on what we write.
TEST(WriteSurface, OffHasNoCommentLine) {
  write_surface(temp_path("plain.off"), tetra());
  const std::string f = slurp(temp_path("plain.off"));
  EXPECT_EQ(f.substr(0, 10), "OFF\n4 4 0\n") << f;
  EXPECT_EQ(f.find('#'), std::string::npos) << f;
}

TEST(WriteSurface, MarkersKeptByPlyAndObj) {
  SurfaceArrays m = tetra();
  for (const char* leaf : {"mk.ply", "mk.obj"}) {
    write_surface(temp_path(leaf), m, WriteOptions{false});
    EXPECT_EQ(read_surface(temp_path(leaf)).markers, m.markers) << leaf;
  }
  m.markers.clear();
  write_surface(temp_path("mk.ply"), m);
  EXPECT_TRUE(read_surface(temp_path("mk.ply")).markers.empty());
}

TEST(WriteSurface, Errors) {
  SurfaceArrays m = tetra();
  m.faces[1][2] = 4;
  EXPECT_THROW(write_surface(temp_path("e.off"), m), MeshError);
  try {
    write_surface(temp_path("e.off"), m);
  } catch (const MeshError& e) {
    EXPECT_NE(std::string(e.what()).find("face 1 refers to vertex 4 but the mesh has 4 vertices"), std::string::npos) << e.what();
  }
  m = tetra();
  m.markers.pop_back();
  EXPECT_THROW(write_surface(temp_path("e.ply"), m), MeshError);
  m = tetra();
  m.vertices[2].y() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(write_surface(temp_path("e.stl"), m), MeshError);
  EXPECT_TRUE(throws_file_error([] { write_surface("/nonexistent_dir_gamer/x.off", tetra()); }, "cannot open for writing"));
  EXPECT_TRUE(throws_file_error([] { write_surface(temp_path("x.vtu"), tetra()); }, "unknown surface mesh format '.vtu': expected .off, .obj, .ply, .stl, .mesh or .vtk"));
}

TEST(ReadSurface, DispatchAndFileErrors) {
  write_surface(temp_path("UPPER.OFF"), tetra());
  ReadReport r;
  EXPECT_EQ(read_surface(temp_path("UPPER.OFF"), {}, &r).faces.size(), 4u);
  EXPECT_EQ(r.format, "off");
  EXPECT_TRUE(throws_file_error([] { read_surface("/nonexistent_gamer.off"); }, "/nonexistent_gamer.off:0: cannot open for reading: No such file"));
  EXPECT_TRUE(throws_file_error([] { read_surface("mesh"); }, "unknown surface mesh format (no extension)"));
  std::filesystem::create_directories(temp_path("dir.obj"));
  EXPECT_TRUE(throws_file_error([] { read_surface(temp_path("dir.obj")); }, "is a directory"));
}

TEST(ReadSurface, EmptyFileAndPipe) {
  spit(temp_path("empty.off"), "");
  EXPECT_TRUE(throws_file_error([] { read_surface(temp_path("empty.off")); }, "empty.off:1: expected an OFF header"));
  // a named pipe cannot be mapped: it is read
  const std::string fifo = temp_path("pipe.off");
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::thread writer([&] { spit(fifo, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"); });
  SurfaceArrays m = read_surface(fifo);
  writer.join();
  EXPECT_EQ(m.faces.size(), 1u);
  EXPECT_EQ(m.vertices[1], Vec3(1, 0, 0));
  std::filesystem::remove(fifo);
}

TEST(ReadSurface, StreamFunctions) {
  std::istringstream in("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(read_off(in, "stream").faces.size(), 1u);
  std::ostringstream out;
  write_obj(out, tetra(), "stream");
  std::istringstream back(out.str());
  EXPECT_EQ(read_obj(back, "stream").markers, tetra().markers);
  std::ostringstream ps;
  write_ply(ps, tetra(), "stream", true);
  std::istringstream pin(ps.str());
  EXPECT_TRUE(identical(read_ply(pin, "stream"), tetra()));
  std::ostringstream ss;
  write_stl(ss, tetra(), "stream", false);
  std::istringstream sin(ss.str());
  SurfaceArrays t = tetra(), got = read_stl(sin, "stream");
  ASSERT_EQ(got.faces.size(), t.faces.size());
  for (std::size_t f = 0; f < t.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(got.vertices[got.faces[f][k]], t.vertices[t.faces[f][k]]);
}

}  // namespace
}  // namespace gamer::io_test
