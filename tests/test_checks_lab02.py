"""The checks of lab 02 accept every correct answer and explain the usual wrong ones."""

import control
import numpy as np
import pytest
import scipy.optimize

from course_lib import models
from course_lib.checks import CheckFailed, lab02

T = lab02.TASK


def blocks(back_emf_sign="-", with_back_emf=True, load_sign="-", with_load=True):
    """The motor wired from named blocks, as task 1 asks, or with one of the usual mistakes."""
    parts = [
        control.tf([1.0], [T.L, T.R], inputs="v_L", outputs="i", name="armature"),
        control.tf([T.psi], [1.0], inputs="i", outputs="tau_m", name="torque_constant"),
        control.tf([1.0], [T.J, T.B], inputs="tau", outputs="omega", name="rotor"),
        control.summing_junction(inputs=["tau_m", ("-M_L" if load_sign == "-" else "M_L")] if with_load
                                 else ["tau_m"], output="tau"),
    ]
    if with_back_emf:
        parts += [control.tf([T.psi], [1.0], inputs="omega", outputs="e_b", name="back_emf"),
                  control.summing_junction(inputs=["u", "-e_b" if back_emf_sign == "-" else "e_b"], output="v_L")]
    else:
        parts.append(control.summing_junction(inputs=["u"], output="v_L"))
    inputs = ["u", "M_L"] if with_load else ["u"]
    return control.interconnect(parts, inputs=inputs, outputs=["omega"])


def hand_matrices(load_sign=-1.0):
    A = [[-T.R / T.L, -T.psi / T.L], [T.psi / T.J, -T.B / T.J]]
    B = [[1.0 / T.L, 0.0], [0.0, load_sign / T.J]]
    return A, B


def fails(function, *args, words):
    with pytest.raises(CheckFailed, match=words):
        function(*args)


# -- task 1 ----------------------------------------------------------------------------------

def test_task1_accepts_the_block_diagram(capsys):
    lab02.task1(blocks())
    out = capsys.readouterr().out
    assert out.startswith("✅ Task 1") and "from u and from M_L" in out


def test_task1_accepts_blocks_that_fold_the_torque_constant_into_the_rotor():
    parts = [control.tf([1.0], [T.L, T.R], inputs="v", outputs="i"),
             control.summing_junction(inputs=["i", "-M_L_over_psi"], output="i_net"),
             control.tf([1.0 / T.psi], [1.0], inputs="M_L", outputs="M_L_over_psi"),
             control.tf([T.psi], [T.J, T.B], inputs="i_net", outputs="omega"),
             control.summing_junction(inputs=["u", "-e_b"], output="v"),
             control.tf([T.psi], [1.0], inputs="omega", outputs="e_b")]
    lab02.task1(control.interconnect(parts, inputs=["u", "M_L"], outputs="omega"))


@pytest.mark.parametrize("system, words", [
    (blocks(back_emf_sign="+"), "added to the voltage"),
    (blocks(with_back_emf=False), "back-EMF feedback psi\\*omega is missing"),
    (blocks(load_sign="+"), "M_L brakes it"),
    (blocks(with_load=False), "an input named 'M_L'"),
    (models.dc_motor(), "control.interconnect"),                       # the library's model, not blocks
    (T.speed_tf(), "control.interconnect"),                            # a plain transfer function
    (control.interconnect([models.dc_motor()], inputs=["u", "M_L"], outputs="omega"), "two blocks of their own"),
    ("motor", "control.interconnect"),
])
def test_task1_explains_typical_mistakes(system, words, capsys):
    fails(lab02.task1, system, words=words)
    assert capsys.readouterr().out.startswith("❌ Task 1")


def test_task1_asks_for_signal_names():
    parts = [control.tf([1.0], [T.L, T.R], inputs="x", outputs="i"), control.tf([T.psi], [T.J, T.B], inputs="i",
                                                                               outputs="w")]
    fails(lab02.task1, control.interconnect(parts, inputs="x", outputs="w"), words="an input named 'u'")


# -- task 2 ----------------------------------------------------------------------------------

def test_task2_accepts_transfer_function_and_state_space(capsys):
    lab02.task2(T.speed_tf(), T.motor())
    A, B = hand_matrices()
    lab02.task2(T.speed_tf(), control.ss(A, B, [[0.0, 1.0]], [[0.0, 0.0]]))          # unnamed, in order (u, M_L)
    swapped_inputs = control.ss(A, np.asarray(B)[:, ::-1], [[0.0, 1.0]], [[0.0, 0.0]], inputs=["M_L", "u"],
                                outputs="omega")
    lab02.task2(T.speed_tf(), swapped_inputs)                                        # named, in another order
    out = capsys.readouterr().out
    assert out.count("✅ Task 2") == 3 and "from M_L" in out


