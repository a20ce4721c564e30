import pygamer


def test_error_hierarchy():
    assert issubclass(pygamer.FileError, pygamer.MeshError)
    assert issubclass(pygamer.FileError, OSError)
