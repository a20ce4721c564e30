#!/usr/bin/env python3
"""Builds the BlendGAMer downloads from the repaired pygamer wheel (and optionally installs the
legacy zip into Blender).

    /usr/bin/python3 package_addon.py [--build-dir build] [--wheel PYGAMER.whl] [--output-dir dist]
                                      [--install [--blender PATH]]

Both downloads carry the same compiled module: the pygamer wheel that auditwheel repaired
(`cmake --build build --target wheel` writes it to BUILD/wheel/), with every shared library
outside the manylinux policy (TetGen, HDF5 and what it needs, libgomp) grafted into
pygamer.libs/ and found through the module's RUNPATH $ORIGIN/../pygamer.libs. auditwheel is the
one bundling mechanism; this script only unpacks or copies its result.

1. The legacy add-on zip, for Blender 3.4 to 4.1: OUTPUT/blendgamer-<version>-<platform>-py<XY>.zip
   with blendgamer/ (the add-on sources, without the extension manifest) and the wheel's pygamer/
   and pygamer.libs/ unpacked into it. The add-on imports that bundled copy first
   (blendgamer/_pygamer.py), and refuses it with a message naming both Pythons in a Blender whose
   Python is not <XY>.
2. The extension, for Blender 4.2 and later: OUTPUT/blendgamer-<version>-<os>-<arch>-py<XY>-extension.zip
   with the add-on sources at its root, the wheel in wheels/, and a blender_manifest.toml made from
   blendgamer/blender_manifest.toml plus `platforms`, `wheels` and the `blender_version_min` /
   `blender_version_max` of the Blender releases that run the wheel's Python
   (blendgamer/python_abi.py), so that Blender refuses it where the module cannot load.
3. Checks both: required files present, bl_info["version"] == the manifest version == the
   MAJOR.MINOR.PATCH of the wheel's version, the module's RUNPATH reaches pygamer.libs/.
4. With --install, installs and enables the legacy zip through Blender's own add-on installation
   (bpy.ops.preferences.addon_install + addon_enable, then the preferences are saved) in a
   `blender -b` run. BLENDER_USER_CONFIG / BLENDER_USER_SCRIPTS choose where it goes.

Standard library only. Exit status 0 on success, 1 with a message on stderr otherwise.
"""
import argparse
import ast
import glob
import importlib.util
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import tomllib
import zipfile
from collections import namedtuple

ROOT = os.path.dirname(os.path.abspath(__file__))
ADDON = "blendgamer"
MANIFEST = "blender_manifest.toml"
# The add-on's own files that every download must carry (relative to the add-on folder).
ADDON_FILES = ("__init__.py", "mesh_io.py", "_pygamer.py", "python_abi.py", "properties.py",
               "panels.py", "topology_ops.py", "info.py", "batch.py")
SKIP_NAMES = ("__pycache__", ".gitignore", MANIFEST)
# The manifest keys this script writes; the source manifest must not set them.
GENERATED_KEYS = ("blender_version_min", "blender_version_max", "platforms", "wheels")
# Wheel machine -> Blender's platform name (manifest `platforms`).
BLENDER_ARCH = {"x86_64": "x64", "aarch64": "arm64"}

Wheel = namedtuple("Wheel", "path name version python platform arch")


class PackageError(RuntimeError):
    """Packaging failed; the message says what and where."""


def _load(folder, name):
    """FOLDER/NAME.py loaded by path: neither the add-on nor tools/ is a package here. Both modules
    are standard library only (python_abi.py has no bpy in it)."""
    spec = importlib.util.spec_from_file_location(name, os.path.join(ROOT, folder, name + ".py"))
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


python_abi = _load(ADDON, "python_abi")
cli_exit = _load("tools", "cli_exit")