@pytest.mark.parametrize("G, motor, words", [
    (control.ss(T.speed_tf()), T.motor(), "transfer function"),
    (T.speed_tf(), T.speed_tf(), "state-space model"),
    (control.tf([0.04], [1e-8, 5e-5, 1.7e-3 + 1e-3]), T.motor(), "G is not the DC motor"),
    (T.speed_tf(), models.dc_motor(J=1e-4), "motor is not the DC motor"),
    (T.speed_tf(), control.ss(*hand_matrices(load_sign=+1.0), [[0.0, 1.0]], [[0.0, 0.0]],
                              inputs=["u", "M_L"], outputs="omega"), "minus sign"),                 # +1/J
    (T.speed_tf(), control.ss(hand_matrices()[0], [[1.0 / T.L], [0.0]], [[0.0, 1.0]], [[0.0]]),
     "two inputs \\(u, M_L\\)"),                                                                  # SISO
])
def test_task2_rejects_wrong_models(G, motor, words):
    fails(lab02.task2, G, motor, words=words)


@pytest.mark.parametrize("wrong, words", [
    (lambda R, L, psi, B, J: control.tf([psi], [R * J, L * J + B * R, B * L + psi**2]), "L and R are swapped"),
    (lambda R, L, psi, B, J: control.tf([psi], [L * J, J * R, B * R + psi**2]), "B L"),
])
def test_task2_names_swapped_and_missing_terms(wrong, words):
    fails(lab02.task2, wrong(T.R, T.L, T.psi, T.B, T.J), T.motor(), words=words)


def test_task2_wants_the_states_in_the_order_i_omega():
    A = [[-T.B / T.J, T.psi / T.J], [-T.psi / T.L, -T.R / T.L]]          # states (omega, i)
    swapped = control.ss(A, [[0.0, -1.0 / T.J], [1.0 / T.L, 0.0]], [[1.0, 0.0]], [[0.0, 0.0]],
                         inputs=["u", "M_L"], outputs=["omega"])
    fails(lab02.task2, T.speed_tf(), swapped, words=r"states \(i, omega\)")


# -- task 3 ----------------------------------------------------------------------------------

def test_task3_accepts_matching_step_responses(capsys):
    t = np.linspace(0.0, T.t_final, 1001)
    blocks_response = control.forced_response(blocks(), timepts=t, inputs=[np.ones_like(t), 0 * t]).outputs
    model_response = control.step_response(T.speed_tf(), timepts=t).outputs
    lab02.task3(t, blocks_response, model_response)
    A, B = hand_matrices()
    state_space = control.forced_response(control.ss(A, B, [[0.0, 1.0]], [[0.0, 0.0]]), timepts=t,
                                          inputs=[np.ones_like(t), 0 * t]).outputs
    lab02.task3(t, blocks_response, state_space)
    assert capsys.readouterr().out.count("agree within 1e-9") == 2


@pytest.mark.parametrize("change, words", [
    (lambda t, y: (t, 2 * y, y), "omega_blocks is not the motor's response"),
    (lambda t, y: (t, y, np.roll(y, 50)), "omega_model is not"),
    (lambda t, y: (t[:100], y[:100], y[:100]), "at least 0.15 s"),
    (lambda t, y: (t, y[:-1], y), "points but the time vector"),
    (lambda t, y: (t, y, y), "the very same numbers"),
    (lambda t, y: (t, y, y.copy()), "the very same numbers"),
])
def test_task3_rejects_wrong_responses(change, words):
    t = np.linspace(0.0, T.t_final, 1001)
    fails(lab02.task3, *change(t, lab02.reference_step(t)), words=words)


# -- task 4 ----------------------------------------------------------------------------------

def right_condition(R, L, psi, B, J):
    return (J * R + B * L) ** 2 < 4 * L * J * (B * R + psi**2)


def exact_in_time_constants(R, L, psi, B, J):
    return (R / L - B / J) ** 2 < 4 * psi**2 / (L * J)


CHOKE = {"R": 1.1, "L": 0.03, "psi": 0.04, "B": 1e-4, "J": 5e-5}          # the task's motor behind a 30 mH choke
LARGE = {"R": 0.05, "L": 2e-3, "psi": 0.5, "B": 1e-3, "J": 0.02}           # a large, low-resistance motor
LIGHT_ROTOR = {"R": 1.0, "L": 2e-4, "psi": 0.04, "B": 1e-6, "J": 2e-7}     # 250x lighter rotor: tau_m = 0.125 ms


