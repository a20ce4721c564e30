// Conversions between the PLC / TetResult and TetGen's tetgenio, and TetGen's error codes (see
// tetgen_io.h).
#include <algorithm>
#include <cmath>
#include <cstring>

#include "gamer/analysis/intersections.h"
#include "tetrahedralization/tetgen_io.h"

namespace gamer {

std::string tetgen_error_message(int code) {
  switch (code) {
    case 1: return "TetGen ran out of memory (error 1)";
    case 2: return "TetGen hit an internal error (error 2); the input may be degenerate";
    case 3: return "TetGen detected a self-intersection of the input surfaces (error 3)";
    case 4: return "TetGen detected a very small input feature size (error 4): vertices or faces closer "
                   "than its tolerance; lower TetOptions::epsilon or clean up the surface";
    case 5: return "TetGen detected two very close input facets (error 5); keep_input_surface (Y) may "
                   "help, or remove the near-duplicate faces";
    case 10: return "TetGen detected an input error (error 10): the PLC is invalid";
    default: return "TetGen failed with error code " + std::to_string(code);
  }
}

void fill_tetgenio(const Plc& plc, tetgenio& in) {
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(plc.vertices.size());
  in.pointlist = new REAL[plc.vertices.size() * 3];
  std::memcpy(in.pointlist, plc.vertices.data(), plc.vertices.size() * 3 * sizeof(double));
  in.numberoffacets = static_cast<int>(plc.faces.size());
  in.facetlist = new tetgenio::facet[plc.faces.size()];
  in.facetmarkerlist = new int[plc.faces.size()];
  for (std::size_t f = 0; f < plc.faces.size(); ++f) {
    tetgenio::facet& fc = in.facetlist[f];
    tetgenio::init(&fc);
    fc.numberofpolygons = 1;
    fc.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(fc.polygonlist);
    fc.polygonlist[0].numberofvertices = 3;
    fc.polygonlist[0].vertexlist = new int[3];
    for (int k = 0; k < 3; ++k) fc.polygonlist[0].vertexlist[k] = static_cast<int>(plc.faces[f][k]);
    in.facetmarkerlist[f] = plc.markers[f];
  }
  in.numberofregions = static_cast<int>(plc.regions.size() / 5);
  if (in.numberofregions) {
    in.regionlist = new REAL[plc.regions.size()];
    std::copy(plc.regions.begin(), plc.regions.end(), in.regionlist);
  }
  in.numberofholes = static_cast<int>(plc.holes.size() / 3);
  if (in.numberofholes) {
    in.holelist = new REAL[plc.holes.size()];
    std::copy(plc.holes.begin(), plc.holes.end(), in.holelist);
  }
}

namespace {

const Vec3& point_of(const tetgenio& out, int i) { return *reinterpret_cast<const Vec3*>(out.pointlist + 3 * i); }

}  // namespace

// Cell c with positive orientation (corners 2 and 3 swapped when TetGen's is negative).
Tetrahedron oriented_cell(const tetgenio& out, int c) {
  const int* t = out.tetrahedronlist + static_cast<std::size_t>(c) * out.numberofcorners;
  Tetrahedron cell{Index(t[0]), Index(t[1]), Index(t[2]), Index(t[3])};
  if (predicates::orient3d(point_of(out, t[0]), point_of(out, t[1]), point_of(out, t[2]), point_of(out, t[3])) < 0)
    std::swap(cell[2], cell[3]);
  return cell;
}

// The six midside nodes of a 10-node cell in the edge order of TetResult::edge_nodes, matched to the
// edges by position (TetGen places them at the edge midpoints).
std::array<Index, 6> edge_nodes_of(const tetgenio& out, int c, const Tetrahedron& cell) {
  const int* extra = out.tetrahedronlist + static_cast<std::size_t>(c) * out.numberofcorners + 4;
  std::array<Index, 6> result{};
  for (int e = 0; e < 6; ++e) {
    const Vec3 mid =
        0.5 * (point_of(out, int(cell[kEdgeNodeOrder[e][0]])) + point_of(out, int(cell[kEdgeNodeOrder[e][1]])));
    double best = 1e300;
    for (int k = 0; k < 6; ++k) {
      const double d = (point_of(out, extra[k]) - mid).squaredNorm();
      if (d < best) {
        best = d;
        result[e] = Index(extra[k]);
      }
    }
  }
  return result;
}

int cell_marker(const tetgenio& out, int c) {
  if (out.numberoftetrahedronattributes == 0) return kUnmarked;
  return static_cast<int>(std::lround(out.tetrahedronattributelist[std::size_t(c) * out.numberoftetrahedronattributes]));
}

void convert_in_process(const tetgenio& out, TetResult& r) {
  TetArrays& m = r.mesh;
  m.vertices.resize(std::size_t(out.numberofpoints));
  for (std::size_t v = 0; v < m.vertices.size(); ++v) m.vertices[v] = point_of(out, int(v));
  const std::size_t nc = std::size_t(out.numberoftetrahedra);
  m.cells.resize(nc);
  m.cell_markers.resize(nc);
  if (out.numberofcorners == 10) r.edge_nodes.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    m.cells[c] = oriented_cell(out, int(c));
    m.cell_markers[c] = cell_marker(out, int(c));
    if (out.numberofcorners == 10) r.edge_nodes[c] = edge_nodes_of(out, int(c), m.cells[c]);
  }
  const std::size_t nf = std::size_t(out.numberoftrifaces);
  m.faces.resize(nf);
  m.face_markers.resize(nf);
  for (std::size_t f = 0; f < nf; ++f) {
    for (int k = 0; k < 3; ++k) m.faces[f][k] = Index(out.trifacelist[3 * f + k]);
    m.face_markers[f] = out.trifacemarkerlist ? out.trifacemarkerlist[f] : kUnmarked;
  }
}

}  // namespace gamer
