"""integrator="energy": the θ-domain solution agrees with the reference integrator and conserves the IP's energy."""

from __future__ import annotations

import numpy as np
import pytest

from gaitdyn.errors import InfeasibleGait
from gaitdyn.stance import simulate_step


@pytest.mark.parametrize("model", ["ip", "hat"])
@pytest.mark.parametrize("gait", ["slow", "natural", "fast"])
def test_energy_arc_matches_dop853(model, gait):
    ref = simulate_step(model, gait=gait)
    en = simulate_step(model, gait=gait, integrator="energy")
    # no shooting: the stage 1 profile (48 ABA calls) and the 101 outputs, vs dop853 with three whole-arc integrations
    # on top (149 vs 470 on hat/fast)
    assert en.success and en.summary.integrations == 0 and en.summary.aba_calls < 0.6 * ref.summary.aba_calls
    cr, ce = ref.curves(), en.curves()
    assert cr.keys() == ce.keys()
    for k in cr:
        scale = max(1e-9, float(np.max(np.abs(cr[k]))))
        assert np.max(np.abs(cr[k] - ce[k])) <= 5e-9 * scale, k       # dop853's own tolerance, not ours
    s = en.summary
    assert abs(s.initial_angular_velocity_rad_per_s - ref.summary.initial_angular_velocity_rad_per_s) < 1e-9
    assert en.checks.step_time_error_s < 1e-12 and en.checks.arc_end_error_rad < 1e-12
    assert en.theta[-1] == pytest.approx(-s.initial_angle_rad, abs=1e-12)
    if model == "ip":                                   # exact energy: no integrator drift
        assert en.checks.energy_drift_relative < 1e-12 < ref.checks.energy_drift_relative


def test_energy_takes_no_time_step():
    with pytest.raises(InfeasibleGait):
        simulate_step("hat", integrator="energy", dt_s=1e-3)


@pytest.mark.parametrize("model", ["ip", "hat"])
@pytest.mark.parametrize("step_length_m", [0.3, 0.7, 1.1])
def test_theta_profile_is_the_tight_dop853_profile(model, step_length_m):
    """The shooting's stage 1 (and the energy solution's) u(θ) = P(θ) + Q(θ) u0 from A(θ), B(θ) at Chebyshev nodes
    (one batched sweep) agrees with a DOP853 integration of du/dθ = A + 2 B u at rtol 1e-14 (an independent route:
    adaptive Runge–Kutta on the per-point right-hand side) over the whole arc, for short to long steps."""
    from gaitdyn.dynamics import load_model
    from gaitdyn.stance.dop853 import dop853
    from gaitdyn.stance.dynamics import StanceDynamics
    from gaitdyn.stance.shooting import arc_profile, initial_angle

    gm = load_model(model)
    sd = StanceDynamics(gm)
    th0 = initial_angle(step_length_m, gm.body.segment("leg").length_m)

    def rhs(th, p, q):
        a = sd.alpha(th, 0.0)
        b = sd.alpha(th, 1.0) - a
        return a + 2 * b * p, 2 * b * q

    ref = dop853(rhs, th0, (0.0, 1.0), -th0, rtol=1e-14, atol=1e-16).dense
    grid = np.linspace(th0, -th0, 301)
    P0, Q0 = ref(grid)
    prof = arc_profile(sd, th0)
    P, Q = prof.P(grid)
    assert np.max(np.abs(P - P0)) <= 1e-12 * np.max(np.abs(P0))
    assert np.max(np.abs(Q - Q0)) <= 1e-12 * np.max(np.abs(Q0))
    assert prof.u_critical == pytest.approx(max(float(np.max(-P0 / Q0)), 0.0), rel=1e-10, abs=1e-14)
