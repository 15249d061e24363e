"""The case study's checks: right answers by several routes pass, the usual mistakes fail with a hint."""

import numpy as np
import pytest
import scipy.linalg

from course_lib import design, models
from course_lib.checks import CheckFailed, case_study
from course_lib.grading import as_graded

pytestmark = pytest.mark.unit
TASK = case_study.TASK


def routh_boundary():
    """The third Hurwitz condition solved for Kp by hand (a quadratic)."""
    k, Bm, Jm, Bl, Jl, Td = (*(TASK.base[n] for n in ("k", "Bm", "Jm", "Bl", "Jl")), TASK.Td)
    a0, a1, a2 = Jm * Jl, Bm * Jl + Bl * Jm, k * (Jm + Jl) + Bm * Bl
    # a1 a2 k (B + Kp Td) - a1^2 k Kp - a0 k^2 (B + Kp Td)^2 = 0
    B = Bm + Bl
    coefficients = [-a0 * k * k * Td * Td, a1 * a2 * k * Td - a1 * a1 * k - 2 * a0 * k * k * B * Td,
                    a1 * a2 * k * B - a0 * k * k * B * B]
    return min(r.real for r in np.roots(coefficients) if r.real > 0)


@pytest.mark.parametrize("answer", [routh_boundary(), case_study.critical_gain(), np.float64(0.75), [0.75]])
def test_task1_accepts_the_exact_boundary(answer, capsys):
    case_study.task1(answer)
    assert capsys.readouterr().out.startswith("✅")


@pytest.mark.parametrize("answer, words", [(3.0, "approximation \\(3.5\\)"), (0.5, "not on the stability"),
                                           (-0.75, "positive"), ("0.75 Nm", "single number")])
def test_task1_names_the_usual_mistakes(answer, words):
    with pytest.raises(CheckFailed, match=words):
        case_study.task1(answer)


@pytest.mark.parametrize("Td, parameters", [(0.005, {}), (0.001, dict(k=8.0)), (0.02, dict(k=0.2, Jl=4e-3)),
                                           (0.005, dict(Bl=0.05, Jl=1e-4)), (0.012, dict(k=2.0, Bl=0.015))])
def test_critical_gain_in_closed_form_is_where_the_poles_cross(Td, parameters):
    closed_form = case_study.critical_gain(Td=Td, **parameters)
    by_poles = case_study._critical_gain_by_poles(Td, "link", **dict(TASK.base, **parameters))
    assert closed_form == pytest.approx(by_poles, rel=1e-9)


def lqr(q, R, parameters=TASK.new_arm):
    plant = models.elastic_joint(**parameters)
    S = scipy.linalg.solve_continuous_are(plant.A, plant.B, np.diag(q), np.array([[R]]))
    return plant.B.T @ S / R


def test_task2_accepts_lqr_and_pole_placement(capsys):
    plant = models.elastic_joint(**TASK.new_arm)
    K_lqr = lqr([200, 0.1, 200, 0.1], 120.0)
    K_placed = design.place_poles(plant.A, plant.B, np.linalg.eigvals(plant.A - plant.B @ K_lqr))
    for answer in (K_lqr, K_placed, K_lqr[0].tolist()):
        case_study.task2(answer)
        assert capsys.readouterr().out.startswith("✅")


@pytest.mark.parametrize("answer, words", [
    (lambda: -lqr([200, 0.1, 200, 0.1], 120.0), "sign convention"),
    (lambda: lqr([100, 0.1, 100, 0.1], 30.0), "torque reaches"),
    (lambda: lqr([100, 0.1, 100, 0.1], 200.0), "too slow"),
    (lambda: lqr([200, 0.1, 200, 0.1], 120.0)[:, :3], "four gains"),
])
def test_task2_names_the_usual_mistakes(answer, words):
    with pytest.raises(CheckFailed, match=words):
        case_study.task2(answer())


@pytest.mark.parametrize("answer", [-120.0, [-120.0] * 4, [-110, -120, -130, -125],
                                    [-120 + 10j, -120 - 10j, -120, -120]])
def test_task3_accepts_observer_poles_within_the_bound(answer, capsys):
    case_study.task3(answer)
    assert capsys.readouterr().out.startswith("✅")


@pytest.mark.parametrize("answer, words", [(-200.0, "less far left"), (-40.0, "further left"),
                                           ([120.0] * 4, "left half plane"), ([-120 + 10j, -120, -120, -120],
                                                                              "conjugates"),
                                           ([-120.0] * 3, "four observer poles")])
def test_task3_names_the_usual_mistakes(answer, words):
    with pytest.raises(CheckFailed, match=words):
        case_study.task3(answer)


def composite(slow, fast, order="exact"):
    return design.composite_control(design.elastic_joint_two_time_scale(**TASK.base, k1=TASK.k1), slow, fast,
                                    order)


@pytest.mark.parametrize("answer", [
    lambda: composite([-40, -40], [-30, -30]).gain,
    lambda: composite([-40, -40], [-30, -30]).gain[0].tolist(),
    lambda: composite([-45, -45], [-30, -30]).gain,
    lambda: composite([-42, -44], [-28, -32]).gain,
    # another route: place the four poles of the exact design directly on the whole system
    lambda: -design.place_poles(*design.elastic_joint_two_time_scale(**TASK.base, k1=TASK.k1).full,
                                composite([-40, -40], [-30, -30]).poles),
])
def test_task4_accepts_composite_designs_that_meet_the_specification(answer, capsys):
    as_graded(case_study.task4, answer())
    assert capsys.readouterr().out.startswith("✅")


@pytest.mark.parametrize("answer, words", [
    (lambda: [[-3.645, -0.290029, 18.4631, 0.485576]], "too slow"),            # the report's design
    (lambda: composite([-40, -40], [-30, -30], order=2).gain, "too slow"),     # its poles land to the right
    (lambda: composite([-40, -40], [-45, -45]).gain, "torque reaches"),
    (lambda: composite([-28 + 28j, -28 - 28j], [-30, -30]).gain, "overshoots"),
    (lambda: -composite([-40, -40], [-30, -30]).gain, "other sign"),
    (lambda: composite([-40, -40], [-30, -30]).original_gain, "original states"),
    (lambda: composite([-40, -40], [-30, -30]).gain[:, :3], "four gains"),
    (lambda: [np.nan, 0.0, 0.0, 0.0], "finite"),
    (lambda: [0.0, 0.0, 0.0, 0.0], "unstable"),
])
def test_task4_names_the_usual_mistakes(answer, words):
    with pytest.raises(CheckFailed, match=words):
        as_graded(case_study.task4, answer())
