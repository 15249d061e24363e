"""The two-time-scale form of the elastic joint and the composite (slow/fast) pole placement."""

import numpy as np
import pytest

from course_lib import design, models
from course_lib.design import singular_perturbation

PARAMETER_SETS = [dict(), dict(k=4.0), dict(Jl=0.0012), dict(Bl=0.015), dict(k=2.0, Bm=0.03, Jm=1e-3, Bl=0.01)]


def relative_pole_errors(composite):
    """Relative distance of each pole from the one asked for (both sorted the same way)."""
    got, asked = np.sort_complex(composite.poles), np.sort_complex(composite.intended_poles)
    return np.abs(got - asked) / np.abs(asked)


@pytest.mark.parametrize("params", PARAMETER_SETS)
@pytest.mark.parametrize("k1", [1.0, 10.0, 200.0])
def test_the_two_time_scale_form_is_the_elastic_joint_in_other_coordinates(params, k1):
    two_scale = design.elastic_joint_two_time_scale(**params, k1=k1)
    joint = models.elastic_joint(**params)
    T = two_scale.to_original
    A, B = two_scale.full
    np.testing.assert_allclose(T @ joint.A @ np.linalg.inv(T), A, atol=1e-9 * np.abs(A).max())
    np.testing.assert_allclose(T @ joint.B, B, atol=1e-9 * np.abs(B).max())


@pytest.mark.parametrize("params", PARAMETER_SETS)
def test_the_slow_subsystem_at_eps_zero_is_the_rigid_joint(params):
    p = dict(k=0.8, Bm=0.015, Jm=4e-4, Bl=0.0, Jl=4e-4) | params
    As, Bs = design.elastic_joint_two_time_scale(**params).reduced
    J, B = p["Jm"] + p["Jl"], p["Bm"] + p["Bl"]
    np.testing.assert_allclose(As, [[0.0, 1.0], [0.0, -B / J]], atol=1e-9)
    np.testing.assert_allclose(Bs, [[0.0], [1.0 / J]], rtol=1e-12)


@pytest.mark.parametrize("params", PARAMETER_SETS)
@pytest.mark.parametrize("slow, fast", [([-30.0, -30.0], [-45.0, -45.0]), ([-20.0, -35.0], [-40.0, -60.0]),
                                        ([-25 + 10j, -25 - 10j], [-50 + 20j, -50 - 20j])])
def test_the_exact_design_places_every_pole_where_it_was_asked(params, slow, fast):
    composite = design.composite_control(design.elastic_joint_two_time_scale(**params), slow, fast, "exact")
    # Double poles are sensitive: a relative error e of the gains moves them by about sqrt(e).
    assert relative_pole_errors(composite).max() < 1e-5
    slow_block = design.singular_perturbation._slow_matrices(composite.system, composite.L)
    np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(slow_block[0] + slow_block[1] @ composite.slow_gain)),
                               np.sort_complex(np.asarray(slow, dtype=complex)), atol=1e-6)


def test_the_approximate_designs_are_off_by_eps_and_by_eps_squared():
    """Order 1 misplaces the poles by O(eps), order 2 by O(eps^2).

    The spring stays the same; k1 ten times larger makes eps sqrt(10) times smaller, and the fast poles,
    asked for in tau = t / eps, lie that much further left in real time: the time scales separate more.
    """
    errors = {}
    for k1 in (1e3, 1e4):
        two_scale = design.elastic_joint_two_time_scale(k1=k1)
        for order in (1, 2):
            composite = design.composite_control(two_scale, [-20.0, -30.0], [-40.0, -50.0], order)
            errors[(k1, order)] = relative_pole_errors(composite).max()
    first_order_gain = errors[(1e3, 1)] / errors[(1e4, 1)]
    second_order_gain = errors[(1e3, 2)] / errors[(1e4, 2)]
    assert 2.0 < first_order_gain < 5.0
    assert 7.0 < second_order_gain < 14.0
    assert errors[(1e4, 2)] < errors[(1e4, 1)] / 10


def test_the_second_order_design_is_the_report_listing():
    """The report's Simnon listing SINGPPPL prints the gains of slow poles -30, -30 and fast -45, -45 (tau)."""
    composite = design.composite_control(design.elastic_joint_two_time_scale(k1=10.0), [-30, -30], [-45, -45])
    np.testing.assert_allclose(composite.gain[0], [-3.645, -0.290029, 18.4631, 0.485576], rtol=5e-6)


