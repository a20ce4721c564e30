"""package_addon.py: the add-on zip, its checks, installation into a headless Blender with a
temporary user config, and self-containment (bundled shared libraries found through $ORIGIN).

Run with /usr/bin/python3 (ctest sets GAMER_SOURCE_DIR and GAMER_BUILD_DIR)."""
import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys
import textwrap
import zipfile

import pytest

SOURCE_DIR = os.environ.get("GAMER_SOURCE_DIR") or os.path.dirname(
    os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD_DIR = os.environ.get("GAMER_BUILD_DIR") or os.path.join(SOURCE_DIR, "build")
SCRIPT = os.path.join(SOURCE_DIR, "package_addon.py")
BLENDER = shutil.which("blender")

_spec = importlib.util.spec_from_file_location("package_addon", SCRIPT)
package_addon = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(package_addon)


def clean_env(**extra):
    """The environment without anything that could find our build instead of the zip."""
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONPATH", "LD_LIBRARY_PATH", "BLENDER_USER_CONFIG",
                        "BLENDER_USER_SCRIPTS")}
    env.update(extra)
    return env


def run_package(*args, env=None):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True,
                          env=env or clean_env())


def ldd_map(path, env=None):
    out = subprocess.run(["ldd", path], capture_output=True, text=True, check=True,
                         env=env or clean_env()).stdout
    return {m.group(1): m.group(2) for m in re.finditer(r"(\S+)\s+=>\s+(not found|\S+)", out)}


@pytest.fixture(scope="module")
def built_zip(tmp_path_factory):
    if not os.path.isdir(os.path.join(BUILD_DIR, "python", "pygamer")):
        pytest.skip(f"no pygamer build in {BUILD_DIR}")
    out = tmp_path_factory.mktemp("dist")
    proc = run_package("--build-dir", BUILD_DIR, "--output-dir", str(out))
    assert proc.returncode == 0, proc.stderr
    zips = list(out.glob("*.zip"))
    assert len(zips) == 1
    return zips[0], proc.stdout


def pygamer_version():
    env = clean_env(PYTHONPATH=os.path.join(BUILD_DIR, "python"))
    return subprocess.run([sys.executable, "-c", "import pygamer; print(pygamer.__version__)"],
                          capture_output=True, text=True, check=True, env=env).stdout.strip()


def test_zip_name_and_contents(built_zip):
    path, stdout = built_zip
    version = pygamer_version()
    py = f"{sys.version_info.major}{sys.version_info.minor}"
    assert path.name == f"blendgamer-{version}-linux-x86_64-py{py}.zip"
    with zipfile.ZipFile(path) as zf:
        names = set(zf.namelist())
        bl = package_addon._bl_info_version(zf.read("blendgamer/__init__.py").decode(), "init")
    for n in ("blendgamer/__init__.py", "blendgamer/blender_manifest.toml",
              "blendgamer/mesh_io.py", "blendgamer/topology_ops.py", "blendgamer/panels.py",
              "blendgamer/properties.py", "blendgamer/_pygamer.py",
              "blendgamer/pygamer/__init__.py"):
        assert n in names
    assert any(re.fullmatch(r"blendgamer/pygamer/_core\.cpython-311-.*\.so", n) for n in names)
    assert all(n.startswith("blendgamer/") and "__pycache__" not in n for n in names)
    assert ".".join(map(str, bl)) == re.match(r"\d+\.\d+\.\d+", version).group(0)
    # The listing printed is the zip's content.
    assert sorted(names) == [ln.strip() for ln in stdout.splitlines() if ln.startswith("  ")]


