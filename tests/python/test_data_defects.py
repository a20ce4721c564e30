"""Issue 2 §7 through pygamer: every mesh of shared/data/test_meshes and shared/data/cell_meshes (and
the healed meshes of reference/meshheal) loads with pygamer.read and mesh.topology() reports the
defects shared/data/README.md lists. Relations to the README's counts (same as
tests/cpp/test_data_defects.cpp): "flip" (directed edges used twice) == len(inconsistent_edges) on
meshes without non-manifold edges; "loops" = connected components of the boundary-edge graph
(computed here from topology()["boundary_edges"]); duplicate faces = report["duplicate_faces_dropped"];
"unref" = isolated_vertices; the core's euler_characteristic counts isolated vertices too; genus g of a closed manifold with c components: chi = 2c - 2g.
The README counts that cannot be ours are left out, with the reason in
tests/cpp/test_data_defects.cpp (trimesh_bunny nm-e 150 counts duplicated faces, we see 125 after
dropping them; meshalyzer_bad1's nm-e comes from a degenerate face the reader drops;
meshalyzer_bad_mesh_too's degenerate/duplicate/nm-e counts are not reproducible from vertex ids).
"""
import numpy as np
import pytest

import pygamer

NP = "cell_meshes/neuropil_mesh_tools/"
GS = "test_meshes/gamer_small/"


def closed(genus, comps=1, **kw):
    return dict(bnd_e=0, nm_e=0, genus=genus, comps=comps, **kw)


# README values (only what the README states for each file)
TABLE = {
    "test_meshes/classic/stanford-bunny.obj": dict(loops=5, bnd_e=223, unref=1113),
    "test_meshes/classic/fandisk.obj": closed(0),
    "test_meshes/classic/spot.obj": closed(0),
    "test_meshes/classic/cow.obj": dict(bnd_e=0, nm_v=1, chi=1),
    "test_meshes/classic/rocker-arm.obj": closed(1),
    "test_meshes/classic/teapot.obj": dict(comps=4, bnd_e=1036, loops=10, nm_v=38),
    "test_meshes/classic/beetle.obj": dict(nm_e=47, bnd_e=296, loops=23, comps=2),
    "test_meshes/classic/suzanne.obj": dict(comps=3),
    "test_meshes/classic/libigl_armadillo.obj": closed(0),
    "test_meshes/classic/libigl_bunny.off": closed(0),
    "test_meshes/classic/libigl_3holes.off": closed(3),
    "test_meshes/classic/libigl_fertility.off": closed(4),
    "test_meshes/classic/libigl_camelhead.off": dict(loops=1, bnd_e=56),
    "test_meshes/classic/libigl_decimated-knight.off": closed(0),
    "test_meshes/classic/libigl_intersection_quads.off": dict(loops=4),
    "test_meshes/classic/trimesh_torus.stl": closed(1),
    "test_meshes/classic/trimesh_unit_sphere.stl": dict(),
    "test_meshes/classic/trimesh_fixed_top.ply": closed(7),
    "test_meshes/defects/trimesh_bunny.ply": dict(dup_faces=87, nm_e=125, unref=25),
    "test_meshes/defects/trimesh_cycloidal.ply": dict(comps=100, nm_e=242, nm_v=26),
    "test_meshes/defects/trimesh_featuretype.stl": dict(loops=16, bnd_e=576),
    "test_meshes/defects/trimesh_soup.stl": dict(comps=100),
    "test_meshes/defects/trimesh_joined_tetrahedra.obj": dict(nm_e=3, dup_faces=1),
    "test_meshes/defects/trimesh_shared.stl": dict(nm_e=1),
    "test_meshes/defects/trimesh_multibody.stl": dict(comps=2, bnd_e=0, flip=12),
    "test_meshes/defects/trimesh_tube.obj": dict(comps=6),
    "test_meshes/defects/trimesh_whitespace.off": dict(),
    "test_meshes/defects/trimesh_comments.off": dict(),
    "test_meshes/defects/trimesh_wallhole.obj": dict(),
    "test_meshes/defects/trimesh_notenoughindices.obj": dict(degenerate=1),
    "test_meshes/defects/cgal_non_manifold_face_graph.off": dict(),
    "test_meshes/defects/cgal_fused_vertices.off": dict(nm_v=5, loops=2),
    "test_meshes/defects/gamer_face_based_decimated.off": dict(nm_e=97, bnd_e=193, unref=13),  # flip 2896 incl. nm-e: C++
    "test_meshes/defects/gamer_edge_based_decimation.off": dict(nm_e=9, bnd_e=15),  # flip 1145 incl. nm-e: C++
    **{GS + f: closed(0) for f in ["tetra.off", "proto.off", "icosa.off", "deformedicosa.off", "sphere2.off", "coffin.off"]},
    GS + "socket.off": closed(7),
    GS + "mctri.off": closed(1),
    GS + "mctet.off": closed(0, comps=167),
    GS + "hexagon.off": dict(flip=2),
    GS + "fliptest.off": dict(flip=1),
    GS + "fliptest2.off": dict(flip=1),
    GS + "decimationtest.off": dict(),
    GS + "dectesthole.off": dict(degenerate=1),
    GS + "klein.off": dict(),
    "cell_meshes/d001_dendrite.obj": closed(7),
    "cell_meshes/d001p_sy294_psd.obj": closed(0),
    "cell_meshes/d001_partial_tiles.obj": dict(bnd_e=267, loops=4, comps=2),
    "cell_meshes/bouton_1_scholl.obj": closed(0),
    "cell_meshes/nerve_terminal.vtk": dict(bnd_e=582, loops=2, chi=0),
    "cell_meshes/cru_ttubule/tt-sr-mit.gamer_proc_1.T-Tub_1.obj": dict(bnd_e=0, nm_e=0, nm_v=0, comps=4, chi=-4),
    "cell_meshes/cru_ttubule/single-TT.off": closed(0),
    "cell_meshes/cru_ttubule/complex-myocardial-surfacemesh.off": closed(11, flip=31304),
    "cell_meshes/spines/mushroom_spine.stl": closed(0),
    "cell_meshes/spines/mushroom_spine_apparatus.stl": closed(0),
    "cell_meshes/mitochondria/mito5_inner_membrane_final.obj": closed(4),
    "cell_meshes/mitochondria/mito5_outer_membrane_final.obj": closed(0),
    NP + "meshalyzer_example0.mesh": closed(0),
    NP + "meshalyzer_example2.mesh": closed(0),
    NP + "meshalyzer_example3.mesh": closed(0),
    NP + "meshalyzer_example1.mesh": dict(comps=4, nm_v=1),
    NP + "meshalyzer_bad1.mesh": dict(unref=1, nm_e=0, degenerate=1),
    NP + "meshalyzer_bad_mesh_too.mesh": dict(missing_ids=139),
    NP + "meshalyzerxxl_a001.mesh": closed(0),
    NP + "meshheal_a001.mesh": dict(bnd_e=744, loops=31, nm_v=153),
    NP + "meshheal_a003.mesh": dict(bnd_e=440, loops=72, nm_e=2, nm_v=35, comps=2),  # README flip 5 counts nm-e too: checked in C++
    NP + "meshheal_a004.mesh": dict(bnd_e=91, loops=20, nm_v=3),
    NP + "meshheal_a023.mesh": dict(bnd_e=66, loops=11, nm_v=4),
    NP + "meshheal_a006.mesh": dict(comps=1230, bnd_e=3690),
    NP + "meshheal_d000.mesh": dict(comps=700, bnd_e=2100),
    NP + "meshfuse_g.mesh": dict(comps=3, bnd_e=274, loops=56, nm_v=8),
    "reference/meshheal/meshheal_a001_healed.mesh": closed(0),
    "reference/meshheal/meshheal_a004_healed.mesh": closed(0),
    "volumes/mitograph/020714_1_61_surface.vtk": dict(bnd_e=0, comps=3, chi=-8),
    "volumes/mitograph/123002002001_surface.vtk": dict(bnd_e=0, comps=4, chi=-20),
}


