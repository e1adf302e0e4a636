# A URDF robot's cell through the bindings: read from its file (the URDF relative to the cell), from its text
# with a folder, planned and checked; a URDF that is not there names the cell and the field.
import os
import pathlib

import laserseq
import numpy as np
import pytest
from conftest import QUICK

SOURCE = pathlib.Path(__file__).resolve().parents[2]
CELL = SOURCE / "tests" / "data" / "urdf" / "irb2400_sheet_cell.json"
CONTOURS = SOURCE / "examples" / "sheet" / "contours.json"


def test_a_urdf_robots_cell_plans_and_checks():
    r = laserseq.plan(CONTOURS, CELL, seed=1, **QUICK)
    assert r.ok, r.message
    assert r.complete
    assert r.check().ok
    # From the cell's text, its URDF relative to the folder given.
    text = CELL.read_text()
    cell = laserseq.parse_cell(text, "irb2400.json", folder=CELL.parent)
    system = laserseq.System(cell)
    q = r.sequence[0].entry
    np.testing.assert_allclose(system.forward(q), laserseq.System(laserseq.read_cell(CELL)).forward(q), atol=0)
    # The IRB 2400's joint limits are its URDF's; a System is also made from the cell file's path.
    assert system.upper[0] == pytest.approx(3.1416)
    np.testing.assert_allclose(laserseq.System(CELL).forward(q), system.forward(q), atol=0)
    np.testing.assert_allclose(laserseq.System(str(CELL)).forward(q), system.forward(q), atol=0)


def test_a_missing_urdf_names_the_cell_and_the_field(tmp_path):
    text = CELL.read_text().replace("abb_irb2400.urdf", "nothere.urdf")
    with pytest.raises(laserseq.Error, match=r"x\.json: robot\.urdf: .*cannot open"):
        laserseq.parse_cell(text, "x.json", folder=CELL.parent)
    # Without a folder the URDF is looked for in the working directory.
    cwd = os.getcwd()
    try:
        os.chdir(tmp_path)
        with pytest.raises(laserseq.Error, match="robot.urdf"):
            laserseq.parse_cell(CELL.read_text(), "y.json")
    finally:
        os.chdir(cwd)
