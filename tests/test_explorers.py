"""The system and curve explorers, driven the way a student drives them: every slider, ends and between."""

import warnings

import control
import numpy as np
import pytest

from course_lib import analysis, models, sim, widgets
from sweeps import sweep_every_slider, plotted


def second_order_readouts(system, values):
    """The readouts of lab 03's explorer, formulas valid for 0 < zeta < 1 only."""
    zeta, wn = values["zeta"], values["wn"]
    if not 0 < zeta < 1:
        return {"overshoot formula": "—", "4/(ζ ω_n)": f"{4 / (zeta * wn):.3g} s" if zeta > 0 else "—"}
    return {"overshoot formula": f"{100 * np.exp(-np.pi * zeta / np.sqrt(1 - zeta**2)):.3g} %",
            "4/(ζ ω_n)": f"{4 / (zeta * wn):.3g} s"}


def second_order(**options):
    """The explorer of lab 03, section 8."""
    return widgets.system_explorer(
        lambda zeta, wn: control.tf([wn**2], [1.0, 2 * zeta * wn, wn**2]),
        {"zeta": widgets.Param(-0.3, 2.0, 0.3), "wn": widgets.Param(0.5, 10.0, 2.0, scale="log")},
        **({"t_final": 20.0, "n_points": 1001, "omega": (0.01, 100.0), "readouts": second_order_readouts}
           | options))


def dc_motor():
    """The explorer of lab 02, task 4."""
    return widgets.system_explorer(
        lambda R, L, psi, B, J: models.dc_motor(R=R, L=L, psi=psi, B=B, J=J),
        {"R": widgets.Param(0.05, 20.0, 1.0, scale="log"), "L": widgets.Param(1e-5, 0.1, 2e-4, scale="log"),
         "psi": widgets.Param(0.005, 1.0, 0.04, scale="log"), "B": widgets.Param(1e-6, 1e-2, 1e-4, scale="log"),
         "J": widgets.Param(1e-7, 1e-3, 5e-5, scale="log")},
        input="u", output="omega", omega=(1.0, 1e6),
        readouts=lambda system, values: {"τ_m": values["J"] * values["R"] / values["psi"] ** 2})


def flexible_joint():
    """The explorer of lab 02, section 4.4."""
    return widgets.system_explorer(
        lambda K: models.flexible_joint_velocity(K=K), {"K": widgets.Param(10.0, 1e6, 100.0, scale="log")},
        output="q_dot", compare=models.rigid_joint_velocity(), t_final=1.5, omega=(0.1, 1e4))


T_PENDULUM = np.linspace(0.0, 10.0, 501)


def pendulum_frame(theta0, damping):
    x0 = [np.radians(theta0), 0.0]
    nonlinear = sim.simulate_nonlinear(models.pendulum(k_over_m=damping), T_PENDULUM, x0)[0]
    A = [[0.0, 1.0], [-9.81, -damping]]
    linear = sim.simulate(A, [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]], T_PENDULUM, np.zeros(T_PENDULUM.size), x0=x0)[0]
    error = np.degrees(nonlinear - linear)
    return widgets.Frame({"nonlinear": (T_PENDULUM, np.degrees(nonlinear)),
                          "linear": (T_PENDULUM, np.degrees(linear)), "error": (T_PENDULUM, error)},
                         {"largest error": float(np.max(np.abs(error)))})


def pendulum():
    """The explorer of lab 02, section 2.6."""
    return widgets.curve_explorer(
        pendulum_frame, {"theta0": widgets.Param(1.0, 179.0, 30.0), "damping": widgets.Param(0.0, 2.0, 0.5)},
        [widgets.CurvesPanel([widgets.Curve("nonlinear", "nonlinear"), widgets.Curve("linear", "linear", "--")],
                       "angle θ", "deg"),
         widgets.CurvesPanel(["error"], "error", "deg", include=(0.0,))])


W_GRID = np.logspace(-1, 3, 100)