def test_the_gain_on_the_original_states_gives_the_same_closed_loop():
    two_scale = design.elastic_joint_two_time_scale(Bl=0.015, k1=20.0)
    composite = design.composite_control(two_scale, [-30.0, -30.0], [-45.0, -45.0])
    joint = models.elastic_joint(Bl=0.015)
    original = np.linalg.eigvals(joint.A + joint.B @ composite.original_gain)
    np.testing.assert_allclose(np.sort_complex(original), np.sort_complex(composite.poles), rtol=1e-9)


def test_the_slow_gain_tends_to_the_rigid_joint_design_as_the_spring_stiffens():
    As, Bs = np.array([[0.0, 1.0], [0.0, -0.015 / 8e-4]]), np.array([[0.0], [1.0 / 8e-4]])
    rigid_gain = -design.place_poles(As, Bs, [-30.0, -30.0])
    for order in (2, "exact"):
        stiff = design.elastic_joint_two_time_scale(k=1e5, k1=1e5)
        composite = design.composite_control(stiff, [-30, -30], [-45, -45], order)
        np.testing.assert_allclose(composite.slow_gain, rigid_gain, rtol=1e-5)
        softer = design.elastic_joint_two_time_scale(k=1e2, k1=1e2)
        composite = design.composite_control(softer, [-30, -30], [-45, -45], order)
        assert not np.allclose(composite.slow_gain, rigid_gain, rtol=1e-4)


def test_bad_input_is_refused_with_a_sentence():
    two_scale = design.elastic_joint_two_time_scale()
    with pytest.raises(ValueError, match="order must be 1, 2 or 'exact'"):
        design.composite_control(two_scale, [-30, -30], [-45, -45], order=3)
    with pytest.raises(ValueError, match="poles"):
        design.composite_control(two_scale, [-30], [-45, -45])
    with pytest.raises(ValueError, match="k1"):
        design.elastic_joint_two_time_scale(k1=0.0)
    with pytest.raises(ValueError, match="A22 is singular"):
        design.TwoTimeScale(two_scale.A11, two_scale.A12, two_scale.A21, np.zeros((2, 2)), two_scale.B1,
                            two_scale.B2, eps=0.3)
    with pytest.raises(ValueError, match="A12 must be 2 x 2"):
        design.TwoTimeScale(two_scale.A11, np.zeros((2, 3)), two_scale.A21, two_scale.A22, two_scale.B1,
                            two_scale.B2, eps=0.3)
    with pytest.raises(ValueError, match="eps"):
        design.TwoTimeScale(two_scale.A11, two_scale.A12, two_scale.A21, two_scale.A22, two_scale.B1,
                            two_scale.B2, eps=-1.0)
    bare = design.TwoTimeScale(two_scale.A11, two_scale.A12, two_scale.A21, two_scale.A22, two_scale.B1,
                               two_scale.B2, eps=two_scale.eps)
    with pytest.raises(ValueError, match="to_original is None"):
        _ = design.composite_control(bare, [-30, -30], [-45, -45]).original_gain


def test_an_exact_design_whose_time_scales_do_not_separate_says_so():
    """A generic system with eps large: the fixed-point iteration runs away, and the error says why."""
    generic = design.TwoTimeScale(np.array([[0.0, 1.0], [-2.0, -1.0]]), np.eye(2), np.eye(2),
                                  np.array([[-1.0, 2.0], [-3.0, -2.0]]), np.array([[0.0], [1.0]]),
                                  np.array([[0.0], [1.0]]), eps=5.0)
    with pytest.raises(ValueError, match="time scales do not separate"):
        design.composite_control(generic, [-1.0, -2.0], [-3.0, -4.0], "exact")


def test_errors_name_the_subsystem_and_refuse_orders_of_the_wrong_type():
    two_scale = design.elastic_joint_two_time_scale()
    with pytest.raises(ValueError, match="slow subsystem has 2 states, so slow_poles needs 2"):
        design.composite_control(two_scale, [-30.0], [-45.0, -45.0])
    with pytest.raises(ValueError, match="fast subsystem has 2 states, so fast_poles needs 2"):
        design.composite_control(two_scale, [-30.0, -30.0], [-45.0, -45.0, -45.0])
    for order in (True, 2.0, "2"):
        with pytest.raises(ValueError, match="order must be"):
            design.composite_control(two_scale, [-30.0, -30.0], [-45.0, -45.0], order=order)


def test_an_exact_design_that_does_not_settle_says_so(monkeypatch):
    monkeypatch.setattr(singular_perturbation, "_EXACT_ITERATIONS", 1)
    with pytest.raises(ValueError, match="did not converge in 1 iterations"):
        design.composite_control(design.elastic_joint_two_time_scale(), [-30, -30], [-45, -45], "exact")
