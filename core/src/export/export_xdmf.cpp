// XDMF 3 + HDF5 writer in the layout of dolfinx 0.5 (dolfinx::io::XDMFFile write_mesh/write_meshtags:
// Grid "mesh" with /Mesh/mesh/{geometry,topology}, tag grids with /MeshTags/<name>/{topology,Values}).
#include <hdf5.h>

#include <cstdint>
#include <vector>

#include "export/export_common.h"
#include "gamer/export/tet_export.h"

namespace gamer {

namespace {

class H5File {
 public:
  explicit H5File(const std::string& path) : path_(path) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // no printing from the HDF5 library
    id_ = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (id_ < 0) throw FileError(path, 0, "cannot create the HDF5 file");
  }
  ~H5File() {
    if (id_ >= 0) H5Fclose(id_);
  }
  void group(const char* name) {
    const hid_t g = H5Gcreate2(id_, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) throw FileError(path_, 0, std::string("cannot create HDF5 group ") + name);
    H5Gclose(g);
  }
  void dataset(const std::string& name, hid_t type, const void* data, hsize_t rows, hsize_t cols) {
    const hsize_t dims[2] = {rows, cols};
    const hid_t space = H5Screate_simple(cols ? 2 : 1, dims, nullptr);
    const hid_t set = H5Dcreate2(id_, name.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const herr_t status = set >= 0 && rows ? H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) : 0;
    if (set >= 0) H5Dclose(set);
    H5Sclose(space);
    if (set < 0 || status < 0) throw FileError(path_, 0, "cannot write HDF5 dataset " + name);
  }
  void close() {
    if (H5Fclose(id_) < 0) {
      id_ = -1;
      throw FileError(path_, 0, "cannot close the HDF5 file");
    }
    id_ = -1;
  }

 private:
  std::string path_;
  hid_t id_ = -1;
};

void tag_grid(detail::TextOut& out, const std::string& h5name, const std::string& name, const char* topo_type,
              int nodes, std::size_t n) {
  out << "    <Grid Name=\"" << name << "\" GridType=\"Uniform\">\n"
      << "      <xi:include xpointer=\"xpointer(/Xdmf/Domain/Grid[@GridType='Uniform'][1]/Geometry)\" />\n"
      << "      <Topology TopologyType=\"" << topo_type << "\" NumberOfElements=\"";
  out.integer(n) << "\" NodesPerElement=\"";
  out.integer(nodes) << "\">\n        <DataItem Dimensions=\"";
  out.integer(n) << ' ';
  out.integer(nodes) << "\" NumberType=\"Int\" Format=\"HDF\">" << h5name << ":/MeshTags/" << name
                     << "/topology</DataItem>\n      </Topology>\n"
                     << "      <Attribute Name=\"" << name << "\" AttributeType=\"Scalar\" Center=\"Cell\">\n"
                     << "        <DataItem Dimensions=\"";
  out.integer(n) << "\" NumberType=\"Int\" Format=\"HDF\">" << h5name << ":/MeshTags/" << name
                 << "/Values</DataItem>\n      </Attribute>\n    </Grid>\n";
}

}  // namespace

std::vector<std::string> write_xdmf(const std::string& path, const TetArrays& m) {
  detail::check_mesh(path, m);
  const std::string h5path = detail::stem_of(path) + ".h5";
  const std::string h5name = detail::basename_of(h5path);
  std::vector<std::int64_t> topo;
  topo.reserve(m.cells.size() * 4);
  for (const auto& t : m.cells) topo.insert(topo.end(), t.begin(), t.end());
  std::vector<std::int32_t> cell_values(m.cells.size());
  for (std::size_t c = 0; c < m.cells.size(); ++c) cell_values[c] = detail::cell_marker(m, c);
  std::vector<std::int64_t> ftopo;
  std::vector<std::int32_t> face_values;
  for (std::size_t f = 0; f < m.faces.size(); ++f)
    if (m.face_markers[f] != kUnmarked) {
      ftopo.insert(ftopo.end(), m.faces[f].begin(), m.faces[f].end());
      face_values.push_back(m.face_markers[f]);
    }
  // Vertex tags (PolyVertex, one node per element) of the vertices with a marker other than kUnmarked.
  std::vector<std::int64_t> vtopo;
  std::vector<std::int32_t> vertex_values;
  for (std::size_t v = 0; v < m.vertex_markers.size(); ++v)
    if (m.vertex_markers[v] != kUnmarked) {
      vtopo.push_back(std::int64_t(v));
      vertex_values.push_back(m.vertex_markers[v]);
    }
  const bool vertex_tags = !m.vertex_markers.empty();
  {
    H5File h5(h5path);
    h5.group("/Mesh");
    h5.group("/Mesh/mesh");
    h5.group("/MeshTags");
    h5.group("/MeshTags/cell_tags");
    h5.group("/MeshTags/facet_tags");
    h5.dataset("/Mesh/mesh/geometry", H5T_NATIVE_DOUBLE, m.vertices.data(), m.vertices.size(), 3);
    h5.dataset("/Mesh/mesh/topology", H5T_NATIVE_INT64, topo.data(), m.cells.size(), 4);
    h5.dataset("/MeshTags/cell_tags/topology", H5T_NATIVE_INT64, topo.data(), m.cells.size(), 4);
    h5.dataset("/MeshTags/cell_tags/Values", H5T_NATIVE_INT32, cell_values.data(), cell_values.size(), 0);
    h5.dataset("/MeshTags/facet_tags/topology", H5T_NATIVE_INT64, ftopo.data(), face_values.size(), 3);
    h5.dataset("/MeshTags/facet_tags/Values", H5T_NATIVE_INT32, face_values.data(), face_values.size(), 0);
    if (vertex_tags) {
      h5.group("/MeshTags/vertex_tags");
      h5.dataset("/MeshTags/vertex_tags/topology", H5T_NATIVE_INT64, vtopo.data(), vtopo.size(), 1);
      h5.dataset("/MeshTags/vertex_tags/Values", H5T_NATIVE_INT32, vertex_values.data(), vertex_values.size(), 0);
    }
    h5.close();
  }
  detail::TextOut out(path);
  out << "<?xml version=\"1.0\"?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n  <Domain>\n"
      << "    <Grid Name=\"mesh\" GridType=\"Uniform\">\n"
      << "      <Topology TopologyType=\"Tetrahedron\" NumberOfElements=\"";
  out.integer(m.cells.size()) << "\" NodesPerElement=\"4\">\n        <DataItem Dimensions=\"";
  out.integer(m.cells.size()) << " 4\" NumberType=\"Int\" Format=\"HDF\">" << h5name
                              << ":/Mesh/mesh/topology</DataItem>\n      </Topology>\n"
                              << "      <Geometry GeometryType=\"XYZ\">\n        <DataItem Dimensions=\"";
  out.integer(m.vertices.size()) << " 3\" Format=\"HDF\">" << h5name
                                 << ":/Mesh/mesh/geometry</DataItem>\n      </Geometry>\n    </Grid>\n";
  tag_grid(out, h5name, "cell_tags", "Tetrahedron", 4, m.cells.size());
  tag_grid(out, h5name, "facet_tags", "Triangle", 3, face_values.size());
  if (vertex_tags) tag_grid(out, h5name, "vertex_tags", "PolyVertex", 1, vertex_values.size());
  out << "  </Domain>\n</Xdmf>\n";
  out.close();
  return {path, h5path};
}

}  // namespace gamer