def rc_frame(omega):
    t = np.linspace(0.0, 4 * 2 * np.pi / omega, 200)
    G = 10.0 / (10.0 + 1j * W_GRID)
    return {"u": (t, np.sin(omega * t)), "magnitude": (W_GRID, 20 * np.log10(np.abs(G))),
            "point": ([omega], [20 * np.log10(abs(10.0 / (10.0 + 1j * omega)))])}


def frequency_panels():
    """A time panel and a log-frequency panel side by side, as lab 03's RC explorer has them."""
    return widgets.curve_explorer(
        rc_frame, {"omega": widgets.Param(0.1, 1000.0, 10.0, scale="log")},
        [widgets.CurvesPanel(["u"], "u", "V", ylim=(-1.1, 1.1)),
         widgets.CurvesPanel(["magnitude", widgets.Curve("point", style="o")], "magnitude", "dB",
                       xlabel="ω in rad/s", xscale="log")],
        columns=2)


RC = control.ss(control.tf([10.0], [1.0, 10.0]))          # lab 03, Example 10: k = 1/RC = 10 rad/s
W_RC = np.logspace(-1, 3, 300)


def rc_frame_of_the_lab(omega):
    """Lab 03's RC explorer: simulate a sine past the transient, fit it, place it on the Bode plot."""
    t_end = 12.0 / 10.0 + 4 * 2 * np.pi / omega
    t = np.linspace(0.0, t_end, int(np.ceil(t_end * omega / (2 * np.pi) * 120)) + 1)
    y = control.forced_response(RC, timepts=t, inputs=np.sin(omega * t)).outputs
    last = t >= t_end - 4 * 2 * np.pi / omega
    fit = analysis.harmonic_fit(t[last], y[last], omega)
    G = 10.0 / (10.0 + 1j * W_RC)
    return widgets.Frame(
        {"u": (t[last] - t[last][0], np.sin(omega * t[last])), "y": (t[last] - t[last][0], y[last]),
         "magnitude": (W_RC, 20 * np.log10(np.abs(G))), "measured_mag": ([omega], [20 * np.log10(fit.amplitude)]),
         "phase": (W_RC, np.degrees(np.angle(G))), "measured_phase": ([omega], [np.degrees(fit.phase)])},
        {"measured M": f"{fit.amplitude:.3f}"})


def rc_circuit():
    return widgets.curve_explorer(
        rc_frame_of_the_lab, {"omega": widgets.Param(0.1, 1000.0, 10.0, scale="log")},
        [widgets.CurvesPanel(["u", "y"], "voltage", "V", ylim=(-1.1, 1.6)),
         widgets.CurvesPanel(["magnitude", widgets.Curve("measured_mag", style="o")], "magnitude", "dB",
                       xscale="log", xlim=(0.1, 1000.0), ylim=(-45.0, 5.0)),
         widgets.CurvesPanel(["phase", widgets.Curve("measured_phase", style="o")], "phase", "deg",
                       xscale="log", xlim=(0.1, 1000.0), ylim=(-95.0, 5.0))],
        columns=3, figsize=(10.0, 3.2))


def finite_limits(explorer, _name):
    for ax in explorer.figure.axes:
        low, high = ax.get_ylim()
        assert np.isfinite(low) and np.isfinite(high) and low < high


@pytest.mark.parametrize("make", [second_order, dc_motor, flexible_joint, pendulum, frequency_panels, rc_circuit])
def test_every_slider_position_updates_the_plots_without_errors(make, capsys):
    sweep_every_slider(make(), plotted, finite_limits)
    captured = capsys.readouterr()
    assert captured.out == "" and captured.err == ""


def test_random_parameter_combinations_never_raise(capsys):
    explorer = dc_motor()
    rng = np.random.default_rng(4)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for _ in range(15):
            values = {name: slider.base ** rng.uniform(slider.min, slider.max)
                      for name, slider in explorer.sliders.items()}
            explorer.set(**values)
            assert explorer.frame.values == pytest.approx(explorer.values)
            assert explorer.frame["stability"] == "stable"           # a DC motor with positive parameters always is
    assert capsys.readouterr().out == ""