def test_check_zip_rejects_a_version_mismatch(built_zip, tmp_path):
    path, _ = built_zip
    bad = tmp_path / "bad.zip"
    with zipfile.ZipFile(path) as src, zipfile.ZipFile(bad, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "blendgamer/blender_manifest.toml":
                data = re.sub(rb'^version = "[^"]+"', b'version = "9.9.9"', data, flags=re.M)
            dst.writestr(item, data)
    with pytest.raises(package_addon.PackageError, match=r"version mismatch: .*'9\.9\.9'"):
        package_addon.check_zip(str(bad), pygamer_version(), [])


def test_check_zip_rejects_a_missing_module(built_zip, tmp_path):
    path, _ = built_zip
    bad = tmp_path / "nomodule.zip"
    with zipfile.ZipFile(path) as src, zipfile.ZipFile(bad, "w") as dst:
        for item in src.infolist():
            if "/_core" not in item.filename:
                dst.writestr(item, src.read(item))
    with pytest.raises(package_addon.PackageError, match=r"lacks blendgamer/pygamer/_core\*\.so"):
        package_addon.check_zip(str(bad), pygamer_version(), [])


def test_platform_tags_and_release_triple():
    assert package_addon.platform_tags("/x/_core.cpython-311-x86_64-linux-gnu.so") == \
        ("linux-x86_64", "311")
    assert package_addon.platform_tags("_core.cpython-310-aarch64-linux-gnu.so") == \
        ("linux-aarch64", "310")
    with pytest.raises(package_addon.PackageError, match="cannot read the Python version"):
        package_addon.platform_tags("_core.so")
    assert package_addon.release_triple("0.1.0+3.gabc1234") == (0, 1, 0)
    with pytest.raises(package_addon.PackageError, match="MAJOR.MINOR.PATCH"):
        package_addon.release_triple("g1234")


def test_missing_build_is_a_clear_error(tmp_path):
    proc = run_package("--build-dir", str(tmp_path / "nowhere"), "--output-dir", str(tmp_path))
    assert proc.returncode == 1
    assert "python/pygamer does not exist: build pygamer first" in proc.stderr


def test_bundled_libraries_resolve_inside_the_extracted_zip(built_zip, tmp_path):
    """Every library the built module needs beyond the base system and Blender is in the zip,
    and the extracted module finds it there (LD_LIBRARY_PATH unset)."""
    path, _ = built_zip
    with zipfile.ZipFile(path) as zf:
        zf.extractall(tmp_path)
    mod_dir = tmp_path / "blendgamer" / "pygamer"
    core = next(mod_dir.glob("_core*.so"))
    build_core = next((p for p in os.scandir(os.path.join(BUILD_DIR, "python", "pygamer"))
                       if p.name.startswith("_core")), None)
    bundled = {s for s, _ in package_addon.libraries_to_bundle(build_core.path, "blender")}
    resolved = ldd_map(str(core))
    assert "not found" not in resolved.values()
    for soname in bundled:
        assert os.path.dirname(resolved[soname]) == str(mod_dir), (soname, resolved[soname])
    if "libtet.so.1.5" in ldd_map(build_core.path):
        assert "libtet.so.1.5" in bundled


@pytest.mark.skipif(shutil.which("g++") is None or not os.path.exists("/usr/include/tetgen.h"),
                    reason="needs g++ and libtet1.5-dev")
def test_libtet_travels_in_the_zip_and_is_found_through_origin(tmp_path):
    """A stand-in module that links libtet (as the tetrahedralization bindings will): the zip
    carries libtet.so.1.5 and the extracted module resolves it from the add-on folder, not
    /usr/lib."""
    pkg = tmp_path / "build" / "python" / "pygamer"
    pkg.mkdir(parents=True)
    (pkg / "__init__.py").write_text('__version__ = "0.1.0+test"\n')
    src = tmp_path / "stub.cpp"
    src.write_text(textwrap.dedent("""
        #include <tetgen.h>
        extern "C" int gamer_stub() { tetgenio io; return io.numberofpoints; }
    """))
    subprocess.run(["g++", "-shared", "-fPIC", "-o", str(pkg / "_core.cpython-311-x86_64-linux-gnu.so"),
                    str(src), "-Wl,--no-as-needed", "-ltet", "-Wl,-rpath,$ORIGIN",
                    "-Wl,--enable-new-dtags"], check=True)
    out = tmp_path / "dist"
    proc = run_package("--build-dir", str(tmp_path / "build"), "--output-dir", str(out))
    assert proc.returncode == 0, proc.stderr
    assert "libtet.so.1.5 (from /" in proc.stdout
    zpath = out / "blendgamer-0.1.0+test-linux-x86_64-py311.zip"
    with zipfile.ZipFile(zpath) as zf:
        assert "blendgamer/pygamer/libtet.so.1.5" in zf.namelist()
        zf.extractall(tmp_path / "x")
    mod_dir = tmp_path / "x" / "blendgamer" / "pygamer"
    resolved = ldd_map(str(mod_dir / "_core.cpython-311-x86_64-linux-gnu.so"))
    assert resolved["libtet.so.1.5"] == str(mod_dir / "libtet.so.1.5")
    assert not resolved["libtet.so.1.5"].startswith("/usr/lib")


BLENDER_CHECK = textwrap.dedent(r'''
    import json, os, sys, bpy, addon_utils
    out = {"enabled": "blendgamer" in bpy.context.preferences.addons}
    import blendgamer
    out["addon_file"] = blendgamer.__file__
    out["pygamer_file"] = blendgamer._pygamer.load().__file__
    out["pygamer_version"] = blendgamer._pygamer.load().__version__
    # An open 3x3 grid of quads: 16 vertices, 18 triangles after triangulation, 12 boundary edges.
    bpy.ops.wm.read_homefile(use_empty=True)
    verts = [(x, y, 0.0) for y in range(4) for x in range(4)]
    quads = [(y * 4 + x, y * 4 + x + 1, y * 4 + x + 5, y * 4 + x + 4)
             for y in range(3) for x in range(3)]
    me = bpy.data.meshes.new("grid"); me.from_pydata(verts, [], quads)
    obj = bpy.data.objects.new("grid", me)
    bpy.context.scene.collection.objects.link(obj)
    bpy.context.view_layer.objects.active = obj
    out["result"] = list(bpy.ops.gamer.check_topology())
    r = obj.gamer.topology
    out["report"] = {k: getattr(r, k) for k in ("n_vertices", "n_faces", "n_triangulated",
        "boundary_edges", "components", "euler_characteristic", "closed", "manifold")}
    bpy.ops.preferences.addon_disable(module="blendgamer")
    out["enabled_after_disable"] = "blendgamer" in bpy.context.preferences.addons
    folder = os.path.dirname(blendgamer.__file__)
    try:
        bpy.ops.preferences.addon_remove(module="blendgamer")
    except RuntimeError as exc:
        # Blender 3.4's operator removes the folder, then calls context.area.tag_redraw(),
        # which fails without a window (-b). Anything else is a real failure.
        if "tag_redraw" not in str(exc):
            raise
    out["folder_exists_after_remove"] = os.path.exists(folder)
    print("RESULT " + json.dumps(out))
''')


@pytest.mark.skipif(BLENDER is None, reason="blender not installed")
def test_install_enable_check_topology_disable_remove(built_zip, tmp_path):
    path, _ = built_zip
    config, scripts = tmp_path / "config", tmp_path / "scripts"
    config.mkdir()
    scripts.mkdir()
    env = clean_env(BLENDER_USER_CONFIG=str(config), BLENDER_USER_SCRIPTS=str(scripts))
    # 1. package_addon.py --install: Blender's own installation, into the temporary user dirs.
    proc = subprocess.run([sys.executable, SCRIPT, "--build-dir", BUILD_DIR, "--output-dir",
                           str(path.parent), "--install", "--blender", BLENDER],
                          capture_output=True, text=True, env=env)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    addon_dir = scripts / "addons" / "blendgamer"
    assert (addon_dir / "__init__.py").is_file()
    assert (config / "userpref.blend").is_file()
    # 2. A fresh Blender with that config: enabled, uses the bundled module, runs the operator.
    check = tmp_path / "check.py"
    check.write_text(BLENDER_CHECK)
    proc = subprocess.run([BLENDER, "-b", "--python-exit-code", "1", "-P", str(check)],
                          capture_output=True, text=True, env=env, timeout=300)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    line = next(ln for ln in proc.stdout.splitlines() if ln.startswith("RESULT "))
    out = json.loads(line[len("RESULT "):])
    assert out["enabled"]
    assert out["addon_file"] == str(addon_dir / "__init__.py")
    assert out["pygamer_file"] == str(addon_dir / "pygamer" / "__init__.py")
    assert out["pygamer_version"] == pygamer_version()
    assert out["result"] == ["FINISHED"]
    assert out["report"] == {"n_vertices": 16, "n_faces": 18, "n_triangulated": 9,
                             "boundary_edges": 12, "components": 1, "euler_characteristic": 1,
                             "closed": False, "manifold": True}
    assert not out["enabled_after_disable"]
    assert not out["folder_exists_after_remove"]
    assert not addon_dir.exists()
