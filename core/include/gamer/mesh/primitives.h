#pragma once
// Generated meshes with known answers: the test and benchmark fixtures, and starting shapes for
// users (e.g. an enclosing sphere). All closed ones are oriented outward (positive volume).
#include "gamer/mesh/mesh_arrays.h"

namespace gamer {

// Icosahedron subdivided `level` times (1 -> 4 faces each), every vertex projected onto the sphere.
// 20 * 4^level faces, 10 * 4^level + 2 vertices.
SurfaceArrays icosphere(int level, double radius = 1.0, const Vec3& center = Vec3::Zero());

// Axis-aligned box [lo, hi], each side split into n x n squares of two triangles.
SurfaceArrays box(const Vec3& lo, const Vec3& hi, int n = 1);

// Torus around the z axis: tube radius r about a circle of radius R, nu x nv quads split in two.
SurfaceArrays torus(double R, double r, int nu, int nv);

// Open flat grid in the z = 0 plane over [0,1]^2 with nx x ny squares (a disc: one boundary loop).
SurfaceArrays grid(int nx, int ny);

}  // namespace gamer
