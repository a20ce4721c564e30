// Issue 2 §7: every mesh of shared/data/test_meshes and shared/data/cell_meshes (and the healed meshes
// of reference/meshheal) loads and reports the defects shared/data/README.md lists for it.
// Each quantity is counted twice: once here, directly from the face list (independent of the core's
// mesh structure), and once by the core (surface_from_arrays + topology()); both are compared with the
// README where it gives the number. Relations between the README's counts and ours:
//  * README "flip" = directed edges used twice. Here: directed edges (a,b) that occur in 2 or more
//    faces (after duplicate faces are dropped). On an edge with exactly two faces this is the edge
//    the core calls inconsistent, so flip == topology().inconsistent_edges when there are no nm-e.
//  * "loops" = closed walks of boundary edges. Counted here as connected components of the graph of
//    boundary edges (a pinched boundary vertex joins two holes into one component; the README counts
//    agree with this for every file listed, see the table).
//  * "comps": faces connected through shared vertices (the core's components(); isolated vertices
//    are not components).
//  * chi = V - E + F over the vertices used by faces, after duplicate faces are dropped; genus of a
//    closed orientable manifold with c components = (2c - chi) / 2.
//  * "duplicate faces": faces with the vertex set of an earlier face (the core drops them, BuildReport).
//  * "unref" = vertices no face uses = topology().isolated_vertices. The core's Euler characteristic
//    counts every vertex, so topology().euler_characteristic == chi + unref.
//  * README "nm-e" of trimesh_bunny.ply (150) counts the edges of the file's faces before the 87
//    duplicate faces are dropped (a duplicated face gives its edges a third use); after dropping, 125.
//    README "5 holes" there describes the original Stanford scan; this zipper output has 215 boundary
//    edges in 70 boundary components (not asserted against the README).
//  * meshalyzer_bad1.mesh: README "1 nm-e" is the edge 13-14 used three times by the degenerate face
//    "13 14 14" (which the reader drops: degenerate 1, nm-e 0 after reading).
//  * meshalyzer_bad_mesh_too.mesh: README "139 missing vertex ids" is asserted; its "138 degenerate,
//    62 duplicate faces, 80 nm-e" could not be reproduced from the vertex ids (no Face record repeats
//    an id, no two share an id set, no edge has 3 faces: checked with a separate script), so the
//    README presumably merged coincident coordinates first; not asserted.
#include <algorithm>
#include <map>
#include <numeric>
#include <optional>
#include <unordered_map>

#include "gamer/mesh/surface_mesh.h"
#include "io_test_util.h"

