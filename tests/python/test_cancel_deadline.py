# Cancelling (from a callback, from another Python thread) and the deadline; the GIL is released while the
# planner runs, so other Python threads run meanwhile.
import threading
import time

import laserseq
from conftest import QUICK


def test_cancel_from_the_progress_callback(sheet):
    contours, cell = sheet
    cancel = laserseq.Cancel()

    def progress(step, done, total, detail):
        if step == "connectivity":
            cancel.cancel()

    r = laserseq.plan(contours, cell, cancel=cancel, progress=progress, **QUICK)
    assert cancel.cancelled
    assert r.status == "cancelled", r.message
    assert r.interrupted_in == "connectivity"
    assert not r.ok


def test_cancel_from_another_thread_while_python_runs():
    cancel = laserseq.Cancel()
    ticks = [0]
    stop = threading.Event()

    def count():  # runs only if plan() released the GIL
        while not stop.is_set():
            ticks[0] += 1
            time.sleep(0.001)

    counter = threading.Thread(target=count)
    counter.start()
    timer = threading.Timer(0.5, cancel.cancel)
    timer.start()
    t0 = time.monotonic()
    r = laserseq.plan(cancel=cancel)  # plateaus38 at the defaults: several seconds
    elapsed = time.monotonic() - t0
    stop.set()
    counter.join()
    timer.join()
    assert r.status == "cancelled", r.message
    assert elapsed < 4.0
    assert ticks[0] > 50  # the other thread ran while the planner did
    if r.has_plan:
        assert r.check().ok


def test_deadline():
    t0 = time.monotonic()
    r = laserseq.plan(deadline=1.0)
    elapsed = time.monotonic() - t0
    assert r.status == "deadline", r.message
    assert r.interrupted_in is not None
    assert elapsed < 2.5
    if r.has_plan:
        assert not r.complete
        assert r.check().ok
