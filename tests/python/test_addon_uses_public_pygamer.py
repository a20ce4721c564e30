"""The add-on and the examples call pygamer's public API only (issue 20): a use of pygamer._core
there, as an import or as an attribute, fails this test with the file and line."""
import ast
import os
import pathlib

SOURCE = pathlib.Path(os.environ.get("GAMER_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
CHECKED = ("blendgamer", "docs/examples")


def private_uses(path):
    tree = ast.parse(path.read_text(), str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute) and node.attr == "_core":
            yield node.lineno
        elif isinstance(node, ast.ImportFrom) and node.module and (
                node.module.startswith("pygamer._core")
                or (node.module == "pygamer" and any(a.name == "_core" for a in node.names))):
            yield node.lineno
        elif isinstance(node, ast.Import) and any(a.name.startswith("pygamer._core") for a in node.names):
            yield node.lineno


def test_no_file_of_the_add_on_or_the_examples_reaches_into_pygamer_core():
    found = [f"{path.relative_to(SOURCE)}:{line}" for folder in CHECKED
             for path in sorted((SOURCE / folder).rglob("*.py")) for line in private_uses(path)]
    assert found == []


def test_the_check_sees_each_way_of_reaching_in(tmp_path):
    sample = tmp_path / "sample.py"
    sample.write_text("import pygamer\nfrom pygamer import _core\nimport pygamer._core\n"
                      "pygamer._core.tet_quality(V, T)\nfrom pygamer._core import write_vtu\n")
    assert sorted(private_uses(sample)) == [2, 3, 4, 5]
