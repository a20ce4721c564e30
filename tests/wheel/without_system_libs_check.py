"""Run by run_without_system_libs.py inside the mount namespace where the files HIDDEN... are
/dev/null: without_system_libs_check.py SOURCE WORK_DIR HIDDEN...

Proves the hiding works (each hidden file fails to load), then uses what needs each library:
smoothing (OpenMP), tetrahedralization (TetGen) and the XDMF export's .h5 file (HDF5), and checks
that no hidden file is mapped into the process. Exits 1 with the reason on failure.
"""
import ctypes
import os
import sys


def fail(message):
    sys.exit(f"without_system_libs_check.py: {message}")


def main():
    source, work, hidden = sys.argv[1], sys.argv[2], sys.argv[3:]
    if not hidden:
        fail("no system library to hide was found, so this run would prove nothing")
    for path in hidden:
        try:
            ctypes.CDLL(path)
        except OSError:
            continue
        fail(f"{path} still loads: it is not hidden, so this run would prove nothing")
    import pygamer
    surface = pygamer.read(os.path.join(source, "docs", "examples", "data", "single-TT.off"))
    smoothed = pygamer.smooth_surface(surface)
    tets, stats = pygamer.tetrahedralize(surface)
    files = pygamer.write_tet(tets, os.path.join(work, "single-TT"), formats=("xdmf",))
    h5 = next((f for f in files if f.endswith(".h5")), None)
    if h5 is None:
        fail(f"write_tet wrote no .h5 file: {files}")
    with open(h5, "rb") as f:
        if f.read(8) != b"\x89HDF\r\n\x1a\n":
            fail(f"{h5} is not an HDF5 file")
    with open("/proc/self/maps") as f:
        mapped = {line.split(None, 5)[5].strip() for line in f if len(line.split(None, 5)) == 6}
    used = sorted(set(hidden) & mapped)
    if used:
        fail(f"the system copies {used} are mapped")
    print(f"pygamer {pygamer.__version__} from {pygamer.__file__} without {', '.join(hidden)}: "
          f"{smoothed['vertices_moved']} vertices smoothed, {len(tets.cells)} tetrahedra, {h5} {os.path.getsize(h5)} bytes")


if __name__ == "__main__":
    main()
