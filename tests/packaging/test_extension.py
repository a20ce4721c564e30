"""The Blender 4.2+ extension: Blender's own validator (bl_pkg's blender_ext.py, what
`blender --command extension validate` runs) accepts it and rejects broken manifests; Blender's own
compatibility filter admits exactly the releases whose Python runs the wheel; and bpy 4.5 installs it
into a temporary user folder, refuses a variant whose bounds exclude it, enables it, runs Check
Topology and the protein workflow through the installed add-on with pygamer from the installed
wheel, then disables and removes it."""
import importlib.util
import json
import re
import subprocess
import tomllib
import zipfile

import pytest

from conftest import GRID_TOPOLOGY, SOURCE_DIR, VENV_DIR, clean_env, package_addon, \
    rewrite_zip, venv_tool

BPY = "bpy-4.5"
PDB = SOURCE_DIR / "docs" / "examples" / "data" / "2jho.pdb"
PROTEIN, BOX, SOLVENT = "23", "50", "1"   # the markers docs/workflow-protein.md documents


def blender_ext():
    """bl_pkg's extension command line, as the bpy 4.5 wheel ships it."""
    venv_tool(BPY, "python")
    (path,) = (VENV_DIR / BPY / "lib").glob("python3.*/site-packages/bpy/*/scripts/addons_core/"
                                          "bl_pkg/cli/blender_ext.py")
    return path


def validate(zip_path):
    return subprocess.run([venv_tool(BPY, "python"), blender_ext(), "validate", str(zip_path)],
                          capture_output=True, text=True, env=clean_env(), timeout=120)


def manifest_of(zip_path):
    with zipfile.ZipFile(zip_path) as zf:
        return tomllib.loads(zf.read("blender_manifest.toml").decode())


def with_manifest(src, dst, edit):
    return rewrite_zip(src, dst, lambda n, d: (n, edit(d.decode()).encode())
                       if n == "blender_manifest.toml" else (n, d))


def test_blenders_validator_accepts_the_extension(downloads):
    proc = validate(downloads.extension)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "Success" in proc.stdout


@pytest.mark.parametrize("edit, error", [
    (lambda t: re.sub(r'^id = .*\n', "", t, flags=re.M), r'missing "id"'),
    (lambda t: t.replace('blender_version_max = "5.1.0"', 'blender_version_max = "five"'),
     r'"blender_version_max" invalid'),
    (lambda t: re.sub(r"wheels = \[.*\]", 'wheels = ["./wheels/pygamer.zip"]', t),
     r'"wheels" invalid: wheel paths must end with ".whl"'),
    # The source manifest's first tagline was 75 characters long: this check found it.
    (lambda t: re.sub(r'^tagline = .*$', 'tagline = "' + "x" * 65 + '"', t, flags=re.M),
     r'"tagline" invalid: a value no longer than 64 characters expected'),
], ids=["no-id", "bad-max", "not-a-wheel", "long-tagline"])
def test_blenders_validator_rejects_a_broken_manifest(downloads, tmp_path, edit, error):
    bad = with_manifest(downloads.extension, tmp_path / "broken.zip", edit)
    proc = validate(bad)
    assert proc.returncode != 0
    assert re.search(error, proc.stdout + proc.stderr), proc.stdout + proc.stderr


def test_blenders_filter_admits_exactly_the_releases_with_the_wheels_python(downloads, wheel):
    """bl_pkg's repository_filter_skip (what the extensions UI and installer ask) over the
    manifest: 4.2.0 to 5.0.x in, 4.1 and 5.1 (Python 3.13) out; the bounds are those of the wheel's
    Python tag."""
    spec = importlib.util.spec_from_file_location("blender_ext", blender_ext())
    ext = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(ext)
    manifest = manifest_of(downloads.extension)
    assert (manifest["blender_version_min"], manifest["blender_version_max"]) == \
        package_addon.python_abi.extension_bounds(wheel.python) == ("4.2.0", "5.1.0")

    def admitted(version):
        skipped = []
        skip = ext.repository_filter_skip(
            manifest, filter_blender_version=version, filter_platform="linux-x64",
            filter_python_version=(0, 0, 0), skip_message_fn=skipped.append,
            error_fn=lambda e: pytest.fail(str(e)))
        return not skip, skipped
    for version in ((4, 2, 0), (4, 5, 3), (5, 0, 99)):
        assert admitted(version) == (True, [])
    for version, message in (((4, 1, 1), "doesn't meet the minimum"),
                             ((5, 1, 0), "must be less than the maximum version (5.1.0)")):
        ok, why = admitted(version)
        assert not ok and message in why[0], why


