"""Integrators for the reduced stance dynamics θ̈ = α(θ, θ̇), run until the arc reaches θ_end.

``taylor2``  the paper's Taylor expansion (McGrath et al. 2015, Appendix: "Using a Taylor expansion to perform a
             numerical integration ... over 0.001 s intervals"), taken to second order in both θ and θ̇:
             θ ← θ + θ̇ h + ½ α h², θ̇ ← θ̇ + α h + ½ j h², j = dα/dt (exact, from RNEA derivatives). The paper
             does not print its expansion; second order is our reading (global error O(h²), tested).
``rk4``      classical fixed-step Runge–Kutta (global error O(h⁴)).
``dop853``   scipy's adaptive 8(5,3) Dormand–Prince with dense output and a terminal event at θ = θ_end
             (rtol 1e-10 by default): the default. Run by :mod:`.dop853`, scipy's algorithm on Python floats
             (bit-equal to ``solve_ivp(method="DOP853")``, without its per-step array overhead).
``energy``   no time integration: the θ-domain solution of the one-degree-of-freedom arc (:mod:`.energy`), exact
             for both stance models up to quadrature (~1e-13 s); equal to dop853 to dop853's own tolerance and
             2–3× faster. A step method, not an arc integrator: :func:`integrate_arc` runs the other three.

Fixed-step results are made continuous with cubic Hermite interpolation (θ with θ̇, θ̇ with θ̈), which is also
how the arc's end is located inside the last step. A pendulum that turns back before θ_end (θ̇ changes sign)
or runs past ``t_max`` returns ``reached = False``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np
from scipy.interpolate import CubicHermiteSpline
from scipy.optimize import brentq

from .dop853 import dop853
from .dynamics import StanceDynamics

__all__ = ["Arc", "integrate_arc", "IntegratorMethod", "METHODS", "ADAPTIVE_METHODS", "DEFAULT_METHOD", "DEFAULT_DT_S",
           "DT_RANGE_S"]

#: The stance step's methods: the paper's (taylor2), the reference ones (rk4, dop853) and the θ-domain solution.
IntegratorMethod = Literal["taylor2", "rk4", "dop853", "energy"]
METHODS: tuple[str, ...] = get_args(IntegratorMethod)
#: The default stays dop853: switching it to ``energy`` would move every default stance output by ~1e-9 relative
#: (the golden outputs hold to 1e-12) — ``energy`` is the fast path a caller asks for.
DEFAULT_METHOD = "dop853"
#: Default fixed step [s] of each method (None: the method chooses, the step may not be given).
DEFAULT_DT_S = {"taylor2": 1e-3, "rk4": 1e-3, "dop853": None, "energy": None}
#: The methods that choose their own steps (``dt_s`` refused).
ADAPTIVE_METHODS: tuple[str, ...] = tuple(m for m in METHODS if DEFAULT_DT_S[m] is None)
#: Accepted fixed step [s]: with the stance samples bound it keeps every request inside its CPU budget.
DT_RANGE_S = (1e-4, 1e-2)
DOP853_RTOL = 1e-10          # IP energy drift stays ~1e-11; the shooting absorbs the integrator's own error
DOP853_ATOL = 1e-12


@dataclass
class Arc:
    """An integrated arc: ``reached`` θ_end at ``t_end`` [s]; ``state(t)`` → (θ [rad], θ̇ [rad/s]) arrays (dense,
    0 ≤ t ≤ t_end); ``steps`` the integrator's steps."""

    reached: bool
    t_end: float
    state: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]] | None
    steps: int
    message: str


def _hermite_arc(t, th, om, al, theta_end, reached, message) -> Arc:
    t, th, om, al = map(np.asarray, (t, th, om, al))
    steps = len(t) - 1
    if not reached:
        return Arc(False, float(t[-1]), None, steps, message)
    # Locate θ = θ_end inside the last step on the Hermite cubic of θ.
    sp_last = CubicHermiteSpline(t[-2:], th[-2:], om[-2:])
    t_end = brentq(lambda s: float(sp_last(s)) - theta_end, t[-2], t[-1], xtol=1e-15, rtol=1e-15)
    sth, som = CubicHermiteSpline(t, th, om), CubicHermiteSpline(t, om, al)
    return Arc(True, float(t_end), lambda s: (sth(s), som(s)), steps, message)


