// libFuzzer harness for the surface mesh readers. The first byte picks the reader; the rest is the
// file. A reader may only succeed with a valid mesh or throw gamer::FileError; a successful read must
// survive write -> read unchanged (OFF, OBJ, PLY ascii and binary, VTK ascii and binary, .mesh). Build and run: tests/fuzz/run.sh
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "gamer/io/io.h"

using namespace gamer;

static bool same(const SurfaceArrays& a, const SurfaceArrays& b, bool markers) {
  if (a.vertices.size() != b.vertices.size() || a.faces != b.faces) return false;
  for (std::size_t i = 0; i < a.vertices.size(); ++i)
    if (std::memcmp(a.vertices[i].data(), b.vertices[i].data(), 24) != 0) return false;
  return !markers || a.markers == b.markers;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const int which = data[0] % 6;
  const char* p = reinterpret_cast<const char*>(data + 1);
  const std::size_t n = size - 1;
  SurfaceArrays m;
  try {
    switch (which) {
      case 0: m = read_off_buffer(p, n, "f.off"); break;
      case 1: m = read_obj_buffer(p, n, "f.obj"); break;
      case 2: m = read_ply_buffer(p, n, "f.ply"); break;
      case 4: m = read_mesh_buffer(p, n, "f.mesh"); break;
      case 5: m = read_vtk_buffer(p, n, "f.vtk"); break;
      default: m = read_stl_buffer(p, n, "f.stl"); break;
    }
  } catch (const FileError&) {
    return 0;
  }
  for (const Triangle& t : m.faces) {
    if (t[0] >= m.vertices.size() || t[1] >= m.vertices.size() || t[2] >= m.vertices.size()) std::abort();
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) std::abort();
  }
  if (!m.markers.empty() && m.markers.size() != m.faces.size()) std::abort();
  // round trips
  std::ostringstream off, obj, plya, plyb;
  write_off(off, m, "o.off");
  write_obj(obj, m, "o.obj");
  write_ply(plya, m, "o.ply", false);
  write_ply(plyb, m, "o.ply", true);
  const std::string so = off.str(), sj = obj.str(), sa = plya.str(), sb = plyb.str();
  if (!same(m, read_off_buffer(so.data(), so.size(), "o.off"), false)) std::abort();
  if (!same(m, read_obj_buffer(sj.data(), sj.size(), "o.obj"), m.markers.size() > 0)) std::abort();
  if (!same(m, read_ply_buffer(sa.data(), sa.size(), "o.ply"), true)) std::abort();
  if (!same(m, read_ply_buffer(sb.data(), sb.size(), "o.ply"), true)) std::abort();
  std::ostringstream vtka, vtkb, mesh;
  write_vtk(vtka, m, "o.vtk", false);
  write_vtk(vtkb, m, "o.vtk", true);
  write_mesh(mesh, m, "o.mesh");
  const std::string va = vtka.str(), vb = vtkb.str(), sm = mesh.str();
  if (!same(m, read_vtk_buffer(va.data(), va.size(), "o.vtk"), true)) std::abort();
  if (!same(m, read_vtk_buffer(vb.data(), vb.size(), "o.vtk"), true)) std::abort();
  if (!m.vertices.empty() && !same(m, read_mesh_buffer(sm.data(), sm.size(), "o.mesh"), false)) std::abort();
  return 0;
}
