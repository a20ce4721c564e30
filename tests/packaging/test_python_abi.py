"""blendgamer/python_abi.py: which Blender releases run a Python, the extension bounds derived from
it, and the message the GAMer tab shows when the legacy zip's module does not fit."""
import pytest

from conftest import package_addon

abi = package_addon.python_abi     # the same file the add-on imports


def test_blender_range_is_where_blender_changed_python():
    assert abi.blender_range((3, 11)) == ((4, 1, 0), (5, 1, 0))
    assert abi.blender_range((3, 10)) == ((3, 1, 0), (4, 1, 0))
    assert abi.blender_range((3, 13)) == ((5, 1, 0), None)
    with pytest.raises(ValueError, match=r"no Blender release runs Python 3\.12"):
        abi.blender_range((3, 12))


def test_extension_bounds_start_at_4_2_and_end_before_the_next_python():
    # max is exclusive in Blender's manifest: 5.1.0 (Python 3.13) is refused, 5.0.x accepted.
    assert abi.extension_bounds((3, 11)) == ("4.2.0", "5.1.0")
    assert abi.extension_bounds((3, 13)) == ("5.1.0", None)
    with pytest.raises(ValueError):
        abi.extension_bounds((3, 10))   # no Blender with extensions runs 3.10


def test_module_python_reads_the_cpython_tag():
    assert abi.module_python("_core.cpython-311-x86_64-linux-gnu.so") == (3, 11)
    assert abi.module_python("_core.cpython-313-x86_64-linux-gnu.so") == (3, 13)
    assert abi.module_python("_core.so") is None
    assert abi.module_python("_core.abi3.so") is None


def test_mismatch_message_names_both_pythons_and_the_download_that_fits():
    assert abi.mismatch_message((4, 5, 3), (3, 11, 9), (3, 11)) is None
    old = abi.mismatch_message((3, 6, 0), (3, 10, 8), (3, 11))
    assert "Blender 3.6.0 runs Python 3.10" in old
    assert "built for Python 3.11 (Blender 4.1 to 5.0)" in old
    assert "add-on zip built for Python 3.10 (blendgamer-...-py310.zip)" in old
    new = abi.mismatch_message((5, 1, 0), (3, 13, 1), (3, 11))
    assert "Blender 5.1.0 runs Python 3.13" in new and "built for Python 3.11" in new
    assert "extension built for Python 3.13 (blendgamer-...-py313-extension.zip" in new
