"""package_addon.py: the legacy add-on zip and the extension made from the repaired pygamer wheel,
their checks (each shown to fail on a broken variant), and the legacy zip installed into Debian's
Blender 3.4 with a temporary user config.

Self-containment is tested in test_self_contained.py, the extension in Blender 4.5 in
test_extension.py."""
import json
import pathlib
import re
import shutil
import subprocess
import sys
import textwrap
import zipfile

import pytest

from conftest import BUILD_DIR, GRID_TOPOLOGY, SCRIPT, clean_env, package_addon, rewrite_zip, run_package

BLENDER = shutil.which("blender")


def wheel_members(wheel, *tops):
    with zipfile.ZipFile(wheel.path) as zf:
        return {n: zf.read(n) for n in zf.namelist()
                if n.split("/")[0] in tops and not n.endswith("/")}


def test_legacy_zip_is_the_addon_plus_the_wheels_module(downloads, wheel):
    py = f"{wheel.python[0]}{wheel.python[1]}"
    assert downloads.legacy.name == f"blendgamer-{wheel.version}-linux-x86_64-py{py}.zip"
    module = wheel_members(wheel, "pygamer", "pygamer.libs")
    assert any(n.startswith("pygamer.libs/libtet") for n in module), "TetGen is not in the wheel"
    with zipfile.ZipFile(downloads.legacy) as zf:
        names = set(zf.namelist())
        for n in package_addon.ADDON_FILES:
            assert f"blendgamer/{n}" in names
        # The wheel's pygamer/ and pygamer.libs/, byte for byte, under blendgamer/.
        for n, data in module.items():
            assert zf.read(f"blendgamer/{n}") == data, n
        bl = package_addon._bl_info_version(zf.read("blendgamer/__init__.py").decode(), "init")
    assert "blendgamer/blender_manifest.toml" not in names
    assert not [n for n in names if ".dist-info/" in n or "__pycache__" in n]
    assert all(n.startswith("blendgamer/") for n in names)
    assert bl == package_addon.release_triple(wheel.version)
    listed = [ln.strip() for ln in downloads.stdout.split(f"wrote {downloads.extension}")[0]
              .splitlines() if ln.startswith("  ")]
    assert listed == sorted(names)


def test_extension_zip_is_the_addon_the_manifest_and_the_wheel(downloads, wheel):
    py = f"{wheel.python[0]}{wheel.python[1]}"
    assert downloads.extension.name == f"blendgamer-{wheel.version}-linux-x64-py{py}-extension.zip"
    with zipfile.ZipFile(downloads.extension) as zf:
        names = set(zf.namelist())
        for n in package_addon.ADDON_FILES:
            assert n in names
        with open(wheel.path, "rb") as f:
            assert zf.read(f"wheels/{wheel.name}") == f.read()
        manifest = zf.read("blender_manifest.toml").decode()
    assert not [n for n in names if n.startswith("pygamer") or "__pycache__" in n]
    assert f'wheels = ["./wheels/{wheel.name}"]' in manifest
    assert 'platforms = ["linux-x64"]' in manifest


def _manifest_version(name, data, version):
    if name.endswith("blender_manifest.toml"):
        data = re.sub(rb'^version = "[^"]+"', version.encode(), data, flags=re.M)
    return name, data


def test_check_extension_zip_rejects_a_version_mismatch(downloads, wheel, tmp_path):
    bad = rewrite_zip(downloads.extension, tmp_path / "bad.zip",
                      lambda n, d: _manifest_version(n, d, 'version = "9.9.9"'))
    with pytest.raises(package_addon.PackageError, match=r"version mismatch: .*'9\.9\.9'"):
        package_addon.check_extension_zip(str(bad), wheel)


def test_check_extension_zip_rejects_bounds_that_do_not_fit_the_wheel(downloads, wheel, tmp_path):
    bad = rewrite_zip(downloads.extension, tmp_path / "bad.zip", lambda n, d: (
        n, d.replace(b'blender_version_max = "5.1.0"', b'blender_version_max = "5.2.0"')))
    with pytest.raises(package_addon.PackageError, match=r"admits Blender 4\.2\.0 to 5\.2\.0"):
        package_addon.check_extension_zip(str(bad), wheel)


def test_check_extension_zip_rejects_a_missing_wheel(downloads, wheel, tmp_path):
    bad = rewrite_zip(downloads.extension, tmp_path / "bad.zip",
                      lambda n, d: None if n.startswith("wheels/") else (n, d))
    with pytest.raises(package_addon.PackageError, match=r"lists \./wheels/pygamer-.*which it lacks"):
        package_addon.check_extension_zip(str(bad), wheel)


def test_check_legacy_zip_rejects_a_missing_module_or_a_manifest(downloads, wheel, tmp_path):
    bad = rewrite_zip(downloads.legacy, tmp_path / "nomodule.zip",
                      lambda n, d: None if "/_core" in n else (n, d))
    with pytest.raises(package_addon.PackageError, match=r"lacks blendgamer/pygamer/_core\*\.so"):
        package_addon.check_legacy_zip(str(bad), wheel.version)
    with_manifest = shutil.copy(downloads.legacy, tmp_path / "manifest.zip")
    with zipfile.ZipFile(with_manifest, "a") as zf:
        zf.write(pathlib.Path(package_addon.ROOT) / "blendgamer" / "blender_manifest.toml",
                 "blendgamer/blender_manifest.toml")
    with pytest.raises(package_addon.PackageError, match=r"carries blender_manifest\.toml"):
        package_addon.check_legacy_zip(str(with_manifest), wheel.version)


