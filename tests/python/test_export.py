"""Every writer's file is read back by the real reader (dolfinx, legacy dolfin, meshio, gmsh) and checked for
vertex, cell and face counts and every marker. Simplices are compared by their vertex coordinates, since
readers may renumber."""
import os
import re

import numpy as np
import pytest

import pygamer
from pygamer import _core
from tet_meshes import coord_key, nested_mesh, box


@pytest.fixture(scope="module")
def mesh():
    m, _, _ = nested_mesh(_core)
    return m


def expected(mesh):
    V = mesh["vertices"]
    cells = {coord_key(V, c): int(m) for c, m in zip(mesh["cells"], mesh["cell_markers"])}
    faces = {coord_key(V, f): int(m) for f, m in zip(mesh["faces"], mesh["face_markers"]) if m != 0}
    return cells, faces


def marked_vertices(mesh):
    """{vertex coordinates: marker} of the vertices with a marker other than 0."""
    return {tuple(float(x) for x in p): int(m) for p, m in zip(mesh["vertices"], mesh["vertex_markers"]) if m != 0}


def args(mesh):
    return (mesh["vertices"], mesh["cells"], mesh["cell_markers"], mesh["faces"], mesh["face_markers"])


def vargs(mesh):
    """args with the vertex markers, for the writers that store them."""
    return args(mesh) + (mesh["vertex_markers"],)


def point_markers(points, values):
    return {tuple(float(x) for x in p): int(v) for p, v in zip(points, values)}


def test_mesh_has_unmarked_and_interface_faces(mesh):
    fm = mesh["face_markers"]
    assert (fm == 0).sum() == 1 and (fm == 20).sum() > 0 and (fm == 21).sum() == 5
    # Vertex markers: the box corners 10 (the unmarked face's corners are on marked faces too), the sphere's
    # vertices 21 on the five 21-faces (the larger marker wins), 20 elsewhere; interior vertices 0.
    vm = mesh["vertex_markers"]
    assert set(np.unique(vm)) == {0, 10, 20, 21} and (vm == 10).sum() == 8


def test_dolfin_xml_legacy_dolfin(mesh, tmp_path):
    dolfin = pytest.importorskip("dolfin")
    path = str(tmp_path / "m.xml")
    assert _core.write_dolfin_xml(path, *vargs(mesh)) == [path]
    text = open(path).read()
    x = repr(float(mesh["vertices"][40][0]))
    assert f'x="{x}"' in text  # full precision (shortest repr of the double)
    m = dolfin.Mesh(path)
    assert m.num_vertices() == len(mesh["vertices"]) and m.num_cells() == len(mesh["cells"])
    V = m.coordinates()
    want_cells, want_faces = expected(mesh)
    cm = m.domains().markers(3)
    assert len(cm) == len(mesh["cells"])
    got_cells = {coord_key(V, m.cells()[c]): int(v) for c, v in cm.items()}
    assert got_cells == want_cells
    m.init(2)
    fm = m.domains().markers(2)
    facets = m.topology()(2, 0)
    got_faces = {coord_key(V, facets(f)): int(v) for f, v in fm.items()}
    assert got_faces == want_faces
    # The same through a MeshFunction, as FEniCS scripts use it.
    mf = dolfin.MeshFunction("size_t", m, 2, m.domains())
    vals = mf.array()
    assert sorted(vals[list(fm.keys())].tolist()) == sorted(want_faces.values())

    # Vertex markers: mesh value collection dim 0, read into the domains and a vertex MeshFunction.
    vm = m.domains().markers(0)
    assert {tuple(float(x) for x in V[v]): int(val) for v, val in vm.items()} == marked_vertices(mesh)
    vf = dolfin.MeshFunction("size_t", m, 0, m.domains()).array()
    assert point_markers(V[list(vm.keys())], vf[list(vm.keys())]) == marked_vertices(mesh)


