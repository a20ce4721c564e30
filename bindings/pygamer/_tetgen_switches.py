"""TetGen switch strings ("q1.3/10O8/7AC", as GAMer 2's makeTetMesh took them) parsed into the keyword
options of pygamer.tetrahedralize. Our core builds its own switch string from TetOptions, so only the
switches that have a TetOptions field (or that change nothing we rely on) are accepted; every other one
is refused by name rather than passed to TetGen, where it could write files, drop the output we read
back, or mesh something other than the input surfaces."""
import re

# Switches accepted although they set nothing: our core always adds p, z and A (when there are regions)
# and runs its own checks, which cover what C (TetGen's final consistency check) reports.
_IMPLIED = {"p": "always on", "z": "always on", "A": "region attributes", "C": "consistency check", "Q": "quiet"}

# Known TetGen switches this layer refuses, with the reason given to the user.
_REFUSED = {
    "r": "it refines an existing tetrahedral mesh, but makeTetMesh starts from surfaces",
    "d": "it only detects self-intersections and makes no tetrahedra",
    "c": "it keeps the convex hull, which would mesh outside the domains",
    "w": "it makes a weighted Delaunay mesh, which needs point weights",
    "R": "it coarsens an existing mesh",
    "m": "it needs a sizing-function file (.mtr)",
    "i": "it inserts points from an extra file",
    "M": "it stops merging coplanar facets, which changes the surfaces' markers",
    "S": "it caps the number of Steiner points, so the quality bounds may not be met",
    "X": "it suppresses TetGen's self-intersection check",
    "o": "second-order (10-node) tetrahedra have no GAMer 2 TetMesh here (use pygamer.tetrahedralize(..., "
         "second_order=True))",
    "e": "it writes TetGen's own output files",
    "n": "it writes TetGen's own output files",
    "f": "it writes TetGen's own output files",
    "g": "it writes TetGen's own output files",
    "k": "it writes TetGen's own output files",
    "v": "it writes TetGen's own output files",
    "E": "it suppresses the tetrahedra this layer reads back",
    "F": "it suppresses the boundary faces whose markers this layer reads back",
    "N": "it suppresses the vertices this layer reads back",
    "B": "it suppresses the boundary markers this layer reads back",
    "I": "it changes TetGen's output file names",
    "l": "it uses an incremental flip algorithm that does not respect the input surfaces",
    "x": "memory is bounded by our TetOptions.memory_limit instead",
    "L": "it is not a switch of this TetGen (1.5)",
}

_NUMBER = r"(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_TOKEN = re.compile(rf"([A-Za-z])({_NUMBER})?(?:/({_NUMBER})?)?")


def _refuse(letter, switches, why):
    return ValueError(f"makeTetMesh: TetGen switch '{letter}' in {switches!r} is not supported: {why}")


def parse(switches):
    """The keyword options of pygamer.tetrahedralize for a TetGen switch string, and the set of letters given.

    q<ratio>/<angle> (TetGen's defaults 2.0 and 0 when left out), a<volume> (a global bound; a alone
    applies the domains' volume constraints), O<level>/<types>, Y (keep the input surface; without it the
    surface may be split), T<tolerance>, V (keep TetGen's log); p, z, A, C, Q accepted. Raises ValueError
    naming the first unknown or refused switch, or a malformed number.
    """
    if not isinstance(switches, str):
        raise TypeError(f"makeTetMesh: tetgen_params must be a TetGen switch string such as 'q1.3/10O8/7AC', "
                        f"got {type(switches).__name__}")
    text = switches.lstrip("-")
    options = {"quality": False, "keep_input_surface": False}
    letters = set()
    pos = 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if not m:
            raise ValueError(f"makeTetMesh: cannot read the TetGen switches {switches!r} at {text[pos:]!r} "
                             "(expected a switch letter)")
        letter, first, second = m.groups()
        pos = m.end()
        letters.add(letter)
        if letter in _REFUSED:
            raise _refuse(letter, switches, _REFUSED[letter])
        if letter == "q":
            options.update(quality=True, max_radius_edge_ratio=float(first) if first else 2.0,
                           min_dihedral_angle=float(second) if second else 0.0)
        elif letter == "a":
            if first:
                options["max_volume"] = float(first)
        elif letter == "O":
            options["optimization_level"] = int(float(first)) if first else 2
            if second and int(float(second)) != 7:
                # TetOptions has no field for the operation types; TetGen reads a later O over ours.
                options["extra_switches"] = f"O{options['optimization_level']}/{int(float(second))}"
        elif letter == "Y":
            options["keep_input_surface"] = True
        elif letter == "T":
            if not first:
                raise _refuse(letter, switches, "T needs a tolerance, e.g. T1e-8")
            options["epsilon"] = float(first)
        elif letter == "V":
            options["quiet"] = False
        elif letter in _IMPLIED:
            pass
        else:
            raise ValueError(f"makeTetMesh: unknown TetGen switch '{letter}' in {switches!r}")
        if (first or second) and letter not in "qaOT":
            raise ValueError(f"makeTetMesh: TetGen switch '{letter}' in {switches!r} takes no number")
    return options, letters
