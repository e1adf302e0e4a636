"""laserseq: processing-order planning for remote laser cells (robot + two-mirror scanner).

The C++ library through pybind11 (the extension ``laserseq._laserseq``): ``plan`` (no arguments: the
built-in reference workpiece plateaus38, as ``laserseq plan`` plans it), ``check``, the cell, contour and
plan files, the kinematics of a cell (``System``, ``Scanner``), and metrics, samplers and progress
callbacks written in Python. docs/design.md, "Python bindings", says how threads and exceptions go.

    import laserseq
    r = laserseq.plan(seed=1, samples=30)
    print(r.status, r.metrics["cycle_time"], r.order)
    assert r.check().ok
"""

from ._laserseq import (  # noqa: F401
    Cancel,
    Cell,
    CheckReport,
    Contour,
    Error,
    Move,
    Plan,
    PlanResult,
    RedundancyLimits,
    Scanner,
    System,
    Task,
    check,
    default_cell,
    example,
    format_contours,
    make_system,
    parse_cell,
    parse_contours,
    parse_plan,
    plan,
    read_cell,
    read_contours,
    read_plan,
    write_cell,
    write_contours,
)

__version__ = "0.1.0"


def metric(name=None, symmetric=False, monotone=False):
    """Declares a Python reconfiguration metric m(a, b) -> float (a, b: (9,) float64 arrays) for plan().

    symmetric: m(a, b) == m(b, a) (the E-GTSP is built symmetric); monotone: m depends only on the
    per-joint distances |b_j - a_j| and never decreases when one grows (the planner then bounds its penalty
    from the joint ranges, instead of calling m for every exit x entry pair). Both are promises, as the C++
    metric's kSymmetric and kMonotone are.
    """

    def declare(fn):
        fn.name = name or getattr(fn, "__name__", "python metric")
        fn.symmetric = bool(symmetric)
        fn.monotone = bool(monotone)
        return fn

    return declare