def test_xdmf_dolfinx(mesh, tmp_path):
    pytest.importorskip("dolfinx")
    from mpi4py import MPI
    import dolfinx.io
    import dolfinx.mesh
    path = str(tmp_path / "m.xdmf")
    assert _core.write_xdmf(path, *vargs(mesh)) == [path, str(tmp_path / "m.h5")]
    with dolfinx.io.XDMFFile(MPI.COMM_WORLD, path, "r") as f:
        m = f.read_mesh(name="mesh")
        m.topology.create_connectivity(2, 3)
        m.topology.create_connectivity(0, 3)
        ct = f.read_meshtags(m, name="cell_tags")
        ft = f.read_meshtags(m, name="facet_tags")
        vt = f.read_meshtags(m, name="vertex_tags")
    assert m.geometry.x.shape[0] == len(mesh["vertices"])
    assert m.topology.index_map(3).size_local == len(mesh["cells"])
    X = m.geometry.x
    want_cells, want_faces = expected(mesh)
    # Geometry nodes of cells from the dofmap; of facets through topology vertices (P1: aligned per cell).
    m.topology.create_connectivity(3, 0)
    m.topology.create_connectivity(2, 0)
    c2v, dofmap = m.topology.connectivity(3, 0), m.geometry.dofmap
    v2node = np.zeros(m.topology.index_map(0).size_local, dtype=np.int64)
    for c in range(len(mesh["cells"])):
        v2node[c2v.links(c)] = dofmap.links(c)
    got_cells = {coord_key(X, dofmap.links(c)): int(v) for c, v in zip(ct.indices, ct.values)}
    assert len(ct.indices) == len(mesh["cells"]) and got_cells == want_cells
    f2v = m.topology.connectivity(2, 0)
    got_faces = {coord_key(X, v2node[f2v.links(f)]): int(v) for f, v in zip(ft.indices, ft.values)}
    assert len(ft.indices) == len(want_faces) and got_faces == want_faces
    assert vt.dim == 0 and len(vt.indices) == len(marked_vertices(mesh))
    assert point_markers(X[v2node[vt.indices]], vt.values) == marked_vertices(mesh)


def test_vtu_meshio(mesh, tmp_path):
    import meshio
    path = str(tmp_path / "m.vtu")
    paths = _core.write_vtu(path, *vargs(mesh))
    assert paths == [path, str(tmp_path / "m_faces.vtu")]
    m = meshio.read(path)
    assert len(m.points) == len(mesh["vertices"])
    want_vertices = point_markers(mesh["vertices"], mesh["vertex_markers"])
    assert point_markers(m.points, m.point_data["vertex_markers"]) == want_vertices
    tets = m.cells_dict["tetra"]
    assert len(tets) == len(mesh["cells"])
    want_cells, want_faces = expected(mesh)
    got = {coord_key(m.points, c): int(v) for c, v in zip(tets, m.cell_data_dict["cell_markers"]["tetra"])}
    assert got == want_cells
    f = meshio.read(paths[1])
    tris = f.cells_dict["triangle"]
    got = {coord_key(f.points, t): int(v) for t, v in zip(tris, f.cell_data_dict["face_markers"]["triangle"])}
    assert len(tris) == len(want_faces) and got == want_faces
    assert point_markers(f.points, f.point_data["vertex_markers"]) == want_vertices


def test_vtu_vtk(mesh, tmp_path):
    vtk = pytest.importorskip("vtk")
    from vtk.util.numpy_support import vtk_to_numpy
    path = str(tmp_path / "m.vtu")
    _core.write_vtu(path, *vargs(mesh))
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    g = r.GetOutput()
    assert g.GetNumberOfPoints() == len(mesh["vertices"]) and g.GetNumberOfCells() == len(mesh["cells"])
    assert np.array_equal(vtk_to_numpy(g.GetCellData().GetArray("cell_markers")), mesh["cell_markers"])
    assert np.array_equal(vtk_to_numpy(g.GetPoints().GetData()), mesh["vertices"])
    assert np.array_equal(vtk_to_numpy(g.GetPointData().GetArray("vertex_markers")), mesh["vertex_markers"])


