// Malformed input never crashes, hangs or throws anything but FileError: every prefix of small files
// in every format and encoding, random bytes, random bytes behind a valid header, and bit flips.
#include <chrono>
#include <random>

#include "io_test_util.h"

namespace gamer::io_test {
namespace {

using Reader = SurfaceArrays (*)(const std::string&, ReadReport*);

SurfaceArrays r_off(const std::string& s, ReadReport* r) { return read_off_buffer(s.data(), s.size(), "m.off", r); }
SurfaceArrays r_obj(const std::string& s, ReadReport* r) { return read_obj_buffer(s.data(), s.size(), "m.obj", {}, r); }
SurfaceArrays r_ply(const std::string& s, ReadReport* r) { return read_ply_buffer(s.data(), s.size(), "m.ply", r); }
SurfaceArrays r_stl(const std::string& s, ReadReport* r) { return read_stl_buffer(s.data(), s.size(), "m.stl", r); }

struct Sample {
  std::string label;
  std::string bytes;
  Reader read;
  bool binary;  // every proper prefix must fail
};

SurfaceArrays small_mesh() {
  SurfaceArrays m;
  m.vertices = {Vec3(0, 0, 0), Vec3(1.25, 0, 0), Vec3(0, 1.5, 0), Vec3(0, 0, -2.75), Vec3(0.5, 0.5, 0.5)};
  m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 4}, {1, 4, 3}, {2, 3, 4}};
  m.markers = {1, 1, 2, 3, 3, 3};
  return m;
}

std::vector<Sample> samples() {
  std::vector<Sample> out;
  const SurfaceArrays m = small_mesh();
  auto add = [&](const std::string& label, const std::string& ext, bool binary, Reader r, bool must_fail) {
    const std::string p = temp_path("malformed_" + label + "." + ext);
    write_surface(p, m, WriteOptions{binary});
    out.push_back({label, slurp(p), r, must_fail});
  };
  add("off", "off", false, r_off, false);
  add("obj", "obj", false, r_obj, false);
  add("ply_ascii", "ply", false, r_ply, false);
  add("ply_binary", "ply", true, r_ply, true);
  add("stl_ascii", "stl", false, r_stl, false);
  add("stl_binary", "stl", true, r_stl, true);
  // the small files of the shared data, as they are
  for (const char* f : {"test_meshes/gamer_small/tetra.off", "test_meshes/gamer_small/sphere2.off",
                        "test_meshes/defects/trimesh_whitespace.off", "test_meshes/defects/trimesh_notenoughindices.obj",
                        "test_meshes/defects/trimesh_joined_tetrahedra.obj", "test_meshes/defects/trimesh_shared.stl"}) {
    std::string path = data_dir() + "/" + f, ext = std::filesystem::path(path).extension().string();
    Reader r = ext == ".off" ? r_off : ext == ".obj" ? r_obj : r_stl;
    out.push_back({f, slurp(path), r, ext == ".stl"});
  }
  return out;
}

// Runs a reader: returns true if it read a valid mesh, false on FileError; anything else fails the test.
bool read_ok(Reader read, const std::string& bytes, SurfaceArrays* mesh = nullptr) {
  try {
    ReadReport r;
    SurfaceArrays m = read(bytes, &r);
    for (const Triangle& t : m.faces)
      for (Index v : t) EXPECT_LT(v, m.vertices.size());
    EXPECT_TRUE(m.markers.empty() || m.markers.size() == m.faces.size());
    if (mesh) *mesh = std::move(m);
    return true;
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("m."), std::string::npos) << "message lacks the file name: " << e.what();
    return false;
  }
}

