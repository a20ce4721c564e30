// Curvature of trimesh_torus.stl (every vertex on the torus R = 1, r = 0.5 within 1.3e-7) against
// the analytic values (shared/data/README.md "Reference facts") at the inner and outer equator.
#include <gtest/gtest.h>

#include <cmath>

#include "gamer/analysis/curvature.h"
#include "gamer/io/io.h"

using namespace gamer;

TEST(CurvatureData, TrimeshTorusEquators) {
  const SurfaceArrays t = read_surface(std::string(GAMER_DATA_DIR) + "/test_meshes/classic/trimesh_torus.stl");
  const double R = 1.0, r = 0.5;
  for (CurvatureMethod m : {CurvatureMethod::mdsb, CurvatureMethod::jet}) {
    CurvatureOptions o;
    o.method = m;
    const CurvatureField c = curvature(t, o);
    int outer = 0, inner = 0;
    for (std::size_t v = 0; v < t.vertices.size(); ++v) {
      const Vec3& p = t.vertices[v];
      const double rho = std::hypot(p.x(), p.y());
      const double angle = std::atan2(p.z(), rho - R);  // v of the README formulas
      if (std::abs(std::sin(angle)) > 0.05) continue;   // within ~3 degrees of an equator
      const double cv = std::cos(angle);
      const double K = cv / (r * (R + r * cv)), H = (R + 2 * r * cv) / (2 * r * (R + r * cv));
      const double k_tube = 1 / r, k_around = cv / (R + r * cv);
      EXPECT_NEAR(c.gaussian[v], K, 0.05 * std::abs(K)) << to_string(m) << " v " << v;
      EXPECT_NEAR(c.k1[v], k_tube, 0.05 * k_tube) << to_string(m);
      EXPECT_NEAR(c.k2[v], k_around, 0.05 * std::abs(k_around)) << to_string(m);
      if (cv > 0) {
        EXPECT_NEAR(c.mean[v], H, 0.05 * H) << to_string(m);
        ++outer;
      } else {
        EXPECT_NEAR(c.mean[v], H, 0.05 * k_tube) << to_string(m);  // H ~ 0 on the inner equator
        ++inner;
      }
    }
    EXPECT_GT(outer, 20);
    EXPECT_GT(inner, 20);
  }
}
