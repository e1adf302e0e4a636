# The cell, contour and plan files through the bindings: write, read back, plan from paths, check from paths.
import laserseq
import numpy as np
import pytest
from conftest import QUICK


def test_round_trips_and_a_plan_from_files(tmp_path, sheet):
    contours, cell = sheet
    laserseq.write_contours(tmp_path / "contours.json", contours)
    laserseq.write_cell(tmp_path / "cell.json", cell)
    back = laserseq.read_contours(tmp_path / "contours.json")
    assert [c.id for c in back] == [c.id for c in contours]
    for a, b in zip(back, contours):
        assert a.closed == b.closed
        np.testing.assert_allclose(a.points, b.points, atol=1e-12)
    cell2 = laserseq.read_cell(str(tmp_path / "cell.json"))
    assert cell2.name == cell.name
    for name in ("lower", "upper", "max_velocity"):
        np.testing.assert_allclose(getattr(laserseq.System(cell2), name), getattr(laserseq.System(cell), name),
                                   rtol=1e-12)
    np.testing.assert_allclose(laserseq.System(laserseq.parse_cell(cell.to_json(unit="m"))).base,
                               laserseq.System(cell).base, atol=1e-12)

    r = laserseq.plan(tmp_path / "contours.json", tmp_path / "cell.json", **QUICK)
    assert r.ok, r.message
    r.write(tmp_path / "plan.json", unit="m")
    plan = laserseq.read_plan(tmp_path / "plan.json")
    # The plan records its contour file, as the tool's does: `laserseq check PLAN` finds it.
    import os, subprocess
    if os.environ.get("LASERSEQ_TOOL"):
        out = subprocess.run([os.environ["LASERSEQ_TOOL"], "check", str(tmp_path / "plan.json")], capture_output=True,
                             text=True)
        assert out.returncode == 0, out.stdout + out.stderr
    assert plan.joints == ["a1", "a2", "a3", "a4", "a5", "a6", "phi1", "phi2", "delta"]
    assert [t.contour for t in plan.sequence] == r.order
    assert len(plan.intertask) == len(r.order) - 1
    report = laserseq.check(plan, tmp_path / "contours.json", tmp_path / "cell.json")
    assert report.ok, report.summary()
    assert report.tasks == len(r.order)
    # A plan moved off its contours fails the check, with violations named.
    other, _ = laserseq.example("walls")
    bad = laserseq.check(plan, other, cell)
    assert not bad.ok and bad.violations
    assert {"kind", "what", "task", "sample", "intertask"} <= set(bad.violations[0])
    text = plan.to_json()
    assert laserseq.parse_plan(text).metrics == pytest.approx(plan.metrics)


def test_entry_choice_from_files(tmp_path, sheet):
    # Step 4b through the bindings: its summary, a checked plan, a bad option named.
    contours, cell = sheet
    laserseq.write_contours(tmp_path / "contours.json", contours)
    laserseq.write_cell(tmp_path / "cell.json", cell)
    options = dict(QUICK, seed=3, refine=0, entry_rounds=1, entry_alternatives=4)
    r = laserseq.plan(tmp_path / "contours.json", tmp_path / "cell.json", **options)
    assert r.ok, r.message
    assert r.entry_choice["rounds"] == 1
    assert r.entry_choice["tried"] > 0
    assert r.entry_choice["after"] <= r.entry_choice["before"]
    assert r.check().ok
    with pytest.raises(laserseq.Error, match="entry_choice: alternatives"):
        laserseq.plan(tmp_path / "contours.json", tmp_path / "cell.json", **dict(options, entry_alternatives=65))
    # Both modes: the joint one reports the entry points of its last E-GTSP, the greedy one none.
    for mode in ("joint", "greedy"):
        m = laserseq.plan(tmp_path / "contours.json", tmp_path / "cell.json", **dict(options, entry_mode=mode))
        assert m.ok, m.message
        assert (m.entry_choice["candidates"] > 0) == (mode == "joint")
        assert m.entry_choice["after"] <= m.entry_choice["before"]
        assert m.check().ok
    with pytest.raises(ValueError, match="entry_mode"):
        laserseq.plan(contours, cell, **dict(options, entry_mode="both"))
    # The alternatives connected together: the pieces counted, the plan checked.
    shared = laserseq.plan(tmp_path / "contours.json", tmp_path / "cell.json", **dict(options, entry_ladders="shared"))
    assert shared.ok, shared.message
    assert shared.entry_choice["pieces"] > 0
    assert m.entry_choice["pieces"] == 0
    assert shared.check().ok
    with pytest.raises(ValueError, match="entry_ladders"):
        laserseq.plan(contours, cell, **dict(options, entry_ladders="some"))


def test_runs_keep_the_best(sheet):
    # Several runs through the bindings: each listed, the best kept, that run's single plan, a bad value named.
    contours, cell = sheet
    options = dict(QUICK, seed=3, refine=0)
    r = laserseq.plan(contours, cell, runs=3, **options)
    assert r.ok, r.message
    assert len(r.runs) == 3 and r.runs[0]["seed"] == 3
    costs = [run["cost"] for run in r.runs]
    assert r.runs[r.chosen_run]["cost"] == min(costs)
    alone = laserseq.plan(contours, cell, **dict(options, seed=r.runs[r.chosen_run]["seed"]))
    assert alone.runs == [] and alone.order == r.order
    assert r.check().ok
    with pytest.raises(laserseq.Error, match="runs must lie in"):
        laserseq.plan(contours, cell, runs=65, **options)
    # The pool: after the same runs, kept only where better; one run has nothing to pool.
    pooled = laserseq.plan(contours, cell, runs=3, pool=True, **options)
    assert pooled.ok, pooled.message
    assert [run["cost"] for run in pooled.runs[:3]] == costs and pooled.runs[3]["pooled"]
    assert not any(run["pooled"] for run in pooled.runs[:3])
    assert pooled.runs[pooled.chosen_run]["cost"] == min(costs + [pooled.runs[3]["cost"]])
    assert pooled.check().ok
    assert pooled.pool["configurations"] > 0 and pooled.pool["contours"] > 0
    with pytest.raises(laserseq.Error, match="pool_runs needs runs"):
        laserseq.plan(contours, cell, pool=True, **options)
