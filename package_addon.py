#!/usr/bin/env python3
"""Builds the BlendGAMer add-on zip (and optionally installs it into Blender).

    /usr/bin/python3 package_addon.py [--build-dir build] [--output-dir dist]
                                      [--install [--blender PATH]]

1. Stages blendgamer/ (the add-on sources) together with the built pygamer package
   (BUILD/python/pygamer: its .py files and _core*.so) as blendgamer/pygamer/.
2. Copies the shared libraries _core*.so needs beyond Blender and the base system (found with
   ldd, e.g. libtet.so.1.5) next to the module; its RUNPATH is $ORIGIN, so they are found there
   on a machine without our build dependencies.
3. Writes OUTPUT/blendgamer-<version>-<platform>-py<XY>.zip, e.g.
   dist/blendgamer-0.1.0-linux-x86_64-py311.zip (version = pygamer.__version__; platform and
   Python version from the extension's file name).
4. Checks the zip: required files present, bl_info["version"] == blender_manifest.toml version ==
   the MAJOR.MINOR.PATCH of the library version, the module's RUNPATH contains $ORIGIN.
5. With --install, installs and enables it through Blender's own add-on installation
   (bpy.ops.preferences.addon_install + addon_enable, then the preferences are saved) in a
   `blender -b` run. BLENDER_USER_CONFIG / BLENDER_USER_SCRIPTS choose where it goes.

Standard library only. Exit status 0 on success, 1 with a message on stderr otherwise.
"""
import argparse
import ast
import fnmatch
import os
import re
import shutil
import subprocess
import sys
import tempfile
import zipfile

ROOT = os.path.dirname(os.path.abspath(__file__))
ADDON = "blendgamer"

# Libraries every Linux machine that runs Blender has; never bundled.
BASE_SYSTEM_LIBS = (
    "linux-vdso.so*", "linux-gate.so*", "ld-linux*.so*", "libc.so*", "libm.so*", "libdl.so*",
    "libpthread.so*", "librt.so*", "libutil.so*", "libresolv.so*", "libstdc++.so*",
    "libgcc_s.so*",
)
# The add-on's own files that must be in every zip (relative to the zip root).
REQUIRED = (
    f"{ADDON}/__init__.py", f"{ADDON}/blender_manifest.toml", f"{ADDON}/mesh_io.py",
    f"{ADDON}/_pygamer.py", f"{ADDON}/properties.py", f"{ADDON}/panels.py",
    f"{ADDON}/topology_ops.py", f"{ADDON}/info.py", f"{ADDON}/pygamer/__init__.py",
)
SKIP_NAMES = ("__pycache__", "pygamer", ".gitignore")


class PackageError(RuntimeError):
    """Packaging failed; the message says what and where."""


def find_extension(build_dir):
    pkg = os.path.join(build_dir, "python", "pygamer")
    if not os.path.isdir(pkg):
        raise PackageError(f"{pkg} does not exist: build pygamer first "
                           f"(cmake --build {build_dir})")
    cores = sorted(f for f in os.listdir(pkg) if f.startswith("_core") and f.endswith(".so"))
    if len(cores) != 1:
        raise PackageError(f"expected exactly one _core*.so in {pkg}, found {cores or 'none'}")
    return pkg, os.path.join(pkg, cores[0])


def platform_tags(core_path):
    """('linux-x86_64', '311') from _core.cpython-311-x86_64-linux-gnu.so."""
    name = os.path.basename(core_path)
    m = re.fullmatch(r"_core\.cpython-(\d)(\d+)-([A-Za-z0-9_]+)-([a-z]+)(?:-[a-z0-9]+)?\.so", name)
    if not m:
        raise PackageError(f"cannot read the Python version and platform from '{name}' "
                           "(expected _core.cpython-XY-ARCH-OS-ABI.so)")
    major, minor, arch, system = m.groups()
    return f"{system}-{arch}", f"{major}{minor}"