def find_wheel(build_dir, wheel=None):
    """The wheel given, or the one pygamer-*.whl in BUILD/wheel."""
    if wheel:
        if not os.path.isfile(wheel):
            raise PackageError(f"{wheel} does not exist")
        return os.path.abspath(wheel)
    folder = os.path.join(build_dir, "wheel")
    found = sorted(glob.glob(os.path.join(folder, "pygamer-*.whl")))
    if len(found) != 1:
        raise PackageError(f"expected exactly one pygamer-*.whl in {folder}, found "
                           f"{[os.path.basename(f) for f in found] or 'none'}: build the wheel "
                           f"first (cmake --build {build_dir} --target wheel) or pass --wheel")
    return found[0]


def read_wheel(path):
    """Version, Python and platform of a repaired wheel, from its name (checked against the
    compiled module inside)."""
    name = os.path.basename(path)
    m = re.fullmatch(r"pygamer-([^-]+)-cp(\d)(\d+)-cp\d+-((?:many|musl)linux_\d+_\d+_(\w+?))"
                     r"(?:\.[^-]+)?\.whl", name)
    if not m:
        raise PackageError(f"'{name}' is not a repaired pygamer wheel (expected "
                           "pygamer-VERSION-cpXY-cpXY-manylinux_A_B_ARCH.whl, as auditwheel "
                           "repair writes it)")
    version, major, minor, platform, arch = m.groups()
    if arch not in BLENDER_ARCH:
        raise PackageError(f"{name}: no Blender platform for machine '{arch}'")
    python = (int(major), int(minor))
    with zipfile.ZipFile(path) as zf:
        cores = [n for n in zf.namelist() if re.fullmatch(r"pygamer/_core\.[^/]*\.so", n)]
    if len(cores) != 1 or python_abi.module_python(os.path.basename(cores[0])) != python:
        raise PackageError(f"{name} should hold one pygamer/_core.cpython-{major}{minor}-*.so, "
                           f"found {cores or 'none'}")
    return Wheel(path, name, version, python, platform, arch)


def release_triple(version):
    m = re.match(r"(\d+)\.(\d+)\.(\d+)", version)
    if not m:
        raise PackageError(f"library version '{version}' does not start with MAJOR.MINOR.PATCH")
    return tuple(int(x) for x in m.groups())


def _bl_info_version(source, where):
    tree = ast.parse(source, where)
    for node in tree.body:
        if (isinstance(node, ast.Assign) and len(node.targets) == 1
                and getattr(node.targets[0], "id", None) == "bl_info"):
            return tuple(ast.literal_eval(node.value)["version"])
    raise PackageError(f"{where} has no bl_info assignment")


def check_versions(bl_info_source, manifest_text, version):
    """bl_info["version"], the manifest version and the library's MAJOR.MINOR.PATCH agree."""
    bl = _bl_info_version(bl_info_source, f"{ADDON}/__init__.py")
    manifest = tomllib.loads(manifest_text)["version"]
    lib = release_triple(version)
    if not (tuple(bl) == lib and manifest == ".".join(map(str, lib))):
        raise PackageError(f"version mismatch: bl_info {tuple(bl)}, {MANIFEST} '{manifest}', "
                           f"library {version}; make them agree")


def extension_bounds(wheel):
    """(blender_version_min, blender_version_max or None) for the wheel's Python."""
    try:
        return python_abi.extension_bounds(wheel.python)
    except ValueError as exc:
        raise PackageError(f"{wheel.name}: {exc}") from None


def manifest_for(wheel, template):
    """The extension's manifest: the source manifest with the generated keys placed before its
    first table (TOML puts top-level keys there)."""
    given = [k for k in GENERATED_KEYS if k in tomllib.loads(template)]
    if given:
        raise PackageError(f"{ADDON}/{MANIFEST} sets {given}; package_addon.py derives them "
                           "from the wheel, remove them")
    low, high = extension_bounds(wheel)
    lines = [f"# Written by package_addon.py from {wheel.name}: the Blender releases that run "
             f"Python {python_abi.dotted(wheel.python)}",
             f'blender_version_min = "{low}"']
    if high:
        lines.append(f'blender_version_max = "{high}"   # exclusive')
    lines += [f'platforms = ["linux-{BLENDER_ARCH[wheel.arch]}"]',
              f'wheels = ["./wheels/{wheel.name}"]', ""]
    head, sep, tables = template.partition("\n[")
    return head.rstrip("\n") + "\n\n" + "\n".join(lines) + sep + tables


