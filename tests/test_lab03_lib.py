"""Library support of lab 03: relative degree, Bode asymptotes, harmonic fits."""

import control
import numpy as np
import pytest

from course_lib import analysis


# -- relative degree ----------------------------------------------------------------------

@pytest.mark.parametrize("system, degree, kind", [
    (control.tf([1.0], [2.0, 1.0]), 1, "strictly proper"),
    (control.tf([1.0, 2.0], [1.0, 1.0]), 0, "biproper"),
    (control.tf([1.0, 0.0, 0.0], [1.0, 1.0]), -1, "improper"),
    (control.tf([3.0], [1.0, 2.0, 3.0, 4.0]), 3, "strictly proper"),
    (control.ss([[-1.0]], [[1.0]], [[1.0]], [[0.5]]), 0, "biproper"),
    (control.ss([[0.0, 1.0], [-2.0, -3.0]], [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]]), 2, "strictly proper"),
])
def test_relative_degree_and_properness(system, degree, kind):
    assert analysis.relative_degree(system) == degree
    assert analysis.properness(system) == kind


def test_relative_degree_of_coefficients_ignores_leading_zeros():
    assert analysis.relative_degree([0.0, 0.0, 1.0, 2.0], den=[1.0, 3.0, 2.0]) == 1
    assert analysis.properness([1e-20, 1.0], den=[1.0]) == "biproper"
    # the ideal PID controller Kp + Ki/s + Kd s
    assert analysis.properness([0.5, 2.0, 1.0], den=[1.0, 0.0]) == "improper"


def test_relative_degree_agrees_with_the_high_frequency_gain():
    rng = np.random.default_rng(3)
    for _ in range(20):
        m, n = rng.integers(0, 4, size=2)
        num, den = rng.uniform(0.5, 2.0, m + 1), rng.uniform(0.5, 2.0, n + 1)
        G = control.tf(num, den)
        r = analysis.relative_degree(G)
        slope = np.log10(abs(G(1e7j)) / abs(G(1e6j)))        # decades of gain per decade of frequency
        assert slope == pytest.approx(-r, abs=1e-3)


@pytest.mark.parametrize("arguments, words", [
    (([0.0, 0.0], [1.0, 1.0]), "numerator polynomial is zero"),
    ((["a"], [1.0]), "real coefficients"),
    ((control.tf([[[1.0], [1.0]]], [[[1.0, 1.0], [1.0, 2.0]]]), None), "SISO"),
    (("G", None), "transfer function"),
])
def test_relative_degree_explains_bad_input(arguments, words):
    with pytest.raises(ValueError, match=words):
        analysis.relative_degree(arguments[0], den=arguments[1])


# -- Bode factors and asymptotes ----------------------------------------------------------

EXAMPLE_11 = analysis.BodeFactors(k=10.0, zeros=[1.0], poles=[100.0, 10.0])


def exact(factors, w):
    response = factors.transfer_function()(1j * np.asarray(w))
    return 20 * np.log10(np.abs(response)), np.degrees(np.unwrap(np.angle(response)))


def test_transfer_function_is_the_factored_form():
    G = EXAMPLE_11.transfer_function()
    s = np.array([0.5j, 3.0 + 2.0j, -7.0, 40j])
    np.testing.assert_allclose(G(s), 10 * (1 + s) / ((1 + s / 100) * (1 + s / 10)), rtol=1e-12)