def boundary_loops(edges):
    """Connected components of the graph of boundary edges ((k, 2) vertex rows)."""
    if len(edges) == 0:
        return 0
    parent = {}

    def find(x):
        while parent.setdefault(x, x) != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for a, b in np.asarray(edges).tolist():
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[ra] = rb
    return len({find(v) for v in parent})


def test_table_covers_every_mesh_file(data_dir):
    root = data_dir
    files = set()
    for sub in ["test_meshes", "cell_meshes"]:
        for p in (root / sub).rglob("*"):
            if p.suffix.lower() in {".off", ".obj", ".ply", ".stl", ".mesh", ".vtk"} and p.name != "projective.off":
                files.add(str(p.relative_to(root)))
    assert files <= set(TABLE), sorted(files - set(TABLE))
    assert len(TABLE) == 79


@pytest.mark.parametrize("path", sorted(TABLE))
def test_readme_defects(data_dir, path):
    want = TABLE[path]
    mesh, report = pygamer.read(data_dir / path, return_report=True)
    mesh.validate()
    t = mesh.topology()
    got = dict(
        bnd_e=len(t["boundary_edges"]),
        loops=boundary_loops(t["boundary_edges"]),
        nm_e=len(t["nonmanifold_edges"]),
        nm_v=len(t["nonmanifold_vertices"]),
        dup_faces=report["duplicate_faces_dropped"],
        unref=len(t["isolated_vertices"]),
        comps=t["components"],
        chi=t["euler_characteristic"],
        missing_ids=report["missing_vertex_ids"],
        degenerate=report["degenerate_faces_dropped"],
    )
    if len(t["nonmanifold_edges"]) == 0:
        got["flip"] = len(t["inconsistent_edges"])
    for key, value in want.items():
        if key == "genus":
            assert t["closed"] and t["manifold"]
            assert t["euler_characteristic"] == 2 * t["components"] - 2 * value, "genus"
        elif key == "flip" and "flip" not in got:
            pytest.fail("flip given for a mesh with non-manifold edges")
        else:
            assert got[key] == value, key


def test_meshheal_a003_healed_is_a_clean_file_error(data_dir):
    with pytest.raises(pygamer.FileError, match=r"meshheal_a003_healed\.mesh:2: expected a 'Vertex"):
        pygamer.read(data_dir / "reference/meshheal/meshheal_a003_healed.mesh")