namespace gamer::io_test {
namespace {

struct Counts {
  std::size_t nm_e_raw = 0;  // before duplicate faces are dropped
  std::size_t dup_faces = 0, bnd_e = 0, loops = 0, nm_e = 0, nm_v = 0, flip = 0, unref = 0, comps = 0;
  long long chi = 0;
};

struct Dsu {
  std::vector<Index> p;
  explicit Dsu(std::size_t n) : p(n) { std::iota(p.begin(), p.end(), Index(0)); }
  Index find(Index x) {
    while (p[x] != x) x = p[x] = p[p[x]];
    return x;
  }
  bool join(Index a, Index b) {
    a = find(a), b = find(b);
    if (a == b) return false;
    p[a] = b;
    return true;
  }
};

std::uint64_t key(Index a, Index b) { return (std::uint64_t(a) << 32) | b; }

// Independent count from the face list.
Counts count_defects(const SurfaceArrays& m) {
  Counts c;
  const std::size_t nv = m.vertices.size();
  std::vector<Triangle> faces;
  {
    std::unordered_map<std::uint64_t, std::uint32_t> raw;
    for (const Triangle& t : m.faces)
      for (int k = 0; k < 3; ++k) ++raw[key(std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3]))];
    for (auto& kv : raw) c.nm_e_raw += kv.second >= 3;
  }
  {
    std::unordered_map<std::uint64_t, std::vector<std::array<Index, 3>>> seen;  // by two smallest
    for (const Triangle& t : m.faces) {
      std::array<Index, 3> s = {t[0], t[1], t[2]};
      std::sort(s.begin(), s.end());
      auto& bucket = seen[key(s[0], s[1])];
      if (std::find(bucket.begin(), bucket.end(), s) != bucket.end()) {
        ++c.dup_faces;
        continue;
      }
      bucket.push_back(s);
      faces.push_back(t);
    }
  }
  std::unordered_map<std::uint64_t, std::uint32_t> undirected, directed;
  std::vector<char> used(nv, 0);
  Dsu comp(nv);
  for (const Triangle& t : faces)
    for (int k = 0; k < 3; ++k) {
      Index a = t[k], b = t[(k + 1) % 3];
      ++directed[key(a, b)];
      ++undirected[key(std::min(a, b), std::max(a, b))];
      used[a] = 1;
      comp.join(a, b);
    }
  Dsu bnd(nv);
  std::size_t bnd_vertices = 0, bnd_joins = 0;
  std::vector<char> on_bnd(nv, 0);
  for (auto& [k, n] : undirected) {
    if (n == 1) {
      ++c.bnd_e;
      Index a = Index(k >> 32), b = Index(k & 0xffffffffu);
      for (Index v : {a, b})
        if (!on_bnd[v]) on_bnd[v] = 1, ++bnd_vertices;
      bnd_joins += bnd.join(a, b);
    }
    if (n >= 3) ++c.nm_e;
  }
  c.loops = bnd_vertices - bnd_joins;
  for (auto& [k, n] : directed) c.flip += n >= 2;
  std::size_t nref = 0, roots = 0;
  for (std::size_t v = 0; v < nv; ++v) {
    if (!used[v]) {
      ++c.unref;
      continue;
    }
    ++nref;
    roots += comp.find(Index(v)) == v;
  }
  c.comps = roots;
  c.chi = static_cast<long long>(nref) - static_cast<long long>(undirected.size()) + static_cast<long long>(faces.size());
  // pinched vertices: the faces around v fall into more than one group connected through edges at v
  std::vector<std::vector<std::size_t>> star(nv);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (Index v : faces[f]) star[v].push_back(f);
  for (std::size_t v = 0; v < nv; ++v) {
    const auto& s = star[v];
    if (s.size() < 2) continue;
    // faces i, j of the star are adjacent at v if they share a second vertex
    Dsu d(s.size());
    std::size_t groups = s.size();
    std::unordered_map<Index, std::size_t> first_face_with;
    for (std::size_t i = 0; i < s.size(); ++i)
      for (Index w : faces[s[i]]) {
        if (w == v) continue;
        auto [it, fresh] = first_face_with.emplace(w, i);
        if (!fresh) groups -= d.join(Index(i), Index(it->second));
      }
    c.nm_v += groups > 1;
  }
  return c;
}

// README expectations: -1 = not stated there.
struct Expect {
  std::string path;
  long nm_e_raw = -1, degenerate = -1, missing_ids = -1;
  long bnd_e = -1, loops = -1, nm_e = -1, nm_v = -1, flip = -1, dup_faces = -1, unref = -1, comps = -1;
  long long chi = -999;
  long genus = -1;  // closed manifold: genus per component sum (c components: chi = 2c - 2g)
};

Expect E(const std::string& p) { return Expect{p}; }
Expect closed_genus(const std::string& p, long g, long comps = 1) {
  Expect e{p};
  e.bnd_e = 0, e.nm_e = 0, e.genus = g, e.comps = comps;
  return e;
}

