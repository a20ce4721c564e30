"""Wording shared by the operators' reports."""


def plural(n, word, many=None):
    """'1 face', '2 faces'; irregular plurals are given: plural(3, 'vertex', 'vertices')."""
    return f"{n} {word if n == 1 else (many or word + 's')}"
