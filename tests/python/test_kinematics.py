# The kinematics of a cell through the bindings: forward → inverse → forward round trips of the 9-DOF system,
# and the scanner's closed-form inverse.
import laserseq
import numpy as np
import pytest


@pytest.fixture(scope="module")
def system():
    return laserseq.System(laserseq.default_cell())


def random_configs(system, n, seed=7):
    rng = np.random.default_rng(seed)
    lo, hi = system.lower, system.upper
    # Keep clear of the widest joints' ±2π copies and the scanner's range ends.
    span = np.minimum(hi - lo, 2 * np.pi * 0.9)
    mid = 0.5 * (lo + hi)
    return mid + (rng.random((n, 9)) - 0.5) * span * 0.9


def test_forward_inverse_forward(system):
    assert system.dof == 9
    assert system.joint_names == ["a1", "a2", "a3", "a4", "a5", "a6", "phi1", "phi2", "delta"]
    qs = random_configs(system, 50)
    spots = system.forward(qs)
    assert spots.shape == (50, 4, 4)
    for q, spot in zip(qs, spots):
        np.testing.assert_allclose(system.forward(q), spot, atol=1e-12)
        solutions = system.inverse(spot, q[6:])
        assert solutions.ndim == 2 and solutions.shape[1] == 9 and len(solutions) >= 1
        # Every solution puts the spot frame on the target …
        for s in solutions:
            np.testing.assert_allclose(system.forward(s), spot, atol=1e-9)
            np.testing.assert_array_equal(s[6:], q[6:])
        # … and one of them is the configuration we started from (modulo full turns).
        diff = np.angle(np.exp(1j * (solutions[:, :6] - q[:6])))
        assert np.min(np.max(np.abs(diff), axis=1)) < 1e-8


def test_flange_and_scanner(system):
    q = random_configs(system, 1, seed=3)[0]
    flange = system.flange(q)
    scanner = system.scanner
    beam = scanner.beam(q[6:])
    np.testing.assert_allclose(flange @ beam, system.forward(q), atol=1e-12)
    # The scanner's inverse: the focus point in the head frame back to the joints.
    focus = scanner.head_beam(q[6:])[:3, 3]
    np.testing.assert_allclose(scanner.solve(focus), q[6:], atol=1e-10)
    assert scanner.status(focus) == "ok"
    assert scanner.solve(np.array([0.0, 0.0, -1.0])) is None  # behind the head
    assert scanner.status(np.array([0.0, 0.0, -1.0])) != "ok"
    # A kerf frame (z out of the material) facing the beam (z into it): perpendicular incidence.
    kerf = system.forward(q) @ np.diag([1.0, -1.0, -1.0, 1.0])
    travel, work, rotation = system.incidence(q, kerf)
    assert abs(travel) < 1e-9 and abs(work) < 1e-9


def test_bad_shapes(system):
    with pytest.raises(ValueError, match="expected 9 values"):
        system.forward(np.zeros(8))
    with pytest.raises(ValueError, match="4×4"):
        system.inverse(np.eye(3), np.zeros(3))