def library_version(build_dir, python):
    """pygamer.__version__ of the build, imported with the interpreter it was built for."""
    env = dict(os.environ, PYTHONPATH=os.path.join(build_dir, "python"))
    cmd = [python, "-c", "import pygamer; print(pygamer.__version__)"]
    try:
        out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
    except FileNotFoundError:
        raise PackageError(f"python interpreter '{python}' not found (use --python)") from None
    except subprocess.CalledProcessError as exc:
        raise PackageError(f"cannot import the built pygamer with {python}: "
                           f"{exc.stderr.strip().splitlines()[-1:]}") from None
    return out.stdout.strip()


def release_triple(version):
    m = re.match(r"(\d+)\.(\d+)\.(\d+)", version)
    if not m:
        raise PackageError(f"library version '{version}' does not start with MAJOR.MINOR.PATCH")
    return tuple(int(x) for x in m.groups())


def ldd(path):
    """{soname: resolved path or None} of a shared object's dependencies (ldd output)."""
    try:
        out = subprocess.run(["ldd", path], capture_output=True, text=True, check=True).stdout
    except (FileNotFoundError, subprocess.CalledProcessError) as exc:
        raise PackageError(f"ldd failed on {path}: {exc}") from None
    deps = {}
    for line in out.splitlines():
        line = line.strip()
        m = re.match(r"(\S+)\s+=>\s+(not found|\S+)", line)
        if m:
            deps[m.group(1)] = None if m.group(2) == "not found" else m.group(2)
        elif line and not line.startswith("statically"):
            name = line.split()[0]
            deps[os.path.basename(name)] = name if os.path.isabs(name) else None
    return deps


def blender_libs(blender):
    """Sonames the Blender executable already links (so the add-on can rely on them)."""
    exe = shutil.which(blender) if blender else None
    if not exe:
        return set()
    try:
        return set(ldd(os.path.realpath(exe)))
    except PackageError:
        return set()   # a Blender that ldd cannot read (e.g. a script wrapper): bundle more


def libraries_to_bundle(core_path, blender):
    """[(soname, path)] of the dependencies that must travel in the zip."""
    provided = blender_libs(blender)
    bundle = []
    for soname, path in sorted(ldd(core_path).items()):
        if any(fnmatch.fnmatch(soname, p) for p in BASE_SYSTEM_LIBS) or soname in provided:
            continue
        if path is None:
            raise PackageError(f"{os.path.basename(core_path)} needs {soname}, which ldd cannot "
                               "find on this machine")
        bundle.append((soname, path))
    # RUNPATH is not transitive: a bundled library needing another non-system library would
    # not find it next to the module. Refuse instead of shipping a zip that fails to load.
    names = {s for s, _ in bundle}
    for soname, path in bundle:
        for dep, _ in ldd(path).items():
            if (dep not in names and dep not in provided
                    and not any(fnmatch.fnmatch(dep, p) for p in BASE_SYSTEM_LIBS)):
                raise PackageError(f"{soname} needs {dep}, which is neither a base system "
                                   "library nor linked by Blender; it cannot be bundled safely")
    return bundle


def stage(stage_dir, pkg_dir, bundle):
    """Copies the add-on sources, the pygamer package and the bundled libraries."""
    src = os.path.join(ROOT, ADDON)
    dst = os.path.join(stage_dir, ADDON)
    shutil.copytree(src, dst, ignore=lambda d, names: [n for n in names if n in SKIP_NAMES
                                                       or n.endswith(".pyc")])
    mod_dst = os.path.join(dst, "pygamer")
    os.makedirs(mod_dst)
    for name in sorted(os.listdir(pkg_dir)):
        if name.endswith(".py") or (name.startswith("_core") and name.endswith(".so")):
            shutil.copy2(os.path.join(pkg_dir, name), mod_dst)
    for soname, path in bundle:
        shutil.copy2(os.path.realpath(path), os.path.join(mod_dst, soname))
    return dst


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


def _bl_info_version(source, where):
    tree = ast.parse(source, where)
    for node in tree.body:
        if (isinstance(node, ast.Assign) and len(node.targets) == 1
                and getattr(node.targets[0], "id", None) == "bl_info"):
            return tuple(ast.literal_eval(node.value)["version"])
    raise PackageError(f"{where} has no bl_info assignment")