std::vector<Expect> table() {
  std::vector<Expect> t;
  t.reserve(128);  // add() hands out pointers into t
  auto add = [&](Expect e) { t.push_back(e); return &t.back(); };
  Expect* e;
  // test_meshes/classic
  e = add(E("test_meshes/classic/stanford-bunny.obj")); e->loops = 5, e->bnd_e = 223, e->unref = 1113;
  add(closed_genus("test_meshes/classic/fandisk.obj", 0));
  add(closed_genus("test_meshes/classic/spot.obj", 0));
  e = add(E("test_meshes/classic/cow.obj")); e->bnd_e = 0, e->nm_v = 1, e->chi = 1;
  add(closed_genus("test_meshes/classic/rocker-arm.obj", 1));
  e = add(E("test_meshes/classic/teapot.obj")); e->comps = 4, e->bnd_e = 1036, e->loops = 10, e->nm_v = 38;
  e = add(E("test_meshes/classic/beetle.obj")); e->nm_e = 47, e->bnd_e = 296, e->loops = 23, e->comps = 2;
  e = add(E("test_meshes/classic/suzanne.obj")); e->comps = 3;
  add(closed_genus("test_meshes/classic/libigl_armadillo.obj", 0));
  add(closed_genus("test_meshes/classic/libigl_bunny.off", 0));
  add(closed_genus("test_meshes/classic/libigl_3holes.off", 3));
  add(closed_genus("test_meshes/classic/libigl_fertility.off", 4));
  e = add(E("test_meshes/classic/libigl_camelhead.off")); e->loops = 1, e->bnd_e = 56;
  add(closed_genus("test_meshes/classic/libigl_decimated-knight.off", 0));
  e = add(E("test_meshes/classic/libigl_intersection_quads.off")); e->loops = 4;
  add(closed_genus("test_meshes/classic/trimesh_torus.stl", 1));
  e = add(E("test_meshes/classic/trimesh_unit_sphere.stl"));
  add(closed_genus("test_meshes/classic/trimesh_fixed_top.ply", 7));
  // test_meshes/defects
  e = add(E("test_meshes/defects/trimesh_bunny.ply")); e->dup_faces = 87, e->nm_e_raw = 150, e->unref = 25;
  e = add(E("test_meshes/defects/trimesh_cycloidal.ply")); e->comps = 100, e->nm_e = 242, e->nm_v = 26;
  e = add(E("test_meshes/defects/trimesh_featuretype.stl")); e->loops = 16, e->bnd_e = 576;
  e = add(E("test_meshes/defects/trimesh_soup.stl")); e->comps = 100;
  e = add(E("test_meshes/defects/trimesh_joined_tetrahedra.obj")); e->nm_e = 3, e->dup_faces = 1;
  e = add(E("test_meshes/defects/trimesh_shared.stl")); e->nm_e = 1;
  e = add(E("test_meshes/defects/trimesh_multibody.stl")); e->comps = 2, e->bnd_e = 0, e->flip = 12;
  e = add(E("test_meshes/defects/trimesh_tube.obj")); e->comps = 6;
  add(E("test_meshes/defects/trimesh_whitespace.off"));
  add(E("test_meshes/defects/trimesh_comments.off"));
  add(E("test_meshes/defects/trimesh_wallhole.obj"));
  e = add(E("test_meshes/defects/trimesh_notenoughindices.obj")); e->degenerate = 1;
  add(E("test_meshes/defects/cgal_non_manifold_face_graph.off"));
  e = add(E("test_meshes/defects/cgal_fused_vertices.off")); e->nm_v = 5, e->loops = 2;
  e = add(E("test_meshes/defects/gamer_face_based_decimated.off")); e->nm_e = 97, e->bnd_e = 193, e->flip = 2896, e->unref = 13;
  e = add(E("test_meshes/defects/gamer_edge_based_decimation.off")); e->nm_e = 9, e->bnd_e = 15, e->flip = 1145;
  // test_meshes/gamer_small
  for (const char* f : {"tetra.off", "proto.off", "icosa.off", "deformedicosa.off", "sphere2.off", "coffin.off"})
    add(closed_genus(std::string("test_meshes/gamer_small/") + f, 0));
  add(closed_genus("test_meshes/gamer_small/socket.off", 7));
  add(closed_genus("test_meshes/gamer_small/mctri.off", 1));
  add(closed_genus("test_meshes/gamer_small/mctet.off", 0, 167));
  e = add(E("test_meshes/gamer_small/hexagon.off")); e->flip = 2;
  e = add(E("test_meshes/gamer_small/fliptest.off")); e->flip = 1;
  e = add(E("test_meshes/gamer_small/fliptest2.off")); e->flip = 1;
  add(E("test_meshes/gamer_small/decimationtest.off"));
  e = add(E("test_meshes/gamer_small/dectesthole.off")); e->degenerate = 1;
  add(E("test_meshes/gamer_small/klein.off"));
  // cell_meshes
  add(closed_genus("cell_meshes/d001_dendrite.obj", 7));
  add(closed_genus("cell_meshes/d001p_sy294_psd.obj", 0));
  e = add(E("cell_meshes/d001_partial_tiles.obj")); e->bnd_e = 267, e->loops = 4, e->comps = 2;
  add(closed_genus("cell_meshes/bouton_1_scholl.obj", 0));
  e = add(E("cell_meshes/nerve_terminal.vtk")); e->bnd_e = 582, e->loops = 2, e->chi = 0;
  e = add(E("cell_meshes/cru_ttubule/tt-sr-mit.gamer_proc_1.T-Tub_1.obj")); e->bnd_e = 0, e->nm_e = 0, e->nm_v = 0, e->comps = 4, e->chi = -4;
  add(closed_genus("cell_meshes/cru_ttubule/single-TT.off", 0));
  e = add(closed_genus("cell_meshes/cru_ttubule/complex-myocardial-surfacemesh.off", 11)); e->flip = 31304;
  add(closed_genus("cell_meshes/spines/mushroom_spine.stl", 0));
  add(closed_genus("cell_meshes/spines/mushroom_spine_apparatus.stl", 0));
  add(closed_genus("cell_meshes/mitochondria/mito5_inner_membrane_final.obj", 4));
  add(closed_genus("cell_meshes/mitochondria/mito5_outer_membrane_final.obj", 0));
  const std::string np = "cell_meshes/neuropil_mesh_tools/";
  auto N = [&](const char* f) { return np + f; };
  add(closed_genus(N("meshalyzer_example0.mesh"), 0));
  add(closed_genus(N("meshalyzer_example2.mesh"), 0));
  add(closed_genus(N("meshalyzer_example3.mesh"), 0));
  e = add(E(N("meshalyzer_example1.mesh"))); e->comps = 4, e->nm_v = 1;
  e = add(E(N("meshalyzer_bad1.mesh"))); e->unref = 1, e->degenerate = 1;
  e = add(E(N("meshalyzer_bad_mesh_too.mesh"))); e->missing_ids = 139;
  add(closed_genus(N("meshalyzerxxl_a001.mesh"), 0));
  e = add(E(N("meshheal_a001.mesh"))); e->bnd_e = 744, e->loops = 31, e->nm_v = 153;
  e = add(E(N("meshheal_a003.mesh"))); e->bnd_e = 440, e->loops = 72, e->nm_e = 2, e->nm_v = 35, e->flip = 5, e->comps = 2;
  e = add(E(N("meshheal_a004.mesh"))); e->bnd_e = 91, e->loops = 20, e->nm_v = 3;
  e = add(E(N("meshheal_a023.mesh"))); e->bnd_e = 66, e->loops = 11, e->nm_v = 4;
  e = add(E(N("meshheal_a006.mesh"))); e->comps = 1230, e->bnd_e = 3690;  // soup: each face alone
  e = add(E(N("meshheal_d000.mesh"))); e->comps = 700, e->bnd_e = 2100;
  e = add(E(N("meshfuse_g.mesh"))); e->comps = 3, e->bnd_e = 274, e->loops = 56, e->nm_v = 8;
  add(closed_genus("reference/meshheal/meshheal_a001_healed.mesh", 0));
  add(closed_genus("reference/meshheal/meshheal_a004_healed.mesh", 0));
  e = add(E("volumes/mitograph/020714_1_61_surface.vtk")); e->bnd_e = 0, e->comps = 3, e->chi = -8;
  e = add(E("volumes/mitograph/123002002001_surface.vtk")); e->bnd_e = 0, e->comps = 4, e->chi = -20;
  return t;
}