def test_check_legacy_zip_rejects_a_module_that_cannot_find_its_libraries(downloads, wheel,
                                                                           tmp_path):
    def strip_runpath(name, data):
        if "/_core" in name:
            data = data.replace(b"$ORIGIN/../pygamer.libs", b"/nowhere/pygamer.libsXXX")
        return name, data
    bad = rewrite_zip(downloads.legacy, tmp_path / "norunpath.zip", strip_runpath)
    with pytest.raises(package_addon.PackageError, match=r"not \$ORIGIN/\.\./pygamer\.libs"):
        package_addon.check_legacy_zip(str(bad), wheel.version)


def test_read_wheel_takes_only_a_repaired_wheel(wheel, tmp_path):
    assert wheel.python == (sys.version_info.major, sys.version_info.minor)
    assert wheel.arch == "x86_64" and wheel.platform.startswith("manylinux_")
    unrepaired = shutil.copy(wheel.path, tmp_path / wheel.name.replace(wheel.platform,
                                                                       "linux_x86_64"))
    with pytest.raises(package_addon.PackageError, match="not a repaired pygamer wheel"):
        package_addon.read_wheel(unrepaired)
    mislabelled = shutil.copy(wheel.path, tmp_path / wheel.name.replace("cp311-cp311",
                                                                        "cp312-cp312"))
    with pytest.raises(package_addon.PackageError, match=r"should hold one pygamer/_core\.cpython-312"):
        package_addon.read_wheel(mislabelled)


def test_release_triple():
    assert package_addon.release_triple("0.1.0+3.gabc1234") == (0, 1, 0)
    with pytest.raises(package_addon.PackageError, match="MAJOR.MINOR.PATCH"):
        package_addon.release_triple("g1234")


def test_manifest_source_must_leave_the_derived_keys_to_the_packager(wheel):
    with open(f"{package_addon.ROOT}/blendgamer/blender_manifest.toml") as f:
        template = f.read()
    assert "[permissions]" in package_addon.manifest_for(wheel, template)
    with pytest.raises(package_addon.PackageError, match=r"sets \['blender_version_max'\]"):
        package_addon.manifest_for(wheel, 'blender_version_max = "9.0.0"\n' + template)


def test_missing_wheel_is_a_clear_error(tmp_path):
    proc = run_package("--build-dir", tmp_path / "nowhere", "--output-dir", tmp_path)
    assert proc.returncode == 1
    assert "expected exactly one pygamer-*.whl in" in proc.stderr
    assert "--target wheel" in proc.stderr


BLENDER_CHECK = textwrap.dedent(r'''
    import json, os, sys, bpy
    sys.path.insert(0, sys.argv[sys.argv.index("--") + 1])
    from grid_check import grid_report
    out = {"enabled": "blendgamer" in bpy.context.preferences.addons}
    import blendgamer
    out["addon_file"] = blendgamer.__file__
    out["pygamer_file"] = blendgamer._pygamer.load().__file__
    out["pygamer_version"] = blendgamer._pygamer.load().__version__
    out["result"], out["report"] = grid_report()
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
def test_install_enable_check_topology_disable_remove(downloads, wheel, tmp_path):
    """The legacy zip in Debian's Blender 3.4, through package_addon.py --install, then used from
    a fresh Blender with that user config (PYTHONPATH unset: only the bundled module is there)."""
    config, scripts = tmp_path / "config", tmp_path / "scripts"
    config.mkdir()
    scripts.mkdir()
    env = clean_env(BLENDER_USER_CONFIG=str(config), BLENDER_USER_SCRIPTS=str(scripts))
    # 1. package_addon.py --install: Blender's own installation, into the temporary user dirs.
    proc = subprocess.run([sys.executable, SCRIPT, "--build-dir", BUILD_DIR, "--output-dir",
                           str(tmp_path / "dist"), "--install", "--blender", BLENDER],
                          capture_output=True, text=True, env=env)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    addon_dir = scripts / "addons" / "blendgamer"
    assert (addon_dir / "__init__.py").is_file()
    assert (config / "userpref.blend").is_file()
    # 2. A fresh Blender with that config: enabled, uses the bundled module, runs the operator.
    check = tmp_path / "check.py"
    check.write_text(BLENDER_CHECK)
    proc = subprocess.run([BLENDER, "-b", "--python-exit-code", "1", "-P", str(check), "--",
                           str(pathlib.Path(__file__).parent)],
                          capture_output=True, text=True, env=env, timeout=300)
    assert proc.returncode == 0, proc.stdout[-3000:] + proc.stderr[-3000:]
    line = next(ln for ln in proc.stdout.splitlines() if ln.startswith("RESULT "))
    out = json.loads(line[len("RESULT "):])
    assert out["enabled"]
    assert out["addon_file"] == str(addon_dir / "__init__.py")
    assert out["pygamer_file"] == str(addon_dir / "pygamer" / "__init__.py")
    assert out["pygamer_version"] == wheel.version
    assert out["result"] == ["FINISHED"]
    assert out["report"] == GRID_TOPOLOGY
    assert not out["enabled_after_disable"]
    assert not out["folder_exists_after_remove"]
    assert not addon_dir.exists()

