// Format dispatch of read_surface / write_surface by file extension.
#include <cerrno>
#include <fstream>

#include "gamer/io/io.h"
#include "io/io_scan.h"

namespace gamer {
using namespace io_detail;

std::string surface_format_from_path(const std::string& path) {
  std::size_t slash = path.find_last_of("/\\");
  std::size_t dot = path.find_last_of('.');
  std::string ext;
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) ext = path.substr(dot + 1);
  for (char& c : ext)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  if (ext == "off" || ext == "obj" || ext == "ply" || ext == "stl" || ext == "mesh" || ext == "vtk") return ext;
  throw FileError(path, 0,
                  "unknown surface mesh format " + (ext.empty() ? std::string("(no extension)") : "'." + ext + "'") +
                      ": expected .off, .obj, .ply, .stl, .mesh or .vtk");
}

SurfaceArrays read_surface(const std::string& path, const ReadOptions& options, ReadReport* report) {
  const std::string format = surface_format_from_path(path);
  FileBuffer data;
  load_file(path, data);
  if (format == "off") return read_off_buffer(data.data(), data.size(), path, report);
  if (format == "obj") return read_obj_buffer(data.data(), data.size(), path, options, report);
  if (format == "ply") return read_ply_buffer(data.data(), data.size(), path, report);
  if (format == "mesh") return read_mesh_buffer(data.data(), data.size(), path, report);
  if (format == "vtk") return read_vtk_buffer(data.data(), data.size(), path, report);
  return read_stl_buffer(data.data(), data.size(), path, report);
}

void write_surface(const std::string& path, const SurfaceArrays& mesh, const WriteOptions& options) {
  const std::string format = surface_format_from_path(path);
  check_writable(mesh, path);  // before the file is created or truncated
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw FileError(path, 0, std::string("cannot open for writing: ") + std::strerror(errno));
  if (format == "off") write_off(out, mesh, path);
  else if (format == "obj") write_obj(out, mesh, path);
  else if (format == "ply") write_ply(out, mesh, path, options.binary);
  else if (format == "mesh") write_mesh(out, mesh, path);
  else if (format == "vtk") write_vtk(out, mesh, path, options.binary);
  else write_stl(out, mesh, path, options.binary);
  out.close();
  if (!out) throw FileError(path, 0, "write failed (disk full?)");
}

}  // namespace gamer
