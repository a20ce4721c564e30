"""The add-on's modules import each other at the top only (issue 20): an import of an add-on
module inside a function exists only to dodge an import cycle, so this test fails on one, with the
file and line, and on any cycle among the top-level imports."""
import ast
import os
import pathlib

SOURCE = pathlib.Path(os.environ.get("GAMER_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
ADDON = SOURCE / "blendgamer"


def addon_imports(tree):
    """(node, imported add-on module names) for each relative or blendgamer.* import in tree."""
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level >= 1:
            if node.module:
                yield node, [node.module.split(".")[0]]
            else:
                yield node, [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module == "blendgamer":
            yield node, [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and (node.module or "").startswith("blendgamer."):
            yield node, [node.module.split(".")[1]]
        elif isinstance(node, ast.Import):
            names = [a.name.split(".")[1] for a in node.names if a.name.startswith("blendgamer.")]
            if names:
                yield node, names


def function_local_addon_imports(path):
    tree = ast.parse(path.read_text(), str(path))
    top = {id(n) for n in tree.body}
    for node, _names in addon_imports(tree):
        if id(node) not in top:
            yield node.lineno


def module_graph():
    modules = {p.stem for p in ADDON.glob("*.py")}
    graph = {}
    for path in sorted(ADDON.glob("*.py")):
        tree = ast.parse(path.read_text(), str(path))
        graph[path.stem] = sorted({name for _node, names in addon_imports(tree)
                                   for name in names if name in modules and name != path.stem})
    return graph


def cycles(graph):
    """Each import cycle once, as a list of modules starting at its smallest name."""
    found = set()

    def walk(node, path):
        for nxt in graph.get(node, ()):
            if nxt in path:
                loop = path[path.index(nxt):]
                k = loop.index(min(loop))
                found.add(tuple(loop[k:] + loop[:k]))
            elif len(path) < len(graph):
                walk(nxt, path + [nxt])

    for start in graph:
        walk(start, [start])
    return sorted(found)


def test_no_add_on_module_imports_another_inside_a_function():
    found = [f"blendgamer/{path.name}:{line}" for path in sorted(ADDON.glob("*.py"))
             for line in function_local_addon_imports(path)]
    assert found == []


def test_the_add_on_modules_import_each_other_without_a_cycle():
    assert cycles(module_graph()) == []


def test_the_checks_see_a_local_import_and_a_cycle(tmp_path):
    sample = tmp_path / "sample.py"
    sample.write_text("from . import mesh_io\nimport bpy\n\ndef f():\n    from . import metadata\n"
                      "    import numpy\n    from .markers import UNMARKED\n"
                      "    from blendgamer import text\n")
    assert list(function_local_addon_imports(sample)) == [5, 7, 8]
    assert cycles({"a": ["b"], "b": ["c"], "c": ["a"], "d": ["a"]}) == [("a", "b", "c")]
    assert cycles({"a": ["b"], "b": []}) == []