SESSION = r'''
import json, os, runpy, sys
import bpy
zip_path, refused_zip, tests_dir, out_dir = sys.argv[1:5]
sys.path.insert(0, tests_dir)
from grid_check import grid_report

result = {}
prefs = bpy.context.preferences
repo_index = [r.module for r in prefs.extensions.repos].index("user_default")
repo_dir = prefs.extensions.repos[repo_index].directory
addon_dir = os.path.join(repo_dir, "blendgamer")
module = "bl_ext.user_default.blendgamer"

# A variant whose blender_version_max excludes this Blender is refused before anything is
# unpacked (bl_pkg prints why, and the operator still returns FINISHED).
print("REFUSED-INSTALL-BEGIN", flush=True)
bpy.ops.extensions.package_install_files(filepath=refused_zip, repo="user_default",
                                         enable_on_install=True)
print("REFUSED-INSTALL-END", flush=True)
result["refused_installed"] = os.path.exists(addon_dir) or module in prefs.addons

result["install"] = sorted(bpy.ops.extensions.package_install_files(
    filepath=zip_path, repo="user_default", enable_on_install=True))
result["enabled"] = module in prefs.addons
package = sys.modules[module]
import pygamer
result["addon_file"] = package.__file__
result["pygamer_file"] = pygamer.__file__
result["loaded_pygamer_file"] = package._pygamer.load().__file__
result["user_extensions"] = bpy.utils.user_resource('EXTENSIONS')

result["check_topology"], result["report"] = grid_report()

# The README's main job, by the installed add-on's batch.py (a coarse grid: a CI-sized run).
batch = runpy.run_path(os.path.join(os.path.dirname(package.__file__), "batch.py"),
                       run_name="gamer_batch")
batch["main"](["protein-workflow", sys.argv[5], "--spacing", "3.0", "--smooth-iterations", "2",
               "--margin", "0.2", "--box-edge-length", "4.0", "--output", out_dir])

bpy.ops.preferences.addon_disable(module=module)
result["enabled_after_disable"] = module in prefs.addons
result["uninstall"] = sorted(bpy.ops.extensions.package_uninstall(repo_index=repo_index,
                                                                  pkg_id="blendgamer"))
result["folder_after_uninstall"] = os.path.exists(addon_dir)
print("RESULT " + json.dumps(result), flush=True)
sys.stderr.flush()
# bpy 4.5.18 can hang at exit: the destructor of its delayed-close GlobalState waits on a
# condition variable its own worker thread still waits on (gdb: GlobalState::~GlobalState in
# __run_exit_handlers). Everything is checked and printed; leave without the exit handlers.
os._exit(0)
'''


@pytest.fixture(scope="module")
def session(downloads, tmp_path_factory):
    """One bpy 4.5 process with a temporary user folder (BLENDER_USER_RESOURCES, which bpy 4.5
    honours for config, scripts and extensions) and PYTHONPATH unset."""
    python = venv_tool(BPY, "python")
    tmp = tmp_path_factory.mktemp("bpy45")
    refused = with_manifest(downloads.extension, tmp / "refused-extension.zip",
                            lambda t: t.replace('"5.1.0"', '"4.5.0"'))
    script = tmp / "session.py"
    script.write_text(SESSION)
    out = tmp / "protein-output"
    proc = subprocess.run(
        [python, str(script), str(downloads.extension), str(refused),
         str(SOURCE_DIR / "tests" / "packaging"), str(out), str(PDB)],
        capture_output=True, text=True, timeout=900,
        env=clean_env(BLENDER_USER_RESOURCES=str(tmp / "user")), cwd=tmp)
    assert proc.returncode == 0, proc.stdout[-4000:] + proc.stderr[-4000:]
    line = next(ln for ln in proc.stdout.splitlines() if ln.startswith("RESULT "))
    refusal = proc.stdout.split("REFUSED-INSTALL-BEGIN", 1)[1].split("REFUSED-INSTALL-END", 1)[0]
    return dict(json.loads(line[len("RESULT "):]), refusal=refusal), out, tmp / "user"


def test_bpy45_refuses_a_variant_whose_bounds_exclude_it(session):
    result, _, _ = session
    assert not result["refused_installed"]
    assert re.search(r"blendgamer: This Blender version \(4\.5\.\d+\) must be less than the "
                     r"maximum version \(4\.5\.0\)", result["refusal"]), result["refusal"]


def test_bpy45_installs_and_enables_it_with_pygamer_from_the_wheel(session, wheel):
    result, _, user = session
    extensions = user / "extensions"
    assert result["user_extensions"] == str(extensions)
    assert result["install"] == ["FINISHED"] and result["enabled"]
    assert result["addon_file"] == str(extensions / "user_default" / "blendgamer" / "__init__.py")
    site = extensions / ".local" / "lib" / f"python{wheel.python[0]}.{wheel.python[1]}" / \
        "site-packages"
    assert result["pygamer_file"] == result["loaded_pygamer_file"] == \
        str(site / "pygamer" / "__init__.py")


def test_check_topology_in_the_installed_extension(session):
    result, _, _ = session
    assert result["check_topology"] == ["FINISHED"]
    assert result["report"] == GRID_TOPOLOGY


def test_protein_workflow_in_the_installed_extension(session):
    _, out, _ = session
    summary = json.loads((out / "summary.json").read_text())
    tets = summary["tets"]
    assert tets["cells"] > 1000 and tets["vertices"] > 100
    assert set(tets["face_markers"]) == {PROTEIN, BOX}
    assert tets["face_markers"][PROTEIN] == summary["surface"]["faces"]
    assert tets["face_markers"][BOX] == summary["box"]["faces"]
    assert set(tets["cell_markers"]) == {SOLVENT}
    assert 0 < tets["volume"] < summary["box"]["volume"]
    for name in ("2jho.xdmf", "2jho.h5", "2jho.vtu", "2jho.msh", "2jho.blend"):
        assert (out / name).is_file(), name


def test_disable_and_remove(session):
    result, _, user = session
    assert not result["enabled_after_disable"]
    assert result["uninstall"] == ["FINISHED"]
    assert not result["folder_after_uninstall"]
    assert not (user / "extensions" / "user_default" / "blendgamer").exists()
