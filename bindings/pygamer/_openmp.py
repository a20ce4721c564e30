"""Imported before pygamer._core: libgomp reads OMP_WAIT_POLICY once, when it is loaded (with
_core). Passive: threads waiting at the end of a parallel loop sleep instead of spinning, so that a
second core held by another process does not make two threads slower than one. smooth_surface on
100k faces, 2 threads, at load average ~16 (issue 21, bench_smooth): 1.96-2.42 s passive against
2.89-4.00 s spinning and 2.57-2.99 s on one thread. A value set before the import wins; a process
that loaded libgomp earlier (Debian's Blender does) keeps its own setting."""
import os

os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
