"""sim.simulate_constant: the step response without a loop over time steps, equal to sim.simulate."""

import numpy as np
import pytest

from course_lib import models, sim

pytestmark = pytest.mark.unit


@pytest.mark.parametrize("points", [2, 3, 64, 801, 1000])
def test_equals_simulate_for_a_step_from_any_start(points):
    plant = models.elastic_joint()
    A, B = plant.A, plant.B
    K = np.array([[-0.696037, 0.0264752, 2.11025, 0.0389741]])
    C = np.vstack([np.eye(4)[[0, 2]], -K])
    D = [[0.0], [0.0], [1.414]]
    t = sim.time_grid(0.4, points)
    x0 = [0.05, -1.0, 0.02, 3.0]
    expected = sim.simulate(A - B @ K, 1.414 * B, C, D, t, np.ones(t.size), x0=x0)
    got = sim.simulate_constant(A - B @ K, 1.414 * B, C, D, t, x0=x0)
    assert got.shape == expected.shape
    np.testing.assert_allclose(got, expected, rtol=1e-9, atol=1e-12)


def test_several_inputs_and_an_integrator():
    A = np.array([[0.0, 1.0], [0.0, -2.0]])
    B = np.array([[0.0, 1.0], [1.0, 0.0]])
    t = sim.time_grid(3.0, 301)
    u = [2.0, -0.5]
    expected = sim.simulate(A, B, np.eye(2), np.zeros((2, 2)), t, np.tile(np.array(u)[:, None], t.size))
    np.testing.assert_allclose(sim.simulate_constant(A, B, np.eye(2), np.zeros((2, 2)), t, u), expected,
                               rtol=1e-9, atol=1e-12)


def test_an_unstable_system_turns_nan_from_where_it_leaves_the_bound_without_warnings():
    t = sim.time_grid(10.0, 1001)
    with np.errstate(all="raise"):
        y = sim.simulate_constant([[5.0]], [[1.0]], [[1.0]], [[0.0]], t)[0]
    expected = sim.simulate([[5.0]], [[1.0]], [[1.0]], [[0.0]], t, np.ones(t.size))[0]
    assert np.isnan(y[-1]) and np.isfinite(y[0])
    np.testing.assert_array_equal(np.isnan(y), np.isnan(expected))


def test_rejects_a_grid_that_is_not_uniform():
    with pytest.raises(ValueError, match="uniform"):
        sim.simulate_constant([[-1.0]], [[1.0]], [[1.0]], [[0.0]], [0.0, 0.1, 0.3])
