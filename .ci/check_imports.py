#!/usr/bin/env python3
"""Fails when a third-party module that the project imports comes from no package it installs.

    check_imports.py [--root DIR] [--packages FILE] [--requirements FILE] [--venvs DIR]

Every `import X` / `from X import ...` in the Python files of the add-on, the bindings, the tests,
the benchmarks, the tools and the examples is resolved to what provides X:
  * the standard library, or a file of this repository (a sibling test helper, pygamer, blendgamer):
    nothing to install;
  * a Debian package (`dpkg -S` on the module's file, found with /usr/bin/python3): that package
    must be listed in .ci/packages.txt or be a dependency (Depends / Pre-Depends, followed through)
    of one that is;
  * a distribution installed in one of the virtual environments .ci/setup made from
    .ci/requirements.txt: that distribution must be pinned there;
  * a module that only exists inside Blender (bpy, bmesh, mathutils, ...): provided by the
    `blender` package or the pinned `bpy` wheel, whichever is installed as above.
A module that none of these provide is reported with the file and line that imports it, and the
exit status is 1. The check reads what is installed on this machine, but judges only by the
lists: a package installed by hand and not listed fails it.
"""
import argparse
import ast
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCANNED = ("blendgamer", "bindings", "tests", "bench", "docs", "tools", "package_addon.py")
SYSTEM_PYTHON = "/usr/bin/python3"
BLENDER = "blender"


def python_files(root):
    for entry in SCANNED:
        path = os.path.join(root, entry)
        if os.path.isfile(path):
            yield path
        for dirpath, dirnames, filenames in os.walk(path):
            dirnames[:] = sorted(d for d in dirnames if d != "__pycache__")
            yield from (os.path.join(dirpath, f) for f in sorted(filenames) if f.endswith(".py"))


def imports(path):
    """[(top-level module name, line)] of a file's absolute imports."""
    with open(path, encoding="utf-8") as f:
        tree = ast.parse(f.read(), path)
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(alias.name.split(".")[0], node.lineno) for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.append((node.module.split(".")[0], node.lineno))
    return found


def local_modules(root):
    """Names a file of the repository provides: any .py file's stem or package folder's name."""
    names = set()
    for path in python_files(root):
        names.add(os.path.splitext(os.path.basename(path))[0])
        if os.path.basename(path) == "__init__.py":
            names.add(os.path.basename(os.path.dirname(path)))
    return names


def listed(path):
    with open(path) as f:
        return [ln.strip() for ln in f if ln.strip() and not ln.lstrip().startswith("#")]


def debian_closure(packages):
    """The listed Debian packages and everything they depend on, as installed here."""
    out = subprocess.run(["dpkg-query", "-W", "-f", "${Package}\t${Provides}\t${Depends}, ${Pre-Depends}\n"],
                         capture_output=True, text=True, check=True).stdout
    depends, provider = {}, {}
    for line in out.splitlines():
        name, provides, deps = line.split("\t")
        depends[name] = [alt for alt in deps.split(",") if alt.strip()]
        provider.setdefault(name, name)
        for virtual in provides.split(","):
            if virtual.strip():
                provider.setdefault(virtual.split()[0], name)
    closure, todo = set(), list(packages)
    while todo:
        name = todo.pop()
        if name in closure:
            continue
        closure.add(name)
        for alternatives in depends.get(name, []):
            for choice in alternatives.split("|"):
                dep = provider.get(re.split(r"[\s:(]", choice.strip())[0])
                if dep:          # the first alternative that is installed is the one in use
                    todo.append(dep)
                    break
    return closure


RESOLVE = r"""
import importlib.util, json, sys
args = sys.argv[sys.argv.index("--") + 1:]
names, preload = json.loads(args[0]), args[1]
if preload:
    __import__(preload)   # Blender's own modules (mathutils, bmesh, ...) exist once bpy is loaded
result = {}
for name in names:
    try:
        spec = importlib.util.find_spec(name)
    except (ImportError, ValueError):
        spec = None
    if spec is None:
        continue
    origin = spec.origin if spec.origin not in (None, "built-in", "frozen") else None
    if origin is None and spec.submodule_search_locations:
        origin = list(spec.submodule_search_locations)[0]
    result[name] = origin or ("built-in " + preload if preload else "built-in")
print(json.dumps(result))
"""


def resolve(command, names, preload=""):
    """{name: file, folder or 'built-in ...'} of the names an interpreter can import.

    command runs a Python script given as its last argument, followed by "--" and the script's
    arguments: [python] or [blender, -b, ..., -P]."""
    if not names or not shutil.which(command[0]):
        return {}
    with tempfile.NamedTemporaryFile("w", suffix=".py") as script:
        script.write(RESOLVE)
        script.flush()
        out = subprocess.run([*command, script.name, "--", json.dumps(sorted(names)), preload],
                             capture_output=True, text=True, stdin=subprocess.DEVNULL)
    lines = [ln for ln in out.stdout.splitlines() if ln.startswith("{")]
    return json.loads(lines[-1]) if out.returncode == 0 and lines else {}


def debian_owners(paths):
    """{path: Debian package} of the paths some installed package ships (dpkg -S, by the path
    or by the file it links to)."""
    owners = {}
    for candidates in (list(paths), [os.path.realpath(p) for p in paths]):
        out = subprocess.run(["dpkg", "-S", *candidates], capture_output=True, text=True).stdout
        for line in out.splitlines():
            package, _, shipped = line.partition(": ")
            owners.setdefault(shipped.strip(), package.split(",")[0].split(":")[0].strip())
    return {p: owners.get(p) or owners.get(os.path.realpath(p)) for p in paths}


