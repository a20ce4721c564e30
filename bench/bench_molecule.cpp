// Benchmarks of the molecular surfaces (issue targets: 2JHO SES at 0.5 A <= 1 s; Gaussian surface of
// an 8,000-atom structure <= 0.5 s). Usage: bench_molecule [data_dir] [spacing_study]
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "gamer/molecules/molecular_surface.h"
#include "gamer/molecules/molecule.h"

using namespace gamer;

// User + system CPU seconds of the process: on a shared, loaded machine wall time overstates the cost.
static double cpu_seconds() {
  rusage u;
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + 1e-6 * u.ru_utime.tv_usec + u.ru_stime.tv_sec + 1e-6 * u.ru_stime.tv_usec;
}

static double run(const char* label, const std::vector<Vec3>& c, const std::vector<double>& r,
                  const MolecularSurfaceOptions& o, int repeats = 3) {
  double best = 1e30, best_cpu = 1e30;
  MolecularSurfaceStats st;
  for (int k = 0; k < repeats; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    molecular_surface(c, r, o, &st);
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    best_cpu = std::min(best_cpu, cpu_seconds() - c0);
  }
  std::printf("%-44s atoms %6zu grid %4dx%4dx%4d  V %7zu F %7zu  vol %10.1f  area %9.1f  comps %d  cavities %zu  best wall %.3f s, cpu %.3f s\n",
              label, c.size(), st.grid_dims[0], st.grid_dims[1], st.grid_dims[2], st.vertices, st.faces, st.volume,
              st.area, st.components, st.cavity_volumes.size(), best, best_cpu);
  return best;
}

// The atoms of m with their radii (assigned by element) as the centres and radii run() takes.
static std::pair<std::vector<Vec3>, std::vector<double>> spheres(Molecule m) {
  assign_radii(m);
  std::pair<std::vector<Vec3>, std::vector<double>> out;
  for (const auto& a : m.atoms) {
    out.first.push_back(a.position);
    out.second.push_back(a.radius);
  }
  return out;
}

int main(int argc, char** argv) {
  const std::string data = argc > 1 ? argv[1] : "../shared/data";
  const bool study = argc > 2 && std::strcmp(argv[2], "study") == 0;
  const auto [c, r] = spheres(read_pdb(data + "/proteins/2jho.pdb"));
  MolecularSurfaceOptions ses;
  ses.spacing = 0.5;
  run("2JHO SES 0.5 A (target <= 1 s)", c, r, ses);
  MolecularSurfaceOptions sas = ses;
  sas.method = SurfaceMethod::kSAS;
  run("2JHO SAS 0.5 A", c, r, sas);
  // 8,000+ atoms: 2JHO (1227 atoms) replicated on a 2x2x2 lattice, 40 A apart = 9,816 atoms; and a
  // 7-copy set (8,589 atoms) closest to 8,000.
  std::vector<Vec3> big;
  std::vector<double> br;
  for (int k = 0; k < 7; ++k)
    for (std::size_t a = 0; a < c.size(); ++a) {
      big.push_back(c[a] + Vec3(40.0 * (k & 1), 40.0 * ((k >> 1) & 1), 40.0 * ((k >> 2) & 1)));
      br.push_back(r[a]);
    }
  MolecularSurfaceOptions gauss;
  gauss.method = SurfaceMethod::kGaussian;
  gauss.spacing = 1.0;
  run("8.6k atoms Gaussian 1.0 A (target <= 0.5 s)", big, br, gauss);
  gauss.spacing = 0.5;
  run("8.6k atoms Gaussian 0.5 A", big, br, gauss);
  if (study) {
    const auto [lc, lr] = spheres(read_pqr(data + "/proteins/lys1_charges.pqr"));
    for (double h : {0.8, 0.6, 0.5, 0.4, 0.3, 0.25, 0.2}) {
      MolecularSurfaceOptions o;
      o.spacing = h;
      char label[64];
      std::snprintf(label, sizeof label, "lysozyme SES %.2f A (MSMS 15,940)", h);
      run(label, lc, lr, o, 1);
    }
  }
  return 0;
}
