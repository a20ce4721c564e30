"""The legacy zip in a Blender whose Python is not the module's: a zip whose module is tagged for
Python 3.12, installed into Debian's Blender 3.4 (Python 3.11). The add-on registers, Blender does
not crash, the Info panel of the GAMer tab names both Pythons and the download that fits, and
every operator that needs pygamer fails with that message instead of an ImportError."""
import json
import re
import shutil
import subprocess
import textwrap

import pytest

from conftest import SOURCE_DIR, clean_env, rewrite_zip

BLENDER = shutil.which("blender")
pytestmark = pytest.mark.skipif(BLENDER is None, reason="blender is not installed")
DATA = SOURCE_DIR / "docs" / "examples" / "data"

# Every operator that calls pygamer, with what it needs to get that far.
OPERATORS = {
    "gamer.check_topology": {}, "gamer.smooth_surface": {}, "gamer.normal_smooth": {},
    "gamer.refine": {}, "gamer.coarsen_dense": {}, "gamer.coarsen_flat": {},
    "gamer.fill_holes": {}, "gamer.repair_self_intersections": {}, "gamer.quality_check": {},
    "gamer.mesh_report": {}, "gamer.curvature": {}, "gamer.add_enclosing_domain": {},
    "gamer.tetrahedralize": {},
    "import_scene.gamer_surface": {"filepath": str(DATA / "single-TT.off")},
    "import_scene.gamer_molecule": {"filepath": str(DATA / "2jho.pdb")},
}

SCRIPT = textwrap.dedent(r'''
    import json, sys, types, bpy, addon_utils
    zip_path, operators = sys.argv[sys.argv.index("--") + 1:]
    bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True)
    addon_utils.modules_refresh()
    bpy.ops.preferences.addon_enable(module="blendgamer")
    import blendgamer
    from blendgamer import _pygamer, panels
    out = {"enabled": "blendgamer" in bpy.context.preferences.addons,
           "python": list(sys.version_info[:2]), "error": _pygamer.error()}

    class Recorder:
        """Records the labels a draw() makes, in every sub-layout."""
        def __init__(self, log):
            self.__dict__["log"] = log
        def __getattr__(self, name):
            def call(*args, **kwargs):
                if name == "label":
                    self.log.append(kwargs.get("text", ""))
                return Recorder(self.log)
            return call
        def __setattr__(self, name, value):
            pass

    labels = []
    context = types.SimpleNamespace(region=types.SimpleNamespace(width=300),
                                    preferences=bpy.context.preferences)
    panels.GAMER_PT_info.draw(types.SimpleNamespace(layout=Recorder(labels)), context)
    out["info_panel"] = labels

    bpy.ops.mesh.primitive_cube_add()
    bpy.ops.gamer.domain_add_selected()
    out["operators"] = {}
    for idname, kwargs in json.loads(operators).items():
        area, name = idname.split(".")
        try:
            result = sorted(getattr(getattr(bpy.ops, area), name)('EXEC_DEFAULT', **kwargs))
            out["operators"][idname] = {"result": result, "error": None}
        except RuntimeError as exc:
            out["operators"][idname] = {"result": None, "error": str(exc)}
    out["blendgamer_modules_loaded"] = sorted(m for m in sys.modules if m.startswith("blendgamer.pygamer"))
    print("RESULT " + json.dumps(out))
''')


@pytest.fixture(scope="module")
def session(downloads, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("wrong-python")
    foreign = rewrite_zip(downloads.legacy, tmp / "blendgamer-foreign-py312.zip", lambda n, d: (
        re.sub(r"(/_core\.cpython-)3\d+", r"\g<1>312", n), d))
    (tmp / "config").mkdir()
    (tmp / "scripts").mkdir()
    script = tmp / "check.py"
    script.write_text(SCRIPT)
    proc = subprocess.run(
        [BLENDER, "-b", "--factory-startup", "--python-exit-code", "1", "-P", str(script), "--",
         str(foreign), json.dumps(OPERATORS)], capture_output=True, text=True, timeout=300,
        env=clean_env(BLENDER_USER_CONFIG=str(tmp / "config"),
                      BLENDER_USER_SCRIPTS=str(tmp / "scripts")))
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]   # no crash
    line = next(ln for ln in proc.stdout.splitlines() if ln.startswith("RESULT "))
    return json.loads(line[len("RESULT "):]), proc


def expected_message(result):
    return (f"runs Python {result['python'][0]}.{result['python'][1]}, but the bundled pygamer is "
            "built for Python 3.12")


def test_the_addon_registers_and_names_both_pythons(session):
    result, _ = session
    assert result["enabled"]
    assert result["python"] == [3, 11]       # Debian's Blender 3.4
    assert re.fullmatch(r"This Blender 3\.4\.\d+ runs Python 3\.11, but the bundled pygamer is "
                        r"built for Python 3\.12 \(which no Blender release runs\); it cannot load here\. "
                        r"Install the GAMer add-on zip built for Python 3\.11 "
                        r"\(blendgamer-\.\.\.-py311\.zip\)\.", result["error"]), result["error"]
    assert result["blendgamer_modules_loaded"] == []     # the foreign module is never imported


def test_the_info_panel_shows_the_message(session):
    result, _ = session
    labels = result["info_panel"]
    assert "pygamer: not available" in labels
    assert result["error"] in " ".join(labels)   # the wrapped lines, joined, are the whole message


@pytest.mark.parametrize("idname", sorted(OPERATORS))
def test_every_operator_fails_with_the_message(session, idname):
    result, proc = session
    outcome = result["operators"][idname]
    assert outcome["result"] is None, outcome
    assert expected_message(result) in outcome["error"], outcome
    assert "Traceback" not in proc.stderr and "ImportError" not in proc.stdout + proc.stderr
