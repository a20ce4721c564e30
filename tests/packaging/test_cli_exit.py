"""tools/cli_exit.py, the end of package_addon.py and tools/build_wheel.py: an expected failure is
one error line and exit status 1, anything else keeps its traceback."""
import importlib.util
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR

_spec = importlib.util.spec_from_file_location("cli_exit", SOURCE_DIR / "tools" / "cli_exit.py")
cli_exit = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(cli_exit)


class Expected(Exception):
    pass


def test_success_is_status_0_and_prints_nothing_of_its_own(capsys):
    assert cli_exit.exit_status("prog.py", Expected, lambda: print("work done")) == 0
    assert capsys.readouterr() == ("work done\n", "")


def test_an_expected_failure_is_one_error_line_on_stderr_and_status_1(capsys):
    def fail():
        raise Expected("the wheel is missing")
    assert cli_exit.exit_status("prog.py", Expected, fail) == 1
    assert capsys.readouterr() == ("", "prog.py: error: the wheel is missing\n")


def test_any_other_exception_is_not_caught():
    def bug():
        raise KeyError("bug")
    with pytest.raises(KeyError):
        cli_exit.exit_status("prog.py", Expected, bug)


def test_build_wheel_names_an_interpreter_it_cannot_start(tmp_path):
    """--python is run first; one that does not exist is the one-line error, not a traceback."""
    missing = tmp_path / "no-python"
    command = [sys.executable, str(SOURCE_DIR / "tools" / "build_wheel.py"), "--source", str(SOURCE_DIR),
               "--output", str(tmp_path / "out"), "--plat", "manylinux_2_34_x86_64", "--python", str(missing)]
    done = subprocess.run(command, capture_output=True, text=True)
    assert (done.returncode, done.stdout) == (1, "")
    assert done.stderr == f"build_wheel.py: error: cannot run {missing}: No such file or directory\n"
