"""One long pygamer call for an operator: synchronous from scripts, a worker thread from the UI.

An operator mixes in BackgroundOperator and implements

    start_job(context) -> Job, or an operator result ({'CANCELLED'}) when it cannot start
    finish_job(context, job) -> operator result; runs on the main thread once job.result or
                                job.error is set (job.error is pygamer.Cancelled after Esc)

execute (scripts, batch jobs, the redo panel) runs the job in the calling thread with Blender's
progress indicator. invoke (a button) starts the job in a worker thread and returns
RUNNING_MODAL; a window timer then pumps job.fraction / job.message into
window_manager.progress_update and the status bar, Esc or right-click sets job.cancel (the next
progress callback returns False, pygamer restores its mesh and raises pygamer.Cancelled), and when
the thread ends finish_job runs on the main thread. Both paths end in the same finish_job, so a
modal run and a scripted one give the same result, and redo (Blender undoes, then calls execute
with the stored properties) repeats it exactly.

The worker thread must not touch bpy: Job.work gets plain data (pygamer objects, numpy arrays,
numbers) read by start_job on the main thread. pygamer releases the GIL during its long calls, so
Blender keeps drawing while the worker runs. While the modal run lasts the operator takes every
event, so nothing can change or delete the data the job will write back.
"""
import threading

import bpy

# Event types that cancel a modal run (pressed).
CANCEL_EVENTS = {'ESC', 'RIGHTMOUSE'}
BAR_CELLS = 20


class Job:
    """work(progress) -> result, with progress(fraction, message) -> bool as pygamer wants it.

    progress only stores numbers (it runs in the worker thread), calls on_progress when set (the
    synchronous path moves the cursor progress from there), and returns False once cancel is set."""

    def __init__(self, title, work):
        self.title = title            # what the status bar names: "Smooth 'sphere'"
        self.work = work
        self.fraction, self.message = 0.0, "starting"
        self.cancel = False
        self.result = None
        self.error = None             # the exception work raised (pygamer.Cancelled after Esc)
        self.on_progress = None

    def progress(self, fraction, message):
        self.fraction, self.message = min(max(float(fraction), 0.0), 1.0), str(message)
        if self.on_progress is not None:
            self.on_progress(self.fraction)
        return not self.cancel

    def run(self):
        try:
            self.result = self.work(self.progress)
        except BaseException as exc:  # noqa: B902 - handed to finish_job on the main thread
            self.error = exc

    def status_line(self):
        """The status bar text of a modal run: title, stage, a bar, percent, how to cancel."""
        if self.cancel:
            return f"{self.title}: cancelling..."
        done = int(round(BAR_CELLS * self.fraction))
        bar = "\u2588" * done + "\u2591" * (BAR_CELLS - done)
        return (f"{self.title}: {self.message}  {bar} {100 * self.fraction:.0f}%  "
                "(Esc or right-click cancels)")


class BackgroundOperator:
    """execute / invoke / modal / cancel around start_job and finish_job (see the module text)."""
    timer_interval = 0.1  # seconds between progress updates of a modal run

    _job = None
    _thread = None
    _timer = None

    def start_job(self, context):
        raise NotImplementedError

    def finish_job(self, context, job):
        raise NotImplementedError

    def execute(self, context):
        job = self.start_job(context)
        if not isinstance(job, Job):
            return job
        wm = context.window_manager
        wm.progress_begin(0, 100)
        job.on_progress = lambda fraction: wm.progress_update(int(100 * fraction))
        try:
            job.run()
        finally:
            wm.progress_end()
        return self.finish_job(context, job)

    def invoke(self, context, event):
        # Blender calls invoke only with an event, so from a window (without one, as in
        # `blender -b`, it calls execute).
        job = self.start_job(context)
        if not isinstance(job, Job):
            return job
        self._job = job
        self._thread = threading.Thread(target=job.run, name=f"gamer {job.title}", daemon=True)
        wm = context.window_manager
        wm.progress_begin(0, 100)
        self._timer = wm.event_timer_add(self.timer_interval, window=context.window)
        wm.modal_handler_add(self)
        self._thread.start()
        self._show_status(context)
        return {'RUNNING_MODAL'}

    def modal(self, context, event):
        job = self._job
        if event.type in CANCEL_EVENTS and event.value == 'PRESS':
            job.cancel = True
        if event.type != 'TIMER':
            return {'RUNNING_MODAL'}  # every other event is taken: the scene stays as it was read
        context.window_manager.progress_update(int(100 * job.fraction))
        self._show_status(context)
        if self._thread.is_alive():
            return {'RUNNING_MODAL'}
        self._stop(context)
        result = self.finish_job(context, job)
        for area in context.screen.areas:
            area.tag_redraw()
        return result

    def cancel(self, context):
        """Blender ends the modal run (for example when a file is loaded): stop the worker, write
        nothing."""
        self._job.cancel = True
        self._thread.join()
        self._stop(context)

    def _show_status(self, context):
        job = self._job
        context.workspace.status_text_set(lambda header, _context: header.layout.label(
            text=job.status_line(), icon='SORTTIME'))

    def _stop(self, context):
        wm = context.window_manager
        wm.event_timer_remove(self._timer)
        wm.progress_end()
        # Also restores the status bar's own draw function, which _show_status replaced; on a
        # file load the context may have no workspace, and any workspace does that.
        workspace = context.workspace or next(iter(bpy.data.workspaces), None)
        if workspace is not None:
            workspace.status_text_set(None)
        self._job = self._thread = self._timer = None