@pytest.mark.parametrize("factors", [
    EXAMPLE_11,
    analysis.BodeFactors(k=0.5, poles=[2.0], origin=-1),
    analysis.BodeFactors(k=-3.0, zeros=[5.0], origin=1, complex_poles=[(1e3, 0.3)]),
    analysis.BodeFactors(k=2.0, complex_zeros=[(0.1, 0.5)], poles=[1e4]),
])
def test_asymptotes_are_exact_far_from_the_breaks(factors):
    breaks = list(factors.zeros) + list(factors.poles) + [w for w, _ in factors.complex_zeros + factors.complex_poles]
    w = np.logspace(-5, 8, 1301)
    far = np.all(np.abs(np.log10(w)[:, None] - np.log10(breaks)[None, :]) >= 2.0, axis=1)
    magnitude, phase = factors.asymptotes(w)
    exact_magnitude, exact_phase = exact(factors, w)
    np.testing.assert_allclose(magnitude[far], exact_magnitude[far], atol=0.01)
    # The phase is exact up to whole turns; far from every break within a degree.
    offset = 360.0 * np.round((exact_phase[far] - phase[far]) / 360.0)
    np.testing.assert_allclose(phase[far], exact_phase[far] - offset, atol=1.2)


def test_asymptotes_of_example_11():
    magnitude, phase = EXAMPLE_11.asymptotes([0.01, 1.0, 10.0, 30.0, 100.0, 1e4])
    np.testing.assert_allclose(magnitude, [20.0, 20.0, 40.0, 40.0, 40.0, 0.0], atol=1e-9)
    np.testing.assert_allclose(phase[[0, 2, 3, 5]], [0.0, 45.0, 45.0 - 90 * np.log10(3.0), -90.0], atol=1e-9)


def test_a_single_break_is_three_decibels_off():
    factors = analysis.BodeFactors(k=1.0, poles=[10.0])
    assert exact(factors, [10.0])[0][0] == pytest.approx(-3.0103, abs=1e-3)
    assert factors.asymptotes([10.0])[0][0] == pytest.approx(0.0)
    assert factors.asymptotes([10.0])[1][0] == pytest.approx(-45.0)


@pytest.mark.parametrize("kwargs, words", [
    ({"k": 0.0}, "k \\(gain\\)"),
    ({"k": "ten"}, "k \\(gain\\) must be a real number"),
    ({"poles": [-1.0]}, "break frequencies"),
    ({"origin": 0.5}, "whole number"),
    ({"complex_poles": [(10.0, 1.5)]}, "zeta < 1"),
])
def test_bode_factors_explain_bad_values(kwargs, words):
    with pytest.raises(ValueError, match=words):
        analysis.BodeFactors(**kwargs)


def test_asymptotes_need_positive_frequencies():
    with pytest.raises(ValueError, match="omega"):
        EXAMPLE_11.asymptotes([0.0, 1.0])


# -- harmonic fit -------------------------------------------------------------------------

def test_harmonic_fit_recovers_amplitude_phase_and_offset():
    t = np.linspace(0.0, 3.0, 601)
    y = 0.4 + 2.5 * np.sin(7.0 * t - 1.1) + 1e-3 * np.cos(31.0 * t)
    fit = analysis.harmonic_fit(t, y, 7.0)
    assert fit.amplitude == pytest.approx(2.5, abs=1e-3)
    assert fit.phase == pytest.approx(-1.1, abs=1e-3)
    assert fit.offset == pytest.approx(0.4, abs=1e-3)


def test_harmonic_fit_measures_a_frequency_response():
    G = control.tf([10.0], [1.0, 10.0])
    t = np.linspace(0.0, 3.0, 6001)
    y = control.forced_response(G, timepts=t, inputs=np.sin(20.0 * t)).outputs
    last = t > 2.0
    fit = analysis.harmonic_fit(t[last], y[last], 20.0)
    assert fit.amplitude == pytest.approx(abs(G(20j)), rel=1e-3)
    assert fit.phase == pytest.approx(np.angle(G(20j)), abs=1e-3)


@pytest.mark.parametrize("arguments, words", [
    (([0.0, 1.0, 2.0], [1.0, 2.0, 3.0], -1.0), "omega"),
    (([0.0, 1.0], [1.0, 2.0], 1.0), "at least 3"),
    (([0.0, 1.0, 2.0], [1.0, 2.0], 1.0), "same length"),
])
def test_harmonic_fit_explains_bad_input(arguments, words):
    with pytest.raises(ValueError, match=words):
        analysis.harmonic_fit(*arguments)