@pytest.mark.parametrize("condition", [right_condition, exact_in_time_constants])
@pytest.mark.parametrize("params", [CHOKE, LARGE])
def test_task4_accepts_the_exact_condition_and_plausible_oscillating_motors(condition, params, capsys):
    lab02.task4(condition, params)
    assert capsys.readouterr().out.startswith("✅ Task 4")


@pytest.mark.parametrize("condition, params, words", [
    (lambda R, L, psi, B, J: (J * R + B * L) ** 2 > 4 * L * J * (B * R + psi**2), CHOKE, "discriminant"),
    (lambda R, L, psi, B, J: (J * R) ** 2 < 4 * L * J * psi**2 * 0.5, CHOKE, "discriminant"),
    (lambda R, L: True, CHOKE, "failed"),
    ("tau_m < 4 tau_e", CHOKE, "should be a function"),
    (right_condition, T.parameters(), "are real"),
    (right_condition, {**CHOKE, "L": 50.0}, "outside what real DC motors have"),
    (right_condition, {**CHOKE, "J": -1e-6}, "outside"),
    (right_condition, {"R": 1.0}, "keys"),
    (right_condition, {"R": 0.01, "L": 1.0, "psi": 10.0, "B": 0.0, "J": 1e-8}, "L/R"),         # a 100 s armature
    (right_condition, LIGHT_ROTOR, "mechanical time constant"),                               # the coreless fancy
    (right_condition, {"R": 0.05, "L": 1e-3, "psi": 5.0, "B": 0.0, "J": 1e-6}, "mechanical time constant"),
    (right_condition, {"R": 1.0, "L": 0.02, "psi": 0.01, "B": 0.0, "J": 1.0}, "psi/J"),       # a tiny winding, a huge rotor
    (right_condition, {**CHOKE, "L": 0.012}, "barely overshoots"),                           # zeta = 0.9
])
def test_task4_rejects_wrong_answers(condition, params, words):
    fails(lab02.task4, condition, params, words=words)


def test_task4_damping_ratio_is_that_of_the_poles():
    poles = lab02.motor_poles(**CHOKE)
    assert lab02.damping_ratio(**CHOKE) == pytest.approx(-poles[0].real / abs(poles[0]))
    assert lab02.damping_ratio(**T.parameters()) > 1


def test_reference_motor_is_far_from_oscillating():
    poles = lab02.motor_poles(**T.parameters())
    np.testing.assert_allclose(np.sort(poles.real), [-4967.78, -34.22], rtol=1e-4)
    assert np.all(poles.imag == 0)


# -- the fit exercise of section 3 ----------------------------------------------------------------

def test_fit_exercise_accepts_a_least_squares_fit_and_a_careful_reading(capsys):
    t, y = lab02.fit_data()
    model = lambda t, k, tau: lab02.FIT.step * k * (1 - np.exp(-t / tau))
    (k, tau), _ = scipy.optimize.curve_fit(model, t, y, p0=[1.0, 1.0])
    lab02.fit_exercise(k, tau)
    k_read = y[t > 4.0].mean() / lab02.FIT.step                            # final value over the last 2 s
    smooth = np.convolve(y, np.ones(9) / 9, mode="same")
    tau_read = t[np.argmax(smooth >= (1 - np.exp(-1)) * k_read * lab02.FIT.step)]
    lab02.fit_exercise(k_read, tau_read)
    assert capsys.readouterr().out.count("✅ Exercise") == 2


@pytest.mark.parametrize("k, tau, words", [
    (5.0, 0.8, "final value of the output"),
    (2.0, 0.8, "static gain"),
    (2.5, -0.8, "positive"),
    (2.5, 0.6, "does not fit"),
    (2.5, None, "tau should be a finite number"),
    ("fast", 0.8, "k should be a single number"),
])
def test_fit_exercise_rejects_wrong_fits(k, tau, words):
    fails(lab02.fit_exercise, k, tau, words=words)


def test_fit_data_is_the_same_every_time_and_noisy():
    (t1, y1), (t2, y2) = lab02.fit_data(), lab02.fit_data()
    np.testing.assert_array_equal(y1, y2)
    clean = lab02.FIT.step * lab02.FIT.k * (1 - np.exp(-t1 / lab02.FIT.tau))
    assert 0.03 < np.std(y1 - clean) < 0.07