def test_rc_explorer_measures_the_frequency_response():
    explorer = rc_circuit()
    for omega in (0.1, 10.0, 1000.0):
        explorer.set(omega=omega)
        measured = explorer.lines["measured_mag"].get_ydata()[0]
        assert measured == pytest.approx(20 * np.log10(abs(10.0 / (10.0 + 1j * explorer.values["omega"]))), abs=0.01)


def test_system_explorer_readouts_match_the_second_order_formulas():
    explorer = second_order(t_final=20.0)
    explorer.set(zeta=0.3, wn=2.0)
    frame = explorer.frame
    assert frame["stability"] == "stable" and frame["dc_gain"] == pytest.approx(1.0)
    assert frame["metrics"].overshoot == pytest.approx(100 * np.exp(-np.pi * 0.3 / np.sqrt(1 - 0.09)), rel=1e-3)
    np.testing.assert_allclose(np.sort_complex(frame["poles"]),
                               np.sort_complex([-0.6 - 2 * np.sqrt(0.91) * 1j, -0.6 + 2 * np.sqrt(0.91) * 1j]))
    assert "overshoot" in explorer.readout_html and "-0.6 ± 1.91j" in explorer.readout_html
    assert not explorer.banner.get_visible()


def test_system_explorer_shows_instability_with_a_banner_and_a_fixed_window():
    explorer = second_order()
    explorer.set(zeta=-0.2)
    assert explorer.frame["stability"] == "unstable"
    assert explorer.banner.get_visible() and "UNSTABLE" in explorer.banner.get_text()
    assert "UNSTABLE" in explorer.readout_html
    assert explorer.panels[0].axes[0].get_ylim() == pytest.approx((-1.5, 2.5))   # around the unit step
    assert np.nanmax(np.abs(explorer.lines["y"].get_ydata())) > 2.5               # leaves it, unflattened
    explorer.set(zeta=0.5)
    assert explorer.frame["stability"] == "stable" and not explorer.banner.get_visible()


def test_system_explorer_calls_poles_on_the_axis_marginally_stable():
    explorer = second_order()
    explorer.set(zeta=0.0)
    assert explorer.frame["stability"] == "marginally stable"
    assert explorer.banner.get_visible() and "imaginary axis" in explorer.banner.get_text()
    assert explorer.frame.get("metrics") is None


def test_system_explorer_follows_the_time_scale_when_not_given_one():
    explorer = widgets.system_explorer(lambda a: control.tf([a], [1.0, a]), {"a": (0.01, 100.0, 1.0, "log")})
    assert explorer.frames.t[-1] == pytest.approx(10.0)               # 8 / a rounded up to 1-2-5
    explorer.set(a=100.0)
    assert explorer.frames.t[-1] == pytest.approx(0.1)
    assert explorer.frame["metrics"].settling_time == pytest.approx(4 / 100.0, rel=0.05)
    explorer.set(a=0.01)
    assert explorer.frames.t[-1] == pytest.approx(1000.0)
    assert explorer.panels[0].axes[0].get_xlim() == pytest.approx((0.0, 1000.0))


def test_system_explorer_shows_errors_of_the_model_as_a_message():
    def motor(R):
        return models.dc_motor(R=R - 1.0)                       # R = 1 gives R = 0: refused
    explorer = widgets.system_explorer(motor, {"R": (1.0, 3.0, 2.0)}, input="u", output="omega")
    explorer.set(R=1.0)
    assert "R (armature resistance)" in explorer.banner.get_text()
    assert "R (armature resistance)" in explorer.readout_html
    explorer.set(R=2.5)
    assert explorer.frame["stability"] == "stable" and not explorer.banner.get_visible()


def test_system_explorer_draws_zeros_and_the_comparison():
    explorer = widgets.system_explorer(lambda z: control.tf([1.0, z], [1.0, 3.0, 2.0]), {"z": (0.5, 5.0, 1.5)},
                                       compare=control.tf([2.0], [1.0, 3.0, 2.0]), t_final=8.0)
    np.testing.assert_allclose(explorer.lines["zeros"].get_xdata(), [-1.5])
    compare = explorer.lines["compare"].get_ydata()
    assert compare[-1] == pytest.approx(1.0, abs=1e-3)
    explorer.set(z=3.0)
    np.testing.assert_allclose(explorer.lines["zeros"].get_xdata(), [-3.0])


