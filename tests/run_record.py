"""pytest plugin (`-p run_record`): writes what a test run used and how it went.

When GAMER_RECORDS_DIR is set, the end of the session writes GAMER_RECORDS_DIR/<GAMER_SUITE>.json:
  * "blender" and "python": the versions of the Blender (None outside Blender) and of Python;
  * "outcomes": how many tests passed, failed, were skipped, and each skip's reason; the same
    for the tests marked `blender` alone ("blender_marked": they drive a Blender);
  * "modules": {top-level module: file} of every module the tests imported, the standard library
    left out, and so are those loaded before this plugin (the interpreter's start-up and pytest's
    own: they belong to whatever runs the tests, not to the tests).
.ci/check_imports.py proves that each module comes from a package that .ci/ installs (this
catches what reading the sources cannot: meshio's XDMF reader imports h5py for us), and
docs/tools/blender_versions.py makes the table of tested Blender versions from the records.
"""
import collections
import json
import os
import sys

_outcomes = collections.Counter()
_skips = collections.Counter()
_marked = collections.Counter()
_marked_skips = collections.Counter()
_before = set(sys.modules)


def pytest_runtest_logreport(report):
    # A test's outcome is its call's, or its setup's when that did not pass (skipped tests skip
    # there); a failing teardown counts as one more failure.
    if not (report.when == "call" or (report.when == "setup" and not report.passed)
            or (report.when == "teardown" and report.failed)):
        return
    _outcomes[report.outcome] += 1
    if "blender" in report.keywords:
        _marked[report.outcome] += 1
    if report.skipped:
        reason = report.longrepr[2] if isinstance(report.longrepr, tuple) else str(report.longrepr)
        _skips[reason.removeprefix("Skipped: ")] += 1
        if "blender" in report.keywords:
            _marked_skips[reason.removeprefix("Skipped: ")] += 1


def _modules():
    found = {}
    for name, module in list(sys.modules.items()):
        path = getattr(module, "__file__", None)
        if "." not in name and name not in sys.stdlib_module_names and name not in _before and path:
            found[name] = os.path.abspath(path)
    return found


def pytest_sessionfinish(session):
    folder, suite = os.environ.get("GAMER_RECORDS_DIR"), os.environ.get("GAMER_SUITE")
    if not folder or not suite:
        return
    bpy = sys.modules.get("bpy")
    record = {
        "suite": suite,
        "blender": bpy.app.version_string if bpy else None,
        "python": sys.version.split()[0],
        "outcomes": dict(_outcomes),
        "skipped": dict(_skips),
        "blender_marked": dict(_marked),
        "blender_marked_skipped": dict(_marked_skips),
        "modules": _modules(),
    }
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, f"{suite}.json"), "w") as f:
        json.dump(record, f, indent=1, sort_keys=True)
