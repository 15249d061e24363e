"""Controllability, canonical forms and the Kalman decomposition against python-control and known parts."""

import control
import numpy as np
import pytest

from course_lib import analysis, models


def same_transfer(a, b) -> bool:
    return analysis.same_frequency_response(a, b, omega=np.logspace(-2, 4, 60), rtol=1e-7)


SYSTEMS = [
    control.ss(models.dc_motor(output="speed")[0, 0]),
    control.ss(control.tf([1.0, 4.0], [1.0, 6.0, 11.0, 6.0])),
    control.ss([[-1.0, -1.0], [0.0, 2.0]], [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]]),      # Example 13
    control.ss(control.tf([2.0, 0.5, 1.0], [1.0, 0.4, 9.0, 1.0])),
]


@pytest.mark.parametrize("system", SYSTEMS)
def test_controllable_form_has_the_slides_structure_and_the_same_transfer_function(system):
    form = analysis.controllable_form(system.A, system.B, system.C, system.D)
    n = system.nstates
    coefficients = np.poly(system.A)                                   # 1, a(n-1), ..., a0
    np.testing.assert_allclose(form.A[:-1], np.eye(n)[1:], atol=1e-8)
    np.testing.assert_allclose(form.A[-1], -coefficients[:0:-1], rtol=1e-8, atol=1e-8)
    np.testing.assert_allclose(form.B.ravel(), np.eye(n)[-1], atol=1e-9)
    assert same_transfer(form.to_statespace(), system)
    np.testing.assert_allclose(np.linalg.inv(form.T) @ system.A @ form.T, form.A, atol=1e-8)
    # python-control's reachable form is the same with the states in reverse order
    reachable, _ = control.canonical_form(system, "reachable")
    P = np.eye(n)[::-1]
    np.testing.assert_allclose(P @ reachable.A @ P, form.A, rtol=1e-7, atol=1e-7)


@pytest.mark.parametrize("system", SYSTEMS)
def test_observable_form_is_the_dual_of_the_controllable_one(system):
    observable = analysis.observable_form(system.A, system.B, system.C, system.D)
    controllable = analysis.controllable_form(system.A, system.B, system.C, system.D)
    np.testing.assert_allclose(observable.A, controllable.A.T, atol=1e-7)
    np.testing.assert_allclose(observable.B.ravel(), controllable.C.ravel(), rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(observable.C.ravel(), controllable.B.ravel(), atol=1e-9)
    assert same_transfer(observable.to_statespace(), system)


def test_forms_refuse_a_system_that_has_none():
    with pytest.raises(ValueError, match="not controllable: rank Cr = 1 < n = 2"):
        analysis.controllable_form([[-2.0, 1.0], [0.0, -1.0]], [[1.0], [0.0]], [[1.0, 0.0]])
    with pytest.raises(ValueError, match="not observable: rank Ob = 1 < n = 2"):
        analysis.observable_form([[-2.0, 0.0], [0.0, -1.0]], [[3.0], [1.0]], [[1.0, 0.0]])


def test_rank_report_sees_a_nearly_uncontrollable_system():
    for eps, rank in ((1e-3, 2), (1e-14, 1)):
        report = analysis.rank_report([[-2.0, 1.0], [0.0, -1.0]], [[1.0], [eps]], [[1.0, 0.0]])
        assert report.controllable_rank == rank
        assert report.controllability_singular_values[-1] < 10 * eps


def built(sizes, seed=0):
    """A system with parts of known sizes (co, c-not-o, not-c-o, neither), hidden by a random T."""
    rng = np.random.default_rng(seed)
    n_co, n_cn, n_nc, n_nn = sizes
    n = sum(sizes)
    poles = -np.arange(1, n + 1, dtype=float)
    A = np.diag(poles)
    blocks = np.cumsum([0, *sizes])
    co, cn, nc, nn = (slice(blocks[i], blocks[i + 1]) for i in range(4))
    # the couplings the structure allows
    A[cn, co] = rng.normal(size=(n_cn, n_co))
    A[co, nc] = rng.normal(size=(n_co, n_nc))
    A[cn, nc] = rng.normal(size=(n_cn, n_nc))
    A[cn, nn] = rng.normal(size=(n_cn, n_nn))
    A[nn, nc] = rng.normal(size=(n_nn, n_nc))
    B = np.zeros((n, 1))
    B[co], B[cn] = 1.0 + rng.random((n_co, 1)), 1.0 + rng.random((n_cn, 1))
    C = np.zeros((1, n))
    C[0, co], C[0, nc] = 1.0 + rng.random(n_co), 1.0 + rng.random(n_nc)
    T = rng.normal(size=(n, n)) + n * np.eye(n)
    return control.ss(np.linalg.solve(T, A @ T), np.linalg.solve(T, B), C @ T, [[0.0]]), poles, blocks


@pytest.mark.parametrize("sizes", [(2, 1, 1, 1), (1, 0, 2, 0), (3, 0, 0, 0), (1, 2, 0, 1), (2, 1, 2, 2)])
def test_kalman_decomposition_finds_parts_of_known_size(sizes):
    system, poles, blocks = built(sizes)
    parts = analysis.kalman_decomposition(system.A, system.B, system.C, system.D)
    assert parts.sizes == sizes
    for index in range(4):
        expected = poles[blocks[index]:blocks[index + 1]]
        np.testing.assert_allclose(np.sort(parts.eigenvalues(index).real), np.sort(expected), atol=1e-6)
    assert same_transfer(parts.minimal(), system)
    # the structure: u reaches no uncontrollable part, y sees no unobservable one
    assert np.allclose(parts.B[sum(sizes[:2]):], 0.0, atol=1e-9)
    assert np.allclose(parts.C[:, parts.part(1)], 0.0, atol=1e-9)
    assert np.allclose(parts.C[:, parts.part(3)], 0.0, atol=1e-9)
    assert np.allclose(parts.A[sum(sizes[:2]):, :sum(sizes[:2])], 0.0, atol=1e-8)


def test_kalman_decomposition_of_a_minimal_system_keeps_everything():
    motor = control.ss(models.dc_motor(output="speed")[0, 0])
    parts = analysis.kalman_decomposition(motor.A, motor.B, motor.C, motor.D)
    assert parts.sizes == (2, 0, 0, 0)
    report = analysis.rank_report(motor.A, motor.B, motor.C)
    assert report.controllable and report.observable


def test_ranks_of_a_system_with_fast_and_slow_poles_are_exact():
    motor = models.dc_motor(output="position")            # states (i, omega, phi): poles 0, -34, -4968
    A, B = motor.A, motor.B[:, :1]
    report = analysis.rank_report(A, B, motor.C)
    assert report.controllable and report.observable
    speed = np.array([[0.0, 1.0, 0.0]])                  # measuring the speed, the angle is not seen
    parts = analysis.kalman_decomposition(A, B, speed)
    assert parts.sizes == (2, 1, 0, 0)
    wide = np.diag([-1.0, -10.0, -100.0, -1000.0])
    report = analysis.rank_report(wide, np.ones((4, 1)), np.ones((1, 4)))
    assert report.controllable_rank == 4 and report.observable_rank == 4
    assert analysis.kalman_decomposition(wide, np.ones((4, 1)), np.ones((1, 4))).sizes == (4, 0, 0, 0)
