# A metric and a sampler written in Python, through the planner with every check of the cell: the plans
# pass the independent checker, the objective is the Python metric's, and determinism holds (same seed,
# same plan, whatever the threads).
import laserseq
import numpy as np
import pytest
from conftest import QUICK


def per_joint_time(velocity):
    @laserseq.metric(name="python per-joint time", symmetric=True, monotone=True)
    def metric(a, b):
        return float(np.max(np.abs(b - a) / velocity))

    return metric


class Uniform:
    """Uniform q_PS from numpy's generator, seeded by the pipeline per point and per layer."""

    def __init__(self, seed):
        self.rng = np.random.default_rng(seed)

    def next(self, limits):
        return limits.map_unit(self.rng.random(6))


def test_python_metric_gives_the_builtin_plan(sheet):
    # The same operations as the built-in per-joint time: the same costs, so the same plan.
    contours, cell = sheet
    velocity = laserseq.System(cell).max_velocity
    builtin = laserseq.plan(contours, cell, metric="per-joint-time", threads=2, **QUICK)
    mine = laserseq.plan(contours, cell, metric=per_joint_time(velocity), threads=2, **QUICK)
    assert builtin.ok and mine.ok, (builtin.message, mine.message)
    assert mine.objective_metric == "python per-joint time"
    assert builtin.objective_metric == "per-joint time"
    assert mine.order == builtin.order
    assert mine.metrics["objective"] == pytest.approx(builtin.metrics["objective"], rel=1e-12)
    assert mine.metrics["cycle_time"] == pytest.approx(builtin.metrics["cycle_time"], rel=1e-12)
    assert mine.check().ok


def test_python_metric_charging_the_main_axes(sheet):
    # Not monotone-declared: the planner evaluates it for every exit × entry pair for its penalty.
    contours, cell = sheet
    velocity = laserseq.System(cell).max_velocity

    def surcharge(a, b):
        d = np.abs(b - a) / velocity
        return float(d.max() + 0.5 * d[:3].sum())

    surcharge.symmetric = True
    r = laserseq.plan(contours, cell, metric=surcharge, **QUICK)
    assert r.ok, r.message
    assert r.objective_metric == "surcharge"
    report = r.check()
    assert report.ok, report.summary()


def test_python_sampler_gives_a_checked_plan_independent_of_threads(sheet):
    contours, cell = sheet
    one = laserseq.plan(contours, cell, sampler=Uniform, threads=1, **QUICK)
    two = laserseq.plan(contours, cell, sampler=Uniform, threads=2, **QUICK)
    assert one.ok and two.ok, (one.message, two.message)
    assert one.order == two.order
    assert one.metrics == two.metrics
    assert one.check().ok


def test_python_metric_and_sampler_together(sheet):
    contours, cell = sheet
    velocity = laserseq.System(cell).max_velocity
    r = laserseq.plan(contours, cell, metric=per_joint_time(velocity), sampler=Uniform, threads=2, **QUICK)
    assert r.ok, r.message
    assert r.objective_metric == "python per-joint time"
    assert r.check().ok
    assert len(r.trajectories) == len(r.order)
    assert all(t.shape[1] == 9 and t.dtype == np.float64 for t in r.trajectories)


def test_sampler_sees_the_limits(sheet):
    contours, cell = sheet
    seen = []

    class Perpendicular(Uniform):
        def next(self, limits):
            if not seen:
                seen.append((limits.shape, limits.travel_min, limits.travel_max, tuple(limits.scanner_lower)))
            s = list(limits.map_unit(self.rng.random(6)))
            s[0] = s[1] = 0.0  # work and travel angle 0: the beam along the normal
            return s

    r = laserseq.plan(contours, cell, sampler=Perpendicular, **QUICK)
    assert r.ok, r.message
    shape, tmin, tmax, lower = seen[0]
    assert shape == "box" and tmin < 0 < tmax and len(lower) == 3
    assert r.check().ok
