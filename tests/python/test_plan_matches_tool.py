# laserseq.plan() with no input plans the built-in plateaus38 as `laserseq plan` does: the same seed and
# options give the same plan (sequence, entry points, configurations, the plan file's metrics).
import os
import subprocess

import laserseq
import numpy as np
import pytest

SAMPLES = 30  # fewer than the default 100 to keep the test short; both sides use the same


def test_plan_equals_the_tools(tmp_path):
    tool = os.environ.get("LASERSEQ_TOOL")
    assert tool, "LASERSEQ_TOOL (the built laserseq tool) is not set"
    out = tmp_path / "plan.json"
    run = subprocess.run([tool, "plan", "-q", "--seed", "1", "--samples", str(SAMPLES), "--out", str(out), "--svg", ""],
                         cwd=tmp_path, capture_output=True, text=True)
    assert run.returncode == 0, run.stderr + run.stdout
    expected = laserseq.read_plan(out)

    r = laserseq.plan(seed=1, samples=SAMPLES)
    assert r.ok, r.message
    assert r.status == "ok"
    assert r.order == [t.contour for t in expected.sequence]
    assert len(r.order) == 38
    for got, want in zip(r.sequence, expected.sequence):
        assert got.direction == want.direction
        assert got.entry_sigma == pytest.approx(want.entry_sigma, abs=1e-12)
        np.testing.assert_allclose(got.entry, want.entry, rtol=0, atol=1e-9)
        np.testing.assert_allclose(got.exit, want.exit, rtol=0, atol=1e-9)
        assert got.trajectory.shape == want.trajectory.shape
    # The plan file's metric names, and the same values.
    assert set(r.metrics) == set(expected.metrics)
    for key in ("objective", "process_time", "intertask_time", "reconfiguration_time", "intertask_share",
                "flange_travel", "intertask_flange_travel", "cycle_time"):
        assert r.metrics[key] == pytest.approx(expected.metrics[key], rel=1e-12), key
    assert r.objective_metric == expected.objective_metric
    assert r.skipped == [] and r.complete
    # Step 4c ran (2 rounds by default, as the tool's) and did not make the search's tour worse.
    assert r.refinement["rounds"] >= 1
    assert r.refinement["after"] <= r.refinement["before"]

    # Its plan file reads back as the same plan, and the checker passes it.
    mine = tmp_path / "mine.json"
    r.write(mine)
    again = laserseq.read_plan(mine)
    assert [t.contour for t in again.sequence] == r.order
    assert again.metrics == pytest.approx(r.metrics, rel=1e-12)
    report = r.check()
    assert report.ok, report.summary()
    assert laserseq.check(expected).ok  # a read plan of plateaus38 (no inputs: the built-in workpiece)