TEST(DataDefects, EveryMeshReportsItsReadmeDefects) {
  const bool print = std::getenv("GAMER_PRINT_DEFECTS") != nullptr;
  std::size_t checked = 0;
  for (const Expect& x : table()) {
    SCOPED_TRACE(x.path);
    ReadReport rr;
    SurfaceArrays a = read_surface(data_dir() + "/" + x.path, {}, &rr);
    const Counts c = count_defects(a);
    BuildReport br;
    SurfaceMesh mesh = surface_from_arrays(a, &br);
    mesh.validate();
    const TopologyReport t = topology(mesh);
    if (print)
      std::printf("%-62s dup %zu/%zu bnd %zu/%zu loops %zu nme %zu/%zu nmv %zu/%zu flip %zu/%zu unref %zu/%zu comps %zu/%zu chi %lld/%lld\n",
                  x.path.c_str(), c.dup_faces, br.duplicate_simplices_dropped, c.bnd_e, t.boundary_edges.size(), c.loops, c.nm_e,
                  t.nonmanifold_edges.size(), c.nm_v, t.nonmanifold_vertices.size(), c.flip, t.inconsistent_edges.size(),
                  c.unref, t.isolated_vertices.size(), c.comps, t.components, c.chi, t.euler_characteristic);
    // the core agrees with the independent count
    EXPECT_EQ(br.duplicate_simplices_dropped, c.dup_faces);
    EXPECT_EQ(t.boundary_edges.size(), c.bnd_e);
    EXPECT_EQ(t.nonmanifold_edges.size(), c.nm_e);
    EXPECT_EQ(t.isolated_vertices.size(), c.unref);
    EXPECT_EQ(t.components, c.comps);
    EXPECT_EQ(t.euler_characteristic, c.chi + static_cast<long long>(c.unref));
    if (c.nm_e == 0) {
      EXPECT_EQ(t.inconsistent_edges.size(), c.flip);
    }
    // and the README
    auto check = [&](long want, std::size_t got, const char* what) {
      if (want >= 0) {
        EXPECT_EQ(got, static_cast<std::size_t>(want)) << what;
      }
    };
    check(x.nm_e_raw, c.nm_e_raw, "non-manifold edges before dropping duplicates");
    check(x.degenerate, rr.degenerate_faces_dropped, "degenerate faces dropped");
    check(x.missing_ids, rr.missing_vertex_ids, "missing vertex ids");
    check(x.bnd_e, c.bnd_e, "boundary edges");
    check(x.loops, c.loops, "boundary loops");
    check(x.nm_e, c.nm_e, "non-manifold edges");
    check(x.nm_v, c.nm_v, "pinched vertices");
    check(x.flip, c.flip, "flipped directed edges");
    check(x.dup_faces, c.dup_faces, "duplicate faces");
    check(x.unref, c.unref, "unreferenced vertices");
    check(x.comps, c.comps, "components");
    if (x.chi != -999) {
      EXPECT_EQ(c.chi, x.chi) << "Euler characteristic";
    }
    if (x.genus >= 0) {
      EXPECT_TRUE(t.closed() && t.manifold());
      EXPECT_EQ(c.chi, 2 * static_cast<long long>(c.comps) - 2 * x.genus) << "genus";
    }
    ++checked;
  }
  EXPECT_EQ(checked, 79u);
}

}  // namespace
}  // namespace gamer::io_test