TEST(Malformed, EveryPrefixOfSmallFiles) {
  for (const Sample& s : samples()) {
    SCOPED_TRACE(s.label);
    SurfaceArrays full;
    ASSERT_TRUE(read_ok(s.read, s.bytes, &full));
    std::size_t accepted = 0;
    for (std::size_t n = 0; n < s.bytes.size(); ++n) {
      SurfaceArrays m;
      if (!read_ok(s.read, s.bytes.substr(0, n), &m)) continue;
      ++accepted;
      // a prefix can only be accepted by text formats, and then never holds more than the whole file
      EXPECT_FALSE(s.binary) << "binary prefix of " << n << " bytes accepted";
      EXPECT_LE(m.vertices.size(), full.vertices.size());
      EXPECT_LE(m.faces.size(), full.faces.size());
    }
    // formats with counts in a header reject most prefixes; OBJ has none, so a prefix is often a valid file
    if (s.read != r_obj) {
      EXPECT_LT(accepted, s.bytes.size() / 2 + 8);
    }
  }
}

TEST(Malformed, RandomBytesAreFileErrors) {
  std::mt19937 rng(12345);
  for (Reader read : {r_off, r_obj, r_ply, r_stl}) {
    for (int trial = 0; trial < 300; ++trial) {
      std::size_t n = 16 + rng() % 2000;
      std::string junk(n, '\0');
      for (char& c : junk) c = static_cast<char>(rng() & 0xff);
      EXPECT_FALSE(read_ok(read, junk)) << "trial " << trial;
    }
  }
}

TEST(Malformed, JunkBehindValidHeaders) {
  std::mt19937 rng(777);
  const std::vector<std::pair<std::string, Reader>> heads = {
      {"OFF\n10 10 0\n", r_off},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf ", r_obj},
      {"ply\nformat binary_little_endian 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
       "element face 4\nproperty list uchar int vertex_indices\nproperty int marker\nend_header\n",
       r_ply},
      {"ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
       "element face 1\nproperty list int uint vertex_indices\nend_header\n",
       r_ply},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n",
       r_ply},
      {"solid x\n facet normal 0 0 1\n  outer loop\n", r_stl},
  };
  for (const auto& [head, read] : heads)
    for (int trial = 0; trial < 300; ++trial) {
      std::string junk = head;
      std::size_t n = rng() % 400;
      for (std::size_t i = 0; i < n; ++i) junk += static_cast<char>(rng() & 0xff);
      read_ok(read, junk);  // either outcome, but only FileError and a valid mesh
    }
}

TEST(Malformed, BitFlipsInSmallFiles) {
  std::mt19937 rng(99);
  for (const Sample& s : samples())
    for (int trial = 0; trial < 200; ++trial) {
      std::string b = s.bytes;
      b[rng() % b.size()] ^= static_cast<char>(1u << (rng() % 8));
      read_ok(s.read, b);
    }
}

TEST(Malformed, AbsurdCountsAreRefusedQuickly) {
  auto t0 = std::chrono::steady_clock::now();
  std::string stl84(84, ' ');
  stl84[80] = stl84[81] = stl84[82] = '\xff';
  stl84[83] = '\x7f';
  const std::vector<std::pair<std::string, Reader>> cases = {
      {"OFF 2000000000 1 0\n", r_off},  // the 20-byte example
      {"OFF\n3 2000000000 0\n0 0 0\n0 0 1\n0 1 0\n", r_off},
      {"ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty double x\nproperty double y\n"
       "property double z\nelement face 2000000000\nproperty list uchar int vertex_indices\nend_header\n",
       r_ply},
      {"ply\nformat binary_little_endian 1.0\nelement junk 4000000000\nproperty double a\nelement vertex 0\n"
       "property double x\nproperty double y\nproperty double z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n",
       r_ply},
      {"ply\nformat ascii 1.0\nelement vertex 2000000000\nproperty double x\nproperty double y\nproperty double z\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n1 2 3\n",
       r_ply},
      {stl84, r_stl},
  };
  for (const auto& [text, read] : cases) EXPECT_FALSE(read_ok(read, text)) << text;
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
}

}  // namespace
}  // namespace gamer::io_test