def copy_addon_sources(dst):
    src = os.path.join(ROOT, ADDON)
    shutil.copytree(src, dst, ignore=lambda d, names: [n for n in names if n in SKIP_NAMES
                                                       or n.endswith(".pyc")])


def unpack_module(wheel, dst):
    """The wheel's pygamer/ and pygamer.libs/ into dst (dist-info stays out: it is no add-on's)."""
    with zipfile.ZipFile(wheel.path) as zf:
        for item in zf.infolist():
            if item.filename.split("/")[0] in ("pygamer", "pygamer.libs"):
                zf.extract(item, dst)
                if not item.is_dir():   # zipfile drops the mode bits; the loader wants +x libs
                    os.chmod(os.path.join(dst, item.filename), (item.external_attr >> 16) or 0o644)


def write_zip(stage_dir, zip_path):
    os.makedirs(os.path.dirname(zip_path) or ".", exist_ok=True)
    tmp = zip_path + ".part"
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zf:
        for dirpath, dirnames, filenames in os.walk(stage_dir):
            dirnames.sort()
            for name in sorted(filenames):
                full = os.path.join(dirpath, name)
                zf.write(full, os.path.relpath(full, stage_dir))
    os.replace(tmp, zip_path)


def build_legacy(wheel, out_dir):
    zip_path = os.path.join(out_dir, f"{ADDON}-{wheel.version}-linux-{wheel.arch}-"
                                     f"py{wheel.python[0]}{wheel.python[1]}.zip")
    with tempfile.TemporaryDirectory(prefix="blendgamer-legacy-") as tmp:
        addon = os.path.join(tmp, ADDON)
        copy_addon_sources(addon)
        unpack_module(wheel, addon)
        write_zip(tmp, zip_path)
    return zip_path


def build_extension(wheel, out_dir):
    zip_path = os.path.join(out_dir, f"{ADDON}-{wheel.version}-linux-{BLENDER_ARCH[wheel.arch]}-"
                                     f"py{wheel.python[0]}{wheel.python[1]}-extension.zip")
    with open(os.path.join(ROOT, ADDON, MANIFEST), encoding="utf-8") as f:
        manifest = manifest_for(wheel, f.read())
    with tempfile.TemporaryDirectory(prefix="blendgamer-extension-") as tmp:
        copy_addon_sources(os.path.join(tmp, "src"))
        with open(os.path.join(tmp, "src", MANIFEST), "w", encoding="utf-8") as f:
            f.write(manifest)
        os.makedirs(os.path.join(tmp, "src", "wheels"))
        shutil.copy2(wheel.path, os.path.join(tmp, "src", "wheels", wheel.name))
        write_zip(os.path.join(tmp, "src"), zip_path)
    return zip_path


def _runpath(elf_bytes):
    """DT_RUNPATH / DT_RPATH strings of a 64-bit little-endian ELF (empty list if none)."""
    if elf_bytes[:4] != b"\x7fELF" or elf_bytes[4] != 2 or elf_bytes[5] != 1:
        return []
    shoff, = struct.unpack_from("<Q", elf_bytes, 0x28)
    shentsize, shnum = struct.unpack_from("<HH", elf_bytes, 0x3A)
    sections = [struct.unpack_from("<IIQQQQIIQQ", elf_bytes, shoff + i * shentsize)
                for i in range(shnum)]
    found = []
    for sh in sections:
        if sh[1] != 6:          # SHT_DYNAMIC
            continue
        strtab = sections[sh[6]]
        for off in range(sh[4], sh[4] + sh[5], 16):
            tag, val = struct.unpack_from("<qQ", elf_bytes, off)
            if tag in (15, 29):          # DT_RPATH, DT_RUNPATH
                start = strtab[4] + val
                found.append(elf_bytes[start:elf_bytes.index(b"\0", start)].decode())
    return found


