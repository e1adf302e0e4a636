# An exception raised by Python code inside the planner — a metric or a sampler on the worker threads, or the
# progress callback — comes back from plan() as that exception: its type, its message, its traceback.
import traceback

import laserseq
import numpy as np
import pytest
from conftest import QUICK


class Boom(Exception):
    pass


def raising_metric_after(n):
    calls = [0]

    def metric(a, b):
        calls[0] += 1
        if calls[0] > n:
            raise Boom("metric gave up after %d calls" % n)
        return float(np.max(np.abs(b - a)))

    metric.monotone = True
    return metric


def test_metric_exception_is_raised_from_plan(sheet):
    contours, cell = sheet
    with pytest.raises(Boom, match="metric gave up after 50 calls") as info:
        laserseq.plan(contours, cell, threads=2, metric=raising_metric_after(50), **QUICK)
    frames = "".join(traceback.format_tb(info.value.__traceback__))
    assert "in metric" in frames  # the traceback reaches into the Python metric


def test_metric_with_all_pairs_raising_on_workers(sheet):
    # Not monotone: the penalty bound calls it for every exit × entry pair, on both worker threads.
    contours, cell = sheet

    def metric(a, b):
        raise KeyError("no cost for this pair")

    with pytest.raises(KeyError, match="no cost for this pair"):
        laserseq.plan(contours, cell, threads=2, metric=metric, **QUICK)


def test_metric_returning_no_number(sheet):
    contours, cell = sheet
    with pytest.raises(TypeError):
        laserseq.plan(contours, cell, metric=lambda a, b: "fast", **QUICK)


class Uniform:
    def __init__(self, seed):
        self.rng = np.random.default_rng(seed)

    def next(self, limits):
        return limits.map_unit(self.rng.random(6))


def test_sampler_exception_is_raised_from_plan(sheet):
    contours, cell = sheet

    class Failing(Uniform):
        draws = 0

        def next(self, limits):
            Failing.draws += 1
            if Failing.draws > 100:
                raise ZeroDivisionError("sampler ran dry")
            return super().next(limits)

    with pytest.raises(ZeroDivisionError, match="sampler ran dry"):
        laserseq.plan(contours, cell, threads=2, sampler=Failing, **QUICK)


def test_sampler_factory_exception(sheet):
    contours, cell = sheet

    def factory(seed):
        raise Boom("no sampler for seed %d" % seed)

    with pytest.raises(Boom, match="no sampler for seed"):
        laserseq.plan(contours, cell, sampler=factory, **QUICK)


def test_sampler_returning_the_wrong_count(sheet):
    contours, cell = sheet

    class Short(Uniform):
        def next(self, limits):
            return [0.0, 0.0, 0.0]

    with pytest.raises(ValueError, match="returned 3 values; 6 expected"):
        laserseq.plan(contours, cell, sampler=Short, **QUICK)


def test_progress_exception_is_raised_from_plan(sheet):
    contours, cell = sheet
    seen = []

    def progress(step, done, total, detail):
        seen.append(step)
        if step == "connectivity":
            raise Boom("stop at " + step)

    with pytest.raises(Boom, match="stop at connectivity"):
        laserseq.plan(contours, cell, progress=progress, **QUICK)
    assert seen[0] == "entry points" and "configurations" in seen


def test_the_module_works_after_errors(sheet):
    contours, cell = sheet
    r = laserseq.plan(contours, cell, sampler=Uniform, **QUICK)
    assert r.ok, r.message
    assert r.check().ok


def test_metric_exception_in_a_later_run_or_the_pool(sheet):
    # runs= and pool=: the Python metric is called by run 1, run 2 and the pool (copies of the planner sharing
    # it); raised in run 2 or in the pool, it still comes back from plan().
    contours, cell = sheet
    options = dict(QUICK, threads=2, refine=1, runs=2, pool=True)
    calls = [0]

    def counting(a, b):
        calls[0] += 1
        return float(np.max(np.abs(b - a)))

    counting.monotone = True

    def count(**changes):
        calls[0] = 0
        r = laserseq.plan(contours, cell, metric=counting, **dict(options, **changes))
        assert r.ok, r.message
        return r, calls[0]

    _, in_run_1 = count(runs=1, pool=False)
    _, in_runs = count(pool=False)
    pooled, in_all = count()
    assert len(pooled.runs) == 3 and pooled.runs[2]["pooled"]
    assert pooled.check().ok
    assert in_run_1 < in_runs < in_all  # run 2 and the pool call it too
    for n in (in_run_1 + (in_runs - in_run_1) // 2, in_runs + (in_all - in_runs) // 2):  # run 2, the pool
        with pytest.raises(Boom, match="metric gave up after %d calls" % n):
            laserseq.plan(contours, cell, metric=raising_metric_after(n), **options)
