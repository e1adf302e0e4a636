# Bad input gives a Python exception with the library's message (laserseq.Error, naming the file, the field,
# the contour and point).
import math

import laserseq
import numpy as np
import pytest


def test_malformed_cell_file(tmp_path):
    f = tmp_path / "broken-cell.json"
    f.write_text('{"format": "laserseq/cell", "version": 1, "robot": ')
    with pytest.raises(laserseq.Error, match="broken-cell.json"):
        laserseq.read_cell(f)


def test_wrong_format(tmp_path):
    f = tmp_path / "plan.json"
    f.write_text('{"format": "laserseq/contours", "version": 1, "contours": []}')
    with pytest.raises(laserseq.Error, match="plan.json.*format"):
        laserseq.read_plan(f)


def test_nan_in_a_contour_file():
    contours, _ = laserseq.example("sheet")
    text = laserseq.format_contours(contours[:1])
    import json
    doc = json.loads(text)
    doc["contours"][0]["points"][1][0] = "NaN"
    with pytest.raises(laserseq.Error, match="nan-contours"):
        laserseq.parse_contours(json.dumps(doc), "nan-contours")


def test_nan_point_in_a_contour():
    points = np.array([[0.0, 0.0, 0.0], [0.1, math.nan, 0.0], [0.2, 0.0, 0.0]])
    with pytest.raises(laserseq.Error, match=r"contour \"c-nan\".*point 1"):
        laserseq.Contour("c-nan", points, np.array([0.0, 0.0, 1.0]))


def test_options_out_of_range():
    with pytest.raises(laserseq.Error, match="samples_per_point"):
        laserseq.plan(samples=0)
    with pytest.raises(laserseq.Error, match="max_draws_per_point"):
        laserseq.plan(samples=50, max_draws=10)
    with pytest.raises(ValueError, match="both contours and cell"):
        laserseq.plan(contours=[])
    with pytest.raises(ValueError, match="metric"):
        laserseq.plan(metric="fastest")


def test_missing_file(tmp_path):
    with pytest.raises(laserseq.Error, match="no-such-cell.json"):
        laserseq.read_cell(tmp_path / "no-such-cell.json")


def test_nan_configuration_is_not_a_crash():
    system = laserseq.System(laserseq.default_cell())
    spot = system.forward(np.full(9, math.nan))
    assert np.isnan(spot).any()
    with pytest.raises(laserseq.Error, match="finite"):
        system.inverse(spot, np.zeros(3))


def test_points_far_closer_than_the_trajectory_step_are_refused():
    # A circle of 200 mm with 100,000 points: 6.3 µm apart, more than 100× closer than the 1 mm step.
    t = np.linspace(0, 2 * np.pi, 100001)[:-1]
    points = np.stack([0.1 * np.cos(t), 0.1 * np.sin(t), np.zeros_like(t)], axis=1)
    dense = laserseq.Contour("dense", points, np.tile([0.0, 0.0, 1.0], (len(t), 1)), closed=True)
    _, cell = laserseq.example("sheet")
    with pytest.raises(laserseq.Error, match=r"contour \"dense\": .* µm apart on average.*resolution="):
        laserseq.plan([dense], cell)