@pytest.mark.parametrize("arguments, words", [
    (("not a function", {"a": (0.0, 1.0, 0.5)}), "function of the parameters"),
    ((lambda a: control.tf([1.0], [1.0, a]), {}), "at least one parameter"),
    ((lambda a: "G", {"a": (0.0, 1.0, 0.5)}), "python-control system"),
])
def test_system_explorer_explains_bad_arguments(arguments, words):
    with pytest.raises(ValueError, match=words):
        widgets.system_explorer(*arguments)


def test_system_explorer_needs_a_named_channel_of_a_mimo_model():
    with pytest.raises(ValueError, match="no output named 'speed'"):
        widgets.system_explorer(lambda R: models.dc_motor(R=R), {"R": (0.5, 2.0, 1.0)}, output="speed")


def test_curve_explorer_readouts_and_banner_from_the_compute_function():
    def compute(a):
        if a > 0.9:
            raise ValueError("a above 0.9 is not allowed here.")
        t = np.linspace(0.0, 5.0, 51)
        return widgets.Frame({"y": (t, np.exp(-a * t))}, {"y(5 s)": float(np.exp(-5 * a)), "note": "decay"},
                             banner="slow" if a < 0.2 else "")
    explorer = widgets.curve_explorer(compute, {"a": (0.1, 1.0, 0.5)}, widgets.CurvesPanel(["y"], "y"))
    assert "y(5 s)" in explorer.readout_html and "0.0821" in explorer.readout_html
    explorer.set(a=0.1)
    assert explorer.banner.get_visible() and explorer.banner.get_text() == "slow"
    explorer.set(a=1.0)
    assert "not allowed" in explorer.banner.get_text()
    assert len(explorer.lines["y"].get_xdata()) == 0
    explorer.set(a=0.5)
    assert not explorer.banner.get_visible() and len(explorer.lines["y"].get_xdata()) == 51


def test_curve_explorer_accepts_a_plain_dict_or_tuple():
    t = np.linspace(0.0, 1.0, 11)
    as_dict = widgets.curve_explorer(lambda a: {"y": (t, a * t)}, {"a": (0.0, 2.0, 1.0)}, widgets.CurvesPanel(["y"]))
    assert as_dict.readouts == {}
    as_tuple = widgets.curve_explorer(lambda a: ({"y": (t, a * t)}, {"slope": a}), {"a": (0.0, 2.0, 1.0)},
                                      widgets.CurvesPanel(["y"]))
    assert as_tuple.readouts == {"slope": 1.0}


@pytest.mark.parametrize("panels, words", [
    ([], "panel"),
    (["y"], "panel"),
    ([widgets.CurvesPanel(["y"]), widgets.CurvesPanel(["y"])], "one panel only"),
])
def test_curve_explorer_explains_bad_panels(panels, words):
    with pytest.raises(ValueError, match=words):
        widgets.curve_explorer(lambda a: {}, {"a": (0.0, 1.0, 0.5)}, panels)


@pytest.mark.parametrize("kwargs, words", [
    ({"curves": []}, "at least one curve"),
    ({"curves": ["y"], "xscale": "cubic"}, "xscale"),
    ({"curves": ["y"], "xlim": (1.0, 0.0)}, "low < high"),
    ({"curves": ["y"], "xscale": "log", "xlim": (0.0, 10.0)}, "low > 0"),
    ({"curves": [3]}, "Curve"),
])
def test_panels_explain_bad_values(kwargs, words):
    with pytest.raises(ValueError, match=words):
        widgets.CurvesPanel(**kwargs)


def test_frame_coercion_explains_what_it_needs():
    with pytest.raises(ValueError, match="widgets.Frame"):
        widgets.Frame.coerce([1, 2, 3])