def test_gmsh_api_and_meshio(mesh, tmp_path):
    gmsh = pytest.importorskip("gmsh")
    path = str(tmp_path / "m.msh")
    _core.write_gmsh(path, *args(mesh), cell_names={1: "cytosol", 2: "organelle"}, face_names={10: "outer"})
    want_cells, want_faces = expected(mesh)
    gmsh.initialize()
    try:
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.open(path)
        tags, coords, _ = gmsh.model.mesh.getNodes()
        assert len(tags) == len(mesh["vertices"])
        X = np.zeros((int(tags.max()) + 1, 3))
        X[tags.astype(int)] = coords.reshape(-1, 3)
        groups = gmsh.model.getPhysicalGroups()
        assert sorted(groups) == [(2, 10), (2, 20), (2, 21), (3, 1), (3, 2)]
        names = {(d, t): gmsh.model.getPhysicalName(d, t) for d, t in groups}
        assert names == {(2, 10): "outer", (2, 20): "boundary_20", (2, 21): "boundary_21", (3, 1): "cytosol",
                         (3, 2): "organelle"}
        got_cells, got_faces = {}, {}
        for dim, tag in groups:
            for ent in gmsh.model.getEntitiesForPhysicalGroup(dim, tag):
                etypes, _, enodes = gmsh.model.mesh.getElements(dim, ent)
                n = 4 if dim == 3 else 3
                for conn in np.asarray(enodes[0]).reshape(-1, n).astype(int):
                    (got_cells if dim == 3 else got_faces)[coord_key(X, conn)] = tag
        assert got_cells == want_cells and got_faces == want_faces
    finally:
        gmsh.finalize()
    import meshio
    m = meshio.read(path)
    assert len(m.cells_dict["tetra"]) == len(mesh["cells"]) and len(m.cells_dict["triangle"]) == len(want_faces)
    phys = m.cell_data_dict["gmsh:physical"]
    got = {coord_key(m.points, c): int(v) for c, v in zip(m.cells_dict["tetra"], phys["tetra"])}
    assert got == want_cells


def test_gmsh_negative_marker_error(mesh, tmp_path):
    cm = mesh["cell_markers"].copy()
    cm[4] = -3
    with pytest.raises(pygamer.FileError, match="cell 4 has marker -3"):
        _core.write_gmsh(str(tmp_path / "x.msh"), mesh["vertices"], mesh["cells"], cm, mesh["faces"], mesh["face_markers"])


def test_tetgen_meshio(mesh, tmp_path):
    import meshio
    base = str(tmp_path / "m")
    assert _core.write_tetgen(base, *vargs(mesh)) == [base + ".node", base + ".ele", base + ".face"]
    m = meshio.read(base + ".node", file_format="tetgen")
    assert np.array_equal(m.points, mesh["vertices"])
    assert np.array_equal(m.point_data["tetgen:ref"], mesh["vertex_markers"])  # the .node boundary marker
    assert np.array_equal(m.cells_dict["tetra"], mesh["cells"])
    # .ele attribute and .face markers (meshio does not read them): parse the documented columns.
    ele = np.loadtxt(base + ".ele", skiprows=2, dtype=np.int64)
    assert np.array_equal(ele[:, 5], mesh["cell_markers"])
    face = np.loadtxt(base + ".face", skiprows=2, dtype=np.int64)
    assert np.array_equal(face[:, 1:4], mesh["faces"]) and np.array_equal(face[:, 4], mesh["face_markers"])


def test_without_vertex_markers_no_vertex_data(mesh, tmp_path):
    # vertex_markers omitted: no marker column, no point data, no vertex collection or tags.
    import meshio
    base = str(tmp_path / "m")
    _core.write_tetgen(base, *args(mesh))
    assert open(base + ".node").read().split("\n")[1] == f"{len(mesh['vertices'])} 3 0 0"
    _core.write_vtu(base + ".vtu", *args(mesh))
    assert "vertex_markers" not in meshio.read(base + ".vtu").point_data
    _core.write_dolfin_xml(base + ".xml", *args(mesh))
    assert 'dim="0"' not in open(base + ".xml").read()
    _core.write_xdmf(base + ".xdmf", *args(mesh))
    assert "vertex_tags" not in open(base + ".xdmf").read()


def test_gmsh_and_comsol_refuse_vertex_markers(mesh, tmp_path):
    for writer, name in ((_core.write_gmsh, "m.msh"), (_core.write_comsol_mphtxt, "m.mphtxt")):
        with pytest.raises(TypeError, match="does not write vertex markers"):
            writer(str(tmp_path / name), *args(mesh), vertex_markers=mesh["vertex_markers"])
        assert not (tmp_path / name).exists()