def _manifest_version(text, where):
    try:
        import tomllib
        return tomllib.loads(text)["version"]
    except ImportError:   # Python < 3.11
        m = re.search(r'^version\s*=\s*"([^"]+)"', text, re.M)
        if not m:
            raise PackageError(f"{where} has no version") from None
        return m.group(1)


def _runpath(elf_bytes):
    """DT_RUNPATH / DT_RPATH strings of a 64-bit little-endian ELF (empty list if none)."""
    import struct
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


def check_zip(zip_path, version, bundle_names):
    """Verifies the zip; returns its sorted member list. Raises PackageError."""
    with zipfile.ZipFile(zip_path) as zf:
        names = sorted(zf.namelist())
        missing = [n for n in REQUIRED if n not in names]
        cores = [n for n in names if re.fullmatch(rf"{ADDON}/pygamer/_core[^/]*\.so", n)]
        if not cores:
            missing.append(f"{ADDON}/pygamer/_core*.so")
        missing += [f"{ADDON}/pygamer/{s}" for s in bundle_names
                    if f"{ADDON}/pygamer/{s}" not in names]
        if missing:
            raise PackageError(f"{zip_path} lacks {', '.join(missing)}")
        stray = [n for n in names if not n.startswith(f"{ADDON}/") or "__pycache__" in n]
        if stray:
            raise PackageError(f"{zip_path} has files outside {ADDON}/ or caches: {stray}")
        bl = _bl_info_version(zf.read(f"{ADDON}/__init__.py").decode(), f"{ADDON}/__init__.py")
        manifest = _manifest_version(zf.read(f"{ADDON}/blender_manifest.toml").decode(),
                                     "blender_manifest.toml")
        lib = release_triple(version)
        if not (tuple(bl) == lib and manifest == ".".join(map(str, lib))):
            raise PackageError(f"version mismatch: bl_info {tuple(bl)}, blender_manifest.toml "
                               f"'{manifest}', library {version}; make them agree")
        rpaths = _runpath(zf.read(cores[0]))
        if not any("$ORIGIN" in r.split(":") for r in rpaths):
            raise PackageError(f"{cores[0]} has RUNPATH {rpaths}, not $ORIGIN: the bundled "
                               "libraries would not be found")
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


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build-dir", default=os.path.join(ROOT, "build"),
                    help="CMake build folder holding python/pygamer (default: build)")
    ap.add_argument("--output-dir", default=os.path.join(ROOT, "dist"),
                    help="where the zip is written (default: dist)")
    ap.add_argument("--python", default="/usr/bin/python3",
                    help="interpreter the module was built for, used to read its version "
                         "(default: /usr/bin/python3)")
    ap.add_argument("--install", action="store_true",
                    help="install and enable the zip in Blender afterwards")
    ap.add_argument("--blender", default="blender",
                    help="Blender executable (default: blender on PATH); also decides which "
                         "libraries Blender already provides")
    args = ap.parse_args(argv)
    try:
        build_dir = os.path.abspath(args.build_dir)
        pkg_dir, core = find_extension(build_dir)
        platform, pytag = platform_tags(core)
        version = library_version(build_dir, args.python)
        bundle = libraries_to_bundle(core, args.blender)
        zip_path = os.path.join(os.path.abspath(args.output_dir),
                                f"{ADDON}-{version}-{platform}-py{pytag}.zip")
        with tempfile.TemporaryDirectory(prefix="blendgamer-stage-") as tmp:
            stage(tmp, pkg_dir, bundle)
            write_zip(tmp, zip_path)
        names = check_zip(zip_path, version, [s for s, _ in bundle])
        print(f"wrote {zip_path} ({os.path.getsize(zip_path)} bytes, {len(names)} files)")
        for n in names:
            print(f"  {n}")
        print("bundled libraries: " + (", ".join(f"{s} (from {p})" for s, p in bundle)
                                       or "none"))
        if args.install:
            for line in install(zip_path, args.blender):
                print(line)
    except PackageError as exc:
        print(f"package_addon.py: error: {exc}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