def _check_module(zf, names, prefix, zip_path):
    """prefix/pygamer holds __init__.py and one _core*.so whose RUNPATH reaches the libraries
    grafted into prefix/pygamer.libs."""
    cores = [n for n in names if re.fullmatch(rf"{prefix}pygamer/_core[^/]*\.so", n)]
    missing = [n for n in (f"{prefix}pygamer/__init__.py",) if n not in names]
    if not cores:
        missing.append(f"{prefix}pygamer/_core*.so")
    if missing:
        raise PackageError(f"{zip_path} lacks {', '.join(missing)}")
    if any(n.startswith(f"{prefix}pygamer.libs/") and not n.endswith("/") for n in names):
        rpaths = [p for r in _runpath(zf.read(cores[0])) for p in r.split(":")]
        if "$ORIGIN/../pygamer.libs" not in rpaths:
            raise PackageError(f"{cores[0]} has RUNPATH {rpaths}, not $ORIGIN/../pygamer.libs: "
                               "the bundled libraries would not be found")


def _check_addon_files(names, prefix, zip_path):
    missing = [f"{prefix}{n}" for n in ADDON_FILES if f"{prefix}{n}" not in names]
    if missing:
        raise PackageError(f"{zip_path} lacks {', '.join(missing)}")
    stray = [n for n in names if not n.startswith(prefix) or "__pycache__" in n]
    if stray:
        raise PackageError(f"{zip_path} has files outside {prefix or 'the add-on'} or caches: "
                           f"{stray}")


def check_legacy_zip(zip_path, version):
    """Verifies the legacy zip; returns its sorted member list. Raises PackageError."""
    with zipfile.ZipFile(zip_path) as zf:
        names = sorted(zf.namelist())
        prefix = f"{ADDON}/"
        _check_addon_files(names, prefix, zip_path)
        if f"{prefix}{MANIFEST}" in names:
            raise PackageError(f"{zip_path} carries {MANIFEST}: Blender 4.2+ would take it for "
                               "an extension without its wheel; the extension zip is for 4.2+")
        _check_module(zf, names, prefix, zip_path)
        bl = _bl_info_version(zf.read(f"{prefix}__init__.py").decode(), f"{prefix}__init__.py")
        if tuple(bl) != release_triple(version):
            raise PackageError(f"version mismatch: bl_info {tuple(bl)}, library {version}; "
                               "make them agree")
    return names


def check_extension_zip(zip_path, wheel):
    """Verifies the extension zip against the wheel it was built from; returns its sorted member
    list. Raises PackageError."""
    with zipfile.ZipFile(zip_path) as zf:
        names = sorted(zf.namelist())
        _check_addon_files(names, "", zip_path)
        if MANIFEST not in names:
            raise PackageError(f"{zip_path} lacks {MANIFEST}")
        text = zf.read(MANIFEST).decode()
        check_versions(zf.read("__init__.py").decode(), text, wheel.version)
        manifest = tomllib.loads(text)
        for wheel_ref in manifest.get("wheels", []):
            if wheel_ref.removeprefix("./") not in names:
                raise PackageError(f"{zip_path}: {MANIFEST} lists {wheel_ref}, which it lacks")
        low, high = extension_bounds(wheel)
        if (manifest.get("blender_version_min"), manifest.get("blender_version_max")) != (low, high):
            raise PackageError(f"{zip_path}: {MANIFEST} admits Blender "
                               f"{manifest.get('blender_version_min')} to "
                               f"{manifest.get('blender_version_max')}, but the wheel's Python "
                               f"{python_abi.dotted(wheel.python)} runs in {low} to {high}")
        if manifest.get("wheels") != [f"./wheels/{wheel.name}"]:
            raise PackageError(f"{zip_path}: {MANIFEST} lists wheels {manifest.get('wheels')}, "
                               f"not ./wheels/{wheel.name}")
    return names