def _taylor2_step(sd: StanceDynamics, th: float, om: float, al: float, h: float) -> tuple[float, float]:
    j = sd.jerk(th, om, al)
    return th + om * h + 0.5 * al * h * h, om + al * h + 0.5 * j * h * h


def _rk4_step(sd: StanceDynamics, th: float, om: float, al: float, h: float) -> tuple[float, float]:
    f = sd.alpha
    k1t, k1o = om, al
    k2t, k2o = om + 0.5 * h * k1o, f(th + 0.5 * h * k1t, om + 0.5 * h * k1o)
    k3t, k3o = om + 0.5 * h * k2o, f(th + 0.5 * h * k2t, om + 0.5 * h * k2o)
    k4t, k4o = om + h * k3o, f(th + h * k3t, om + h * k3o)
    return th + h / 6 * (k1t + 2 * k2t + 2 * k3t + k4t), om + h / 6 * (k1o + 2 * k2o + 2 * k3o + k4o)


_FIXED_STEPS = {"taylor2": _taylor2_step, "rk4": _rk4_step}


def _fixed_step(sd: StanceDynamics, theta0, omega0, theta_end, h, t_max, method) -> Arc:
    step = _FIXED_STEPS[method]
    n_max = int(np.ceil(t_max / h)) + 1
    t, th, om = 0.0, theta0, omega0
    al = sd.alpha(th, om)
    T, TH, OM, AL = [t], [th], [om], [al]
    for _ in range(n_max):
        th, om = step(sd, th, om, al, h)
        t += h
        al = sd.alpha(th, om)
        T.append(t), TH.append(th), OM.append(om), AL.append(al)
        if th <= theta_end:
            return _hermite_arc(T, TH, OM, AL, theta_end, True, f"reached the final angle ({method}, dt = {h:g} s)")
        if om >= 0.0:
            return _hermite_arc(T, TH, OM, AL, theta_end, False, "the pendulum turned back before the final angle")
    return _hermite_arc(T, TH, OM, AL, theta_end, False, f"did not reach the final angle within {t_max:g} s")


def _dop853(sd: StanceDynamics, theta0, omega0, theta_end, t_max, rtol) -> Arc:
    """scipy's DOP853 with events θ = θ_end (falling) and θ̇ = 0 (rising), through :mod:`.dop853` (bit-equal)."""
    alpha = sd.alpha

    def rhs(_t, th, om):
        return om, alpha(th, om)

    events = ((lambda _t, th, _om: th - theta_end, -1), (lambda _t, _th, om: om, 1))
    sol = dop853(rhs, 0.0, (theta0, omega0), t_max, rtol=rtol, atol=DOP853_ATOL * rtol / DOP853_RTOL, events=events)
    if sol.status == 1 and sol.event == 0:
        return Arc(True, sol.t_event, sol.dense, sol.steps, f"reached the final angle (dop853, rtol {rtol:g})")
    if sol.status == 1:
        return Arc(False, sol.ts[-1], None, sol.steps, "the pendulum turned back before the final angle")
    if sol.status == 0:
        return Arc(False, sol.ts[-1], None, sol.steps, f"did not reach the final angle within {t_max:g} s")
    return Arc(False, sol.ts[-1], None, sol.steps,
               "integration failed: Required step size is less than spacing between numbers.")


def integrate_arc(sd: StanceDynamics, theta0: float, omega0: float, theta_end: float, *,
                  method: str = DEFAULT_METHOD, dt_s: float | None = None, t_max: float = 10.0,
                  rtol: float = DOP853_RTOL) -> Arc:
    """Integrate from (θ0 [rad], θ̇0 < 0 [rad/s]) until θ = θ_end (< θ0), for at most ``t_max`` [s]; see the module
    docstring for the methods (``dt_s`` [s] of the fixed-step ones, default :data:`DEFAULT_DT_S`)."""
    if method == "dop853":
        return _dop853(sd, theta0, omega0, theta_end, t_max, rtol)
    if method in _FIXED_STEPS:
        return _fixed_step(sd, theta0, omega0, theta_end, dt_s or DEFAULT_DT_S[method], t_max, method)
    raise ValueError(f"unknown integrator {method!r}")
