// The welded piecewise linear complex (PLC) of all domains that TetGen gets, and its input checks
// (tet_plc.cpp). Internal to the tetrahedralization area.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "gamer/tetrahedralization/tetrahedralize.h"

namespace gamer {

// The welded piecewise linear complex handed to TetGen.
struct Plc {
  std::vector<Vec3> vertices;
  std::vector<Triangle> faces;
  std::vector<int> markers;
  // The first (domain, face) each PLC face came from, for messages.
  std::vector<std::pair<Index, Index>> origin;
  std::vector<std::vector<Index>> domain_faces;  // per domain: its faces as PLC face indices
  std::vector<std::vector<bool>> domain_flipped;  // per domain face: the PLC face has the other orientation
  std::vector<double> regions;                   // x y z attribute maxvolume per region
  std::vector<double> holes;                     // x y z per hole
  bool region_volumes = false;
};

// Welds the domains' surfaces: shared vertices and faces once, each face with its first origin.
Plc build_plc(const std::vector<Domain>& domains);
// Closed, manifold and consistently oriented, per domain; throws MeshError naming the face.
void check_plc_topology(const std::vector<Domain>& domains, const Plc& plc);
// Degenerate faces, intersections and near coincidences over all faces of all domains.
void check_plc_geometry(const Plc& plc, double relative_tolerance);

// The shortest decimal form that reads back as x (TetGen switches, messages).
std::string round_trip_real(double x);

}  // namespace gamer
