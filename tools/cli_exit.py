"""How the packaging programs (package_addon.py, tools/build_wheel.py) end: a failure they expect
is one line "<program>: error: <message>" on stderr and exit status 1, like argparse's report of a
bad command line; anything else is a bug and keeps its traceback. Standard library only, so
package_addon.py (/usr/bin/python3) and build_wheel.py (the tools venv) both load it."""
import sys


def exit_status(program, errors, run):
    """Calls run(); 0 when it returns, 1 after the error line when it raises one of errors."""
    try:
        run()
    except errors as e:
        print(f"{program}: error: {e}", file=sys.stderr)
        return 1
    return 0