INSTALL_SCRIPT = r'''
import sys, bpy, addon_utils
zip_path = sys.argv[sys.argv.index("--") + 1]
bpy.ops.preferences.addon_install(filepath=zip_path, overwrite=True)
addon_utils.modules_refresh()
bpy.ops.preferences.addon_enable(module="blendgamer")
if "blendgamer" not in bpy.context.preferences.addons:
    raise SystemExit("blendgamer did not enable")
import blendgamer
print("BLENDGAMER_INSTALLED", blendgamer.__file__)
print("BLENDGAMER_PYGAMER", blendgamer._pygamer.load().__version__, blendgamer._pygamer.load().__file__)
bpy.ops.wm.save_userpref()
'''


def install(zip_path, blender):
    exe = shutil.which(blender)
    if not exe:
        raise PackageError(f"Blender executable '{blender}' not found (use --blender PATH)")
    with tempfile.NamedTemporaryFile("w", suffix=".py", delete=False) as f:
        f.write(INSTALL_SCRIPT)
        script = f.name
    try:
        # No --factory-startup: the user's preferences are loaded, so saving them afterwards
        # keeps their settings and adds the enabled add-on.
        proc = subprocess.run([exe, "-b", "--python-exit-code", "1", "-P", script, "--",
                               os.path.abspath(zip_path)], capture_output=True, text=True)
    finally:
        os.unlink(script)
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("BLENDGAMER_")]
    if proc.returncode != 0 or len(lines) < 2:
        raise PackageError(f"installing into {exe} failed (exit {proc.returncode}):\n"
                           f"{proc.stdout[-2000:]}\n{proc.stderr[-2000:]}")
    return lines


def _report(zip_path, names):
    print(f"wrote {zip_path} ({os.path.getsize(zip_path)} bytes, {len(names)} files)")
    for n in names:
        print(f"  {n}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build-dir", default=os.path.join(ROOT, "build"),
                    help="CMake build folder whose wheel/ holds the repaired pygamer wheel "
                         "(default: build)")
    ap.add_argument("--wheel", help="the repaired pygamer wheel (default: the one in BUILD/wheel)")
    ap.add_argument("--output-dir", default=os.path.join(ROOT, "dist"),
                    help="where the zips are written (default: dist)")
    ap.add_argument("--install", action="store_true",
                    help="install and enable the legacy zip in Blender afterwards")
    ap.add_argument("--blender", default="blender",
                    help="Blender executable for --install (default: blender on PATH)")
    args = ap.parse_args(argv)
    return cli_exit.exit_status("package_addon.py", PackageError, lambda: package(args))


def package(args):
    """Builds, checks and (with --install) installs the downloads the parsed arguments ask for."""
    wheel = read_wheel(find_wheel(os.path.abspath(args.build_dir), args.wheel))
    with open(os.path.join(ROOT, ADDON, "__init__.py"), encoding="utf-8") as f, \
            open(os.path.join(ROOT, ADDON, MANIFEST), encoding="utf-8") as g:
        check_versions(f.read(), g.read(), wheel.version)
    out = os.path.abspath(args.output_dir)
    legacy = build_legacy(wheel, out)
    _report(legacy, check_legacy_zip(legacy, wheel.version))
    extension = build_extension(wheel, out)
    _report(extension, check_extension_zip(extension, wheel))
    low, high = extension_bounds(wheel)
    print(f"module: {wheel.name} (Python {python_abi.dotted(wheel.python)}); legacy zip for a "
          f"Blender before 4.2 with that Python, extension for Blender {low} up to "
          f"{high + ' (exclusive)' if high else 'any later release'}")
    if args.install:
        for line in install(legacy, args.blender):
            print(line)


if __name__ == "__main__":
    sys.exit(main())