def test_comsol_mphtxt_structure(mesh, tmp_path):
    # No COMSOL here: check the serialized structure against the format description.
    path = str(tmp_path / "m.mphtxt")
    _core.write_comsol_mphtxt(path, *args(mesh))
    lines = [l.split("#")[0].strip() for l in open(path)]
    lines = [l for l in lines if l]
    i = lines.index("4 Mesh")
    assert lines[i + 1:i + 3] == ["4", "3"]
    nv = int(lines[i + 3])
    assert nv == len(mesh["vertices"]) and lines[i + 4] == "0"
    X = np.array([[float(x) for x in l.split()] for l in lines[i + 5:i + 5 + nv]])
    assert np.array_equal(X, mesh["vertices"])
    j = i + 5 + nv
    assert lines[j] == "2" and lines[j + 1] == "3 tet" and lines[j + 2] == "4"
    nc = int(lines[j + 3])
    T = np.array([[int(x) for x in l.split()] for l in lines[j + 4:j + 4 + nc]])
    assert np.array_equal(T, mesh["cells"])
    k = j + 4 + nc
    assert int(lines[k]) == nc
    assert [int(x) for x in lines[k + 1:k + 1 + nc]] == mesh["cell_markers"].tolist()
    k += 1 + nc
    assert lines[k] == "3 tri" and lines[k + 1] == "3"
    nf = int(lines[k + 2])
    marked = mesh["face_markers"] != 0
    assert nf == marked.sum()
    Fm = np.array([[int(x) for x in l.split()] for l in lines[k + 3:k + 3 + nf]])
    assert np.array_equal(Fm, mesh["faces"][marked])
    assert [int(x) for x in lines[k + 4 + nf:k + 4 + 2 * nf]] == mesh["face_markers"][marked].tolist()


def test_mcell_mdl_regions(tmp_path):
    b = box((0, 0, 0), (1, 1, 1), 0)
    b["markers"][:4] = 5
    b["markers"][6:8] = 7
    path = str(tmp_path / "cube.mdl")
    _core.write_mcell_mdl(path, b["V"], b["F"], b["markers"], object_name="Cube", face_names={5: "pre"})
    text = open(path).read()
    assert text.startswith("Cube POLYGON_LIST\n{")
    verts = re.findall(r"\[ ([^,\]]+), ([^,\]]+), ([^,\]]+) \]", text.split("ELEMENT_CONNECTIONS")[0])
    assert np.array_equal(np.array(verts, float), b["V"])
    conn = re.findall(r"\[ (\d+), (\d+), (\d+) \]", text.split("ELEMENT_CONNECTIONS")[1])
    assert np.array_equal(np.array(conn, int), b["F"])
    regions = dict(re.findall(r"(\w+)\n\s*\{\n\s*ELEMENT_LIST = \[([^\]]*)\]", text))
    assert {k: [int(x) for x in v.split(",")] for k, v in regions.items()} == {"pre": [0, 1, 2, 3], "boundary_7": [6, 7]}
    with pytest.raises(pygamer.FileError, match="invalid MDL region name"):
        _core.write_mcell_mdl(path, b["V"], b["F"], b["markers"], face_names={5: "has space"})


def test_writer_errors(tmp_path, mesh):
    with pytest.raises(pygamer.FileError, match="cannot open for writing"):
        _core.write_dolfin_xml(str(tmp_path / "no" / "such" / "dir.xml"), *args(mesh))
    with pytest.raises(OSError):
        _core.write_vtu(str(tmp_path / "no" / "x.vtu"), *args(mesh))
    with pytest.raises(pygamer.FileError, match="cannot create the HDF5 file"):
        _core.write_xdmf(str(tmp_path / "no" / "x.xdmf"), *args(mesh))
    with pytest.raises(ValueError, match="cell_markers must be a"):
        _core.write_gmsh(str(tmp_path / "x.msh"), mesh["vertices"], mesh["cells"], mesh["cell_markers"][:3])
    with pytest.raises(ValueError, match=r"vertex_markers must be a \(%d,\) array" % len(mesh["vertices"])):
        _core.write_vtu(str(tmp_path / "x.vtu"), *args(mesh), vertex_markers=mesh["vertex_markers"][:-1])
