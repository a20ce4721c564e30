"""Esc in a real Blender window: the conditioning operators and Tetrahedralize run modal from a
button (INVOKE_DEFAULT) and a real Escape key press (xdotool, XTEST) cancels them.

Each test starts tools/blender/live_window.py in Blender under xvfb-run; the script asserts
nothing itself but writes what it saw (operator results, sha256 of the mesh before and after,
objects, status line) to a JSON file that these tests check. Expected values are independent of
the code under test: "unchanged" is the digest taken before the run, "equal to pygamer" is
pygamer's own call on the same arrays inside the same Blender."""
import json
import os
import pathlib
import shutil
import signal
import subprocess

import pytest

import blender_under_test

SOURCE = pathlib.Path(os.environ.get("GAMER_SOURCE_DIR", pathlib.Path(__file__).parents[2]))
SCRIPT = SOURCE / "tools" / "blender" / "live_window.py"
TOOLS = {"blender": blender_under_test.BLENDER,
         **{name: shutil.which(name) for name in ("xvfb-run", "xdotool")}}
pytestmark = [pytest.mark.blender,
              pytest.mark.skipif(blender_under_test.IS_MODULE, reason=blender_under_test.NO_WINDOW),
              pytest.mark.skipif(not all(TOOLS.values()),
                                 reason=f"needs {', '.join(n for n, p in TOOLS.items() if not p)}")]


def live(scenario, tmp_path):
    out = tmp_path / f"{scenario}.json"
    env = dict(os.environ, GAMER_SOURCE_DIR=str(SOURCE))
    # Its own process group, so a timeout stops xvfb-run, Xvfb and Blender together.
    proc = subprocess.Popen([TOOLS["xvfb-run"], "-a", "-s", "-screen 0 1280x800x24", TOOLS["blender"],
                             "--factory-startup", "-P", str(SCRIPT), "--", scenario, str(out)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
                            start_new_session=True)
    try:
        stdout, stderr = proc.communicate(timeout=240)
    except subprocess.TimeoutExpired:
        os.killpg(proc.pid, signal.SIGKILL)
        stdout, stderr = proc.communicate()
    assert out.exists(), f"no result from the live Blender run:\n{stdout[-3000:]}\n{stderr[-3000:]}"
    result = json.loads(out.read_text())
    assert result["errors"] == [], result["errors"]
    return result, stdout


def test_escape_cancels_smooth_and_leaves_the_mesh_byte_identical(tmp_path):
    res, _ = live("smooth_cancel", tmp_path)
    assert res["invoke"] == ["RUNNING_MODAL"]          # the button path runs modal
    assert res["before"]["faces"] == 20480
    assert res["escape_sent_at_fraction"] < 0.5        # Esc came while the 1000 iterations ran
    assert "Smooth 'sphere': smooth_surface: iteration" in res["status_line"]
    assert "Esc or right-click cancels" in res["status_line"]
    assert res["status_bar_replaced"] and res["status_bar_restored"]
    assert res["modal_results"][-1] == ["CANCELLED"]
    assert all(r == ["RUNNING_MODAL"] for r in res["modal_results"][:-1])
    assert res["after"] == res["before"]               # coordinates, faces, markers: same sha256
    assert res["last_operator"] is None                # a cancelled run is not in the redo panel


def test_escape_cancels_tetrahedralize_and_adds_nothing(tmp_path):
    res, _ = live("tet_cancel", tmp_path)
    assert res["invoke"] == ["RUNNING_MODAL"]
    assert res["tet_formats"] and res["files"] == []   # a format was chosen, nothing written
    assert res["modal_results"][-1] == ["CANCELLED"]
    assert res["status"] == "cancelled; nothing was changed" and res["status_error"]
    assert res["objects_after"] == res["objects_before"]            # no boundary object
    assert res["collections_after"] == res["collections_before"]    # no result collection
    assert res["after"] == res["before"]
    assert res["child_processes"] == []                # the TetGen child was stopped and reaped
    assert res["status_bar_restored"]


def test_modal_smooth_to_the_end_equals_pygamer_and_undo_redo_work(tmp_path):
    res, stdout = live("smooth_finish", tmp_path)
    assert res["invoke"] == ["RUNNING_MODAL"]
    assert res["modal_results"][-1] == ["FINISHED"]
    assert res["modal_equals_pygamer"]
    assert res["last_operator"] == "GAMER_OT_smooth_surface"   # registered: the redo panel shows it
    assert res["after_undo"] == res["before"]
    assert res["redo_equals_modal"]
    assert res["status_bar_restored"]
    assert "Info: Smooth 'sphere': 10242 -> 10242 vertices" in stdout


def test_redo_panel_after_a_modal_run_re_executes_like_pygamer(tmp_path):
    res, _ = live("smooth_redo_panel", tmp_path)
    assert res["modal_results"][-1] == ["FINISHED"] and res["modal_equals_pygamer"]
    assert res["redo_panel"] == ["FINISHED"]
    assert res["redo_panel_equals_pygamer"]            # 12 iterations, as edited in the panel


def test_loading_a_file_during_a_modal_run_stops_the_worker(tmp_path):
    res, _ = live("smooth_file_load", tmp_path)
    assert res["invoke"] == ["RUNNING_MODAL"]
    assert res["workers_before"] == ["gamer Smooth 'sphere'"]
    assert res["workers_after"] == []                  # cancel() joined the worker
    assert res["job_cancelled"] and res["job_error"] == "Cancelled"
    assert res["status_bar_restored"]
    assert "sphere" not in res["objects_after"]        # the new file, nothing written into it
    assert res["modal_results"] == [] or res["modal_results"][-1] == ["RUNNING_MODAL"]