def venv_distribution(python, path):
    """The distribution of a venv that installed the file at path (None when it did not)."""
    code = ("import importlib.metadata as m, os, sys\n"
            "p = os.path.realpath(sys.argv[1])\n"
            "for d in m.distributions():\n"
            "    for f in d.files or ():\n"
            "        if os.path.realpath(d.locate_file(f)) == p or p.startswith(os.path.realpath(d.locate_file(f)) + os.sep):\n"
            "            print(d.metadata['Name']); raise SystemExit\n")
    out = subprocess.run([python, "-c", code, path], capture_output=True, text=True)
    return out.stdout.strip() or None


def normalise(name):
    return re.sub(r"[-_.]+", "-", name).lower()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--root", default=ROOT)
    ap.add_argument("--packages", default=os.path.join(ROOT, ".ci", "packages.txt"))
    ap.add_argument("--requirements", default=os.path.join(ROOT, ".ci", "requirements.txt"))
    ap.add_argument("--venvs", default=os.path.join(ROOT, "build", "venv"))
    ap.add_argument("--records", help="folder of test-run records (tests/run_record.py) whose "
                                      "imported modules are checked too")
    args = ap.parse_args(argv)
    venvs = os.path.realpath(args.venvs)
    venv_pythons = sorted(os.path.join(venvs, v, "bin", "python")
                          for v in (os.listdir(venvs) if os.path.isdir(venvs) else ()))
    debian = debian_closure(listed(args.packages))
    pinned = {normalise(ln.split("==")[0]) for ln in listed(args.requirements)}
    problems, providers = {}, {}

    def attribute(name, kind, owner, where):
        listing = args.packages if kind == "Debian" else args.requirements
        if owner in (debian if kind == "Debian" else pinned):
            providers[name] = f"{kind} {owner}"
        else:
            problems[name] = (where, f"comes from the {kind} package {owner}, which "
                                     f"{os.path.relpath(listing, args.root)} does not list")

    # 1. What the sources import, resolved by each interpreter in turn.
    local = local_modules(args.root)
    wanted = {}        # module -> "file:line" of the first import
    for path in python_files(args.root):
        for name, line in imports(path):
            if name not in sys.stdlib_module_names and name not in local:
                wanted.setdefault(name, f"{os.path.relpath(path, args.root)}:{line}")
    remaining = set(wanted)
    blender = [BLENDER, "-b", "--factory-startup", "--python-exit-code", "1", "-P"]
    for command, preload in (([SYSTEM_PYTHON], ""), (blender, "bpy")):
        found = resolve(command, remaining, preload)
        owners = debian_owners([o for o in found.values() if not o.startswith("built-in")])
        for name, origin in found.items():
            owner = "blender" if origin.startswith("built-in") else owners[origin]
            if owner:
                attribute(name, "Debian", owner, wanted[name])
                remaining.discard(name)
    for python in venv_pythons:
        for preload in ("", "bpy"):
            for name, origin in resolve([python], remaining, preload).items():
                dist = "bpy" if origin.startswith("built-in") else venv_distribution(python, origin)
                if dist:
                    attribute(name, "PyPI", normalise(dist), wanted[name])
                    remaining.discard(name)
    for name in remaining:
        problems[name] = (wanted[name], "no listed Debian package and no pinned PyPI "
                                        "distribution provides it")

    # 2. What the test runs imported, by file (a dependency's own imports included).
    records = sorted(glob.glob(os.path.join(args.records, "*.json"))) if args.records else []
    # Files of the repository are ours; those in the user's cache folder were generated during the
    # run (dolfinx's form compiler builds and imports modules in ~/.cache/fenics).
    ours = [os.path.realpath(args.root) + os.sep,
            os.path.realpath(os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache")) + os.sep]
    for record in records:
        with open(record) as f:
            modules = json.load(f)["modules"]
        where = f"imported during the test suite {os.path.basename(record)[:-5]}"
        files = {n: p for n, p in modules.items() if n not in providers and n not in problems
                 and not any(os.path.realpath(p).startswith(o) for o in ours)}
        in_venv = {n: p for n, p in files.items() if os.path.realpath(p).startswith(venvs + os.sep)}
        owners = debian_owners([p for n, p in files.items() if n not in in_venv])
        for name, path in files.items():
            if name in in_venv:
                venv_dir = os.path.realpath(path)[len(venvs) + 1:].split(os.sep)[0]
                dist = venv_distribution(os.path.join(venvs, venv_dir, "bin", "python"), path)
                if dist:
                    attribute(name, "PyPI", normalise(dist), where)
                    continue
            elif owners[path]:
                attribute(name, "Debian", owners[path], where)
                continue
            problems[name] = (where, f"its file {path} belongs to no Debian package and no "
                                     "pinned PyPI distribution")

    for name in sorted(providers):
        print(f"  {name:20s} {providers[name]}")
    for name, (where, problem) in sorted(problems.items()):
        print(f"{where}: import {name}: {problem}", file=sys.stderr)
    if problems:
        return 1
    print(f"check_imports: {len(providers)} third-party modules ({len(records)} test records), "
          "each installed by a listed package")
    return 0


if __name__ == "__main__":
    sys.exit(main())
