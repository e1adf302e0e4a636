# Shared by the Python tests (run by ctest: python/CMakeLists.txt sets PYTHONPATH to the build tree's
# package and LASERSEQ_TOOL to the built tool).
import laserseq
import pytest

# A quick plan of the sheet example (a few contours, every check of its cell): well under a second.
QUICK = dict(samples=12, entry_candidates=24, samples_per_layer=12)


@pytest.fixture(scope="session")
def sheet():
    """(contours, cell) of the built-in sheet example."""
    return laserseq.example("sheet")
