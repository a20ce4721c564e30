"""background_job.Job: what the worker thread reports and what the status bar shows. The modal
path itself (timer, Esc) needs a real window: tests/python/test_blender_live_window.py."""
import threading

from blendgamer.background_job import BAR_CELLS, Job


def test_progress_stores_clamped_numbers_calls_on_progress_and_returns_false_once_cancelled():
    seen = []
    job = Job("Smooth 'a'", None)
    job.on_progress = seen.append
    assert job.progress(0.25, "iteration 1 of 4") is True
    assert (job.fraction, job.message) == (0.25, "iteration 1 of 4")
    assert job.progress(1.5, "done") is True and job.fraction == 1.0   # clamped to [0, 1]
    assert job.progress(-1, "x") is True and job.fraction == 0.0
    job.cancel = True
    assert job.progress(0.5, "iteration 2 of 4") is False
    assert seen == [0.25, 1.0, 0.0, 0.5]


def test_run_keeps_the_result_or_the_exception_for_the_main_thread():
    ok = Job("a", lambda progress: (progress(0.5, "half"), 42)[1])
    t = threading.Thread(target=ok.run)
    t.start()
    t.join(10)
    assert (ok.result, ok.error, ok.fraction) == (42, None, 0.5)
    bad = Job("b", lambda progress: 1 / 0)
    bad.run()
    assert bad.result is None and isinstance(bad.error, ZeroDivisionError)


def test_status_line_shows_stage_bar_percent_and_how_to_cancel():
    job = Job("Smooth 'sphere'", None)
    job.progress(0.5, "smooth_surface: iteration 30 of 60")
    half = BAR_CELLS // 2
    assert job.status_line() == ("Smooth 'sphere': smooth_surface: iteration 30 of 60  "
                                 + "\u2588" * half + "\u2591" * (BAR_CELLS - half)
                                 + " 50%  (Esc or right-click cancels)")
    job.cancel = True
    assert job.status_line() == "Smooth 'sphere': cancelling..."
