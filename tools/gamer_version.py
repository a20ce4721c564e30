"""scikit-build-core metadata provider: the wheel's version is the library's version.

pyproject.toml names this module in [[tool.dynamic-metadata]]. It runs cmake/print_version.cmake,
which calls the same gamer_detect_version() as CMakeLists.txt, so pygamer.__version__ and the
wheel's version are one fact (e.g. 0.1.0, or 0.1.0+3.gabc1234 three commits after v0.1.0).
"""
import pathlib
import shutil
import subprocess

SCRIPT = pathlib.Path(__file__).resolve().parents[1] / "cmake" / "print_version.cmake"


def dynamic_metadata(settings, project):
    if settings:
        raise RuntimeError(f"tools/gamer_version.py takes no settings, got {sorted(settings)}")
    cmake = shutil.which("cmake")
    if cmake is None:
        raise RuntimeError("cmake is not on PATH: it is needed to read the version (cmake/GamerVersion.cmake)")
    result = subprocess.run([cmake, "-P", str(SCRIPT)], capture_output=True, text=True)
    version = result.stdout.strip()
    if result.returncode != 0 or not version:
        raise RuntimeError(f"cmake -P {SCRIPT} failed (exit {result.returncode}): {result.stderr.strip()}")
    return {"version": version}
