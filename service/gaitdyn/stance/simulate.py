"""``simulate_step``: one stance step of the IP or HAT model (McGrath et al. 2015), in the style of
``scipy.integrate.solve_ivp`` (a result record with ``success``, ``status``, ``message`` and documented arrays).

The step runs from mid double support to mid double support: 0–100 % of the step = 5–55 % of the gait cycle.
Every per-sample quantity is computed through Pinocchio at the resampled states (θ, θ̇) of the integrated arc:
θ̈ by ABA, the hip moment by CRBA + bias (checked by RNEA), the GRF split by induced accelerations (for IP and HAT
exactly McGrath Eq 16–19 and 30), positions and velocities by forward kinematics.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from typing import Literal, get_args

import numpy as np

from ..body import REFERENCE_HEIGHT_M, Subject
from ..dynamics import (
    com_series,
    frame_kinematics_series,
    grf_by_cause_series,
    load_model,
    mechanical_energy_series,
    root_wrench_series,
)
from ..errors import InfeasibleGait, InvalidInput, NumericalFailure
from .dynamics import StanceDynamics
from .energy import energy_arc
from .integrators import ADAPTIVE_METHODS, DEFAULT_DT_S, DEFAULT_METHOD, DT_RANGE_S, METHODS
from .presets import DEFAULT_PRESET, Gait, resolve_gait
from .shooting import initial_angle, shoot

__all__ = ["simulate_step", "StepResult", "StepSummary", "StepChecks", "StanceModelName", "STANCE_MODEL_NAMES",
           "DEFAULT_STANCE_MODEL", "SAMPLES_RANGE", "SERVICE_SAMPLES_RANGE", "DEFAULT_SAMPLES"]

#: The models the stance step is defined for (McGrath et al. 2015 Fig. 1a, 1b).
StanceModelName = Literal["ip", "hat"]
STANCE_MODEL_NAMES: tuple[str, ...] = get_args(StanceModelName)
DEFAULT_STANCE_MODEL = "hat"
#: Output samples the library accepts, and the tighter range the HTTP service accepts: with ``DT_RANGE_S`` the
#: worst service request (rk4 at 1e-4 s, 2001 samples) stays inside half the CPU budget
#: (tests/api/test_worst_case_budget.py).
SAMPLES_RANGE = (2, 10_001)
SERVICE_SAMPLES_RANGE = (2, 2001)
DEFAULT_SAMPLES = 101


@dataclass(frozen=True)
class StepSummary:
    initial_angle_rad: float
    initial_angular_velocity_rad_per_s: float
    final_angular_velocity_rad_per_s: float
    step_time_s: float
    step_length_m: float
    cadence_steps_per_min: float
    walking_speed_m_per_s: float
    mean_vertical_grf_bw: float          # fraction of body weight (1.0 = body weight), time mean over the step
    peak_vertical_grf_bw: float
    min_vertical_grf_bw: float
    peak_hip_moment_N_m: float           # max |M|
    aba_calls: int
    integrations: int


@dataclass(frozen=True)
class StepChecks:
    """Consistency checks (max over samples). ``rnea_*``: inverse dynamics of the simulated trajectory;
    ``grf_split_residual_N``: |total − Σ parts|; ``grf_newton_vs_rnea_N``: induced-acceleration total vs the RNEA
    root wrench; ``energy_drift_relative``: IP only (conservative), max |E − E0| / E0 (None for the HAT, whose hip
    moment does work); ``arc_end_error_rad`` and ``step_time_error_s`` against the targets."""

    rnea_pivot_torque_N_m: float
    rnea_hip_moment_residual_N_m: float
    grf_split_residual_N: float
    grf_newton_vs_rnea_N: float
    energy_drift_relative: float | None
    arc_end_error_rad: float
    step_time_error_s: float


@dataclass
class StepResult:
    """Result of :func:`simulate_step`. Arrays have shape (samples,) unless noted; ``*_xy`` arrays (samples, 2) hold
    (x, y). The array names are the papers' symbols, so their units are stated here: ``t`` [s], ``step_percent`` and
    ``gait_cycle_percent`` [%], ``theta`` [rad], ``theta_dot`` [rad/s], ``theta_ddot`` [rad/s²], ``*_position_xy``
    [m], ``*_velocity_xy`` [m/s], ``grf*_xy`` [N], ``hip_moment`` [N·m] (McGrath's M, flexion positive).
    :meth:`curves` gives the same arrays named with their units."""

    success: bool
    status: int
    message: str
    model: str
    gait: Gait
    integrator: str
    dt_s: float | None
    subject: Subject
    body_mass_kg: float
    gravity_m_s2: float
    t: np.ndarray = field(repr=False)
    step_percent: np.ndarray = field(repr=False)
    gait_cycle_percent: np.ndarray = field(repr=False)
    theta: np.ndarray = field(repr=False)
    theta_dot: np.ndarray = field(repr=False)
    theta_ddot: np.ndarray = field(repr=False)
    hip_position_xy: np.ndarray = field(repr=False)
    hip_velocity_xy: np.ndarray = field(repr=False)
    com_position_xy: np.ndarray = field(repr=False)
    com_velocity_xy: np.ndarray = field(repr=False)
    grf_xy: np.ndarray = field(repr=False)
    grf_gravitational_xy: np.ndarray = field(repr=False)
    grf_centripetal_xy: np.ndarray = field(repr=False)
    grf_muscular_xy: np.ndarray = field(repr=False)
    hip_moment: np.ndarray = field(repr=False)   # McGrath's M [N·m], flexion positive
    summary: StepSummary
    checks: StepChecks

    @property
    def body_weight_N(self) -> float:
        return self.body_mass_kg * self.gravity_m_s2

    @property
    def hip_moment_per_kg(self) -> np.ndarray:
        """McGrath's M normalised by body mass [N·m/kg]."""
        return self.hip_moment / self.body_mass_kg

    def bw(self, xy: np.ndarray) -> np.ndarray:
        """A force array as a fraction of body weight."""
        return xy / self.body_weight_N

    def curves(self) -> dict[str, np.ndarray]:
        """Every per-sample curve as a 1-D array named with its unit, planar quantities split into x and y (the
        names of the service's ``curves``): e.g. ``theta_rad``, ``hip_velocity_x_m_per_s``, ``grf_y_N``,
        ``grf_y_bw`` (fraction of body weight), ``hip_moment_N_m_per_kg``."""
        out = {"time_s": self.t, "step_percent": self.step_percent, "gait_cycle_percent": self.gait_cycle_percent,
               "theta_rad": self.theta, "theta_dot_rad_per_s": self.theta_dot, "theta_ddot_rad_per_s2": self.theta_ddot}
        for name, xy, unit in _XY_CURVES:
            arr = getattr(self, xy)
            out[f"{name}_x_{unit}"], out[f"{name}_y_{unit}"] = arr[:, 0], arr[:, 1]
        bw = self.body_weight_N
        out["grf_x_bw"], out["grf_y_bw"] = self.grf_xy[:, 0] / bw, self.grf_xy[:, 1] / bw
        out["hip_moment_N_m"], out["hip_moment_N_m_per_kg"] = self.hip_moment, self.hip_moment_per_kg
        return out


#: (curve name, StepResult attribute (n, 2), unit) of the planar curves.
_XY_CURVES = (("hip_position", "hip_position_xy", "m"), ("hip_velocity", "hip_velocity_xy", "m_per_s"),
              ("com_position", "com_position_xy", "m"), ("com_velocity", "com_velocity_xy", "m_per_s"),
              ("grf", "grf_xy", "N"), ("grf_gravitational", "grf_gravitational_xy", "N"),
              ("grf_centripetal", "grf_centripetal_xy", "N"), ("grf_muscular", "grf_muscular_xy", "N"))


def simulate_step(model: str = DEFAULT_STANCE_MODEL, subject: Subject | None = None,
                  gait: Gait | str | dict | None = DEFAULT_PRESET, *, integrator: str = DEFAULT_METHOD,
                  dt_s: float | None = None, samples: int = DEFAULT_SAMPLES) -> StepResult:
    """Simulate one stance step of ``model`` (``"ip"`` or ``"hat"``) for ``subject`` walking with ``gait``.

    ``gait``: a preset name (``slow``, ``natural``, ``fast``; scaled to the subject's height), a dict with
    ``preset`` or ``cadence_steps_per_min`` and ``step_length_m``, or a :class:`Gait`. ``integrator``: ``taylor2``,
    ``rk4`` (fixed ``dt_s``, default 1 ms) or ``dop853`` (adaptive; ``dt_s`` must be None). ``samples``: points
    resampled uniformly in time over the step, both ends included.
    Raises :class:`~gaitdyn.errors.InfeasibleGait` for set-ups the model cannot walk.
    """
    dt = _checked_options(model, integrator, dt_s, samples)
    subject = subject or Subject()
    gm = load_model(model, subject)
    scaled = subject.preset == "winter" and subject.height_m != REFERENCE_HEIGHT_M
    g = resolve_gait(gait, subject.height_m if scaled else None)
    theta0, w0, arc, n_int, shoot_aba = _shot(model, subject, g, integrator, dt)
    T = g.step_time_s
    if not arc.reached:
        return _failed(model, g, integrator, dt, subject, gm, arc.message)
    sd = StanceDynamics(gm)
    t, theta, omega = _resampled(arc, T, samples)
    out = _outputs(sd, theta, omega)
    mass, grav = gm.total_mass_kg, gm.gravity_m_s2
    bw = out["grf"][:, 1] / (mass * grav)
    if bw.min() < 0:
        raise InfeasibleGait("gait.cadence_steps_per_min", g.cadence_steps_per_min,
                             f"the stance leg would have to pull on the ground (vertical GRF down to "
                             f"{bw.min():.2f} body weights): walk slower or take longer steps",
                             "a cadence at which the vertical GRF stays positive")
    summary = StepSummary(
        initial_angle_rad=theta0, initial_angular_velocity_rad_per_s=float(w0),
        final_angular_velocity_rad_per_s=float(omega[-1]), step_time_s=float(arc.t_end),
        step_length_m=g.step_length_m, cadence_steps_per_min=g.cadence_steps_per_min,
        walking_speed_m_per_s=g.step_length_m / T, mean_vertical_grf_bw=float(_time_mean(t, bw)),
        peak_vertical_grf_bw=float(bw.max()), min_vertical_grf_bw=float(bw.min()),
        peak_hip_moment_N_m=float(np.max(np.abs(out["M"]))), aba_calls=shoot_aba + sd.aba_calls, integrations=n_int)
    checks = _checks(out, sd.hat, float(abs(theta[-1] + theta0)), float(abs(arc.t_end - T)))
    pct = 100.0 * t / T
    return StepResult(True, 0, arc.message, model, g, integrator, None if integrator in ADAPTIVE_METHODS else dt, subject,
                      mass, grav, t, pct, 5.0 + 0.5 * pct, theta, omega, out["alpha"], out["hip_p"], out["hip_v"],
                      out["com_p"], out["com_v"], out["grf"], out["grav"], out["cent"], out["musc"], out["M"],
                      summary, checks)



#: Shootings kept per (model, subject, gait, integrator, dt): a repeated set-up (a preset asked for again, the same
#: patient with other output options) reuses its arc and pays only the per-sample outputs.
SHOT_CACHE_SIZE = 256


@lru_cache(maxsize=SHOT_CACHE_SIZE)
def _shot(model: str, subject: Subject, g: Gait, integrator: str, dt: float | None):
    """(θ0, θ̇0, arc, integrations, ABA calls) of the shooting for this set-up (deterministic, so cached; an
    infeasible set-up raises and is not cached). The step's ``aba_calls`` counts these ABA evaluations plus its
    outputs', whether the arc was computed now or earlier."""
    gm = load_model(model, subject)
    theta0 = initial_angle(g.step_length_m, gm.body.segment("leg").length_m)
    sd = StanceDynamics(gm)
    if integrator == "energy":                 # the θ-domain solution: no time integration to shoot with
        w0, arc = energy_arc(sd, theta0, g.step_time_s)
        return theta0, w0, arc, 0, sd.aba_calls
    w0, arc, n_int = shoot(sd, theta0, g.step_time_s, integrator, dt)
    return theta0, w0, arc, n_int, sd.aba_calls


def _checked_options(model: str, integrator: str, dt_s: float | None, samples: int) -> float | None:
    """The fixed step to use [s] (None for dop853), or an error naming the request field: an unknown name (a typo) is
    InvalidInput, a set-up the model cannot walk is InfeasibleGait."""
    if model not in STANCE_MODEL_NAMES:
        raise InvalidInput("model", f"unknown stance model {model!r}: stance simulation is defined for the IP and HAT "
                                    f"models; allowed: {', '.join(STANCE_MODEL_NAMES)}")
    if integrator not in METHODS:
        raise InvalidInput("integrator.method",
                           f"unknown integrator {integrator!r}; allowed: {', '.join(METHODS)}")
    if integrator in ADAPTIVE_METHODS and dt_s is not None:
        raise InfeasibleGait("integrator.dt_s", dt_s, f"{integrator} chooses its own steps",
                             f"omit dt_s for {integrator}")
    if integrator == "energy":
        return None
    if dt_s is not None and not DT_RANGE_S[0] <= dt_s <= DT_RANGE_S[1]:
        raise InfeasibleGait("integrator.dt_s", dt_s, "out of the accepted range",
                             f"{DT_RANGE_S[0]:g} to {DT_RANGE_S[1]:g} s")
    if not (isinstance(samples, int) and SAMPLES_RANGE[0] <= samples <= SAMPLES_RANGE[1]):
        raise InfeasibleGait("samples", samples, "out of the accepted range", f"{SAMPLES_RANGE[0]} to {SAMPLES_RANGE[1]}")
    return dt_s if dt_s is not None else DEFAULT_DT_S[integrator]


def _resampled(arc, step_time_s: float, samples: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t [s], θ [rad], θ̇ [rad/s]) at ``samples`` instants uniform over the step, the last one the arc's end."""
    t = np.linspace(0.0, step_time_s, samples)
    theta, omega = (np.asarray(x, dtype=float) for x in arc.state(t))
    th_end, om_end = arc.state(np.array([arc.t_end]))
    theta[-1], omega[-1] = float(np.ravel(th_end)[0]), float(np.ravel(om_end)[0])
    t[-1] = arc.t_end                           # = T to round-off after the shooting
    return t, theta, omega


def _checks(out: dict, hat: bool, arc_end_error_rad: float, step_time_error_s: float) -> StepChecks:
    e_drift = None
    if not hat:                                 # the IP is conservative: its energy must not drift
        E = out["energy"]
        e_drift = float(np.max(np.abs(E - E[0])) / abs(E[0]))
    return StepChecks(
        rnea_pivot_torque_N_m=float(np.max(np.abs(out["rnea_pivot"]))),
        rnea_hip_moment_residual_N_m=float(np.max(np.abs(out["rnea_hip"] + out["M"]))),
        grf_split_residual_N=float(np.max(out["split_residual"])),
        grf_newton_vs_rnea_N=float(np.max(np.abs(out["grf"] - out["grf_rnea"]))),
        energy_drift_relative=e_drift, arc_end_error_rad=arc_end_error_rad, step_time_error_s=step_time_error_s)


def _time_mean(t, y):
    return np.trapezoid(y, t) / (t[-1] - t[0])


def _outputs(sd: StanceDynamics, theta: np.ndarray, omega: np.ndarray) -> dict:
    """Every per-sample quantity at the resampled states (θ, θ̇) of the arc (module docstring), through the
    ``gaitdyn.dynamics`` series helpers; arrays of shape (n,) or (n, 2)."""
    gm = sd.gm
    alpha, tau_hip, M, h, G = sd.terms_series(theta, omega)   # α, τ_hip and the M, bias, gravity (batched)
    Q, V, A = theta[:, None] * sd.d, omega[:, None] * sd.d, alpha[:, None] * sd.d
    TAU = np.zeros((len(theta), gm.nv))
    if sd.hat:
        TAU[:, -1] = tau_hip
    split = grf_by_cause_series(gm, Q, V, TAU, crba_upper=M, bias=h, gravity=G)
    inverse = root_wrench_series(gm, Q, V, A)        # inverse dynamics check of the simulated motion, GRF route 3
    hip_p, hip_v = frame_kinematics_series(gm, "hip_center", Q, V)
    com = com_series(gm, Q, V)
    out = {"alpha": alpha, "M": -tau_hip,             # M = −τ_hip (gaitdyn.body.catalog)
           "hip_p": hip_p, "hip_v": hip_v, "com_p": com.p, "com_v": com.v,
           "grf": split.total, "grav": split.gravity, "cent": split.velocity,
           "musc": split.joints["hip"] if sd.hat else np.zeros_like(split.total),
           "grf_rnea": inverse.force_N, "rnea_pivot": inverse.tau[:, 0],
           "rnea_hip": inverse.tau[:, 1] if sd.hat else np.zeros(len(theta)),
           "split_residual": split.residual_N,
           # energy is conserved only by the IP
           "energy": np.zeros(len(theta)) if sd.hat else mechanical_energy_series(gm, Q, V)}
    for k, arr in out.items():
        if not np.all(np.isfinite(arr)):
            raise NumericalFailure("simulate_step", f"non-finite {k}")
    return out


def _failed(model, g, integrator, dt, subject, gm, message) -> StepResult:
    e = np.zeros(0)
    e2 = np.zeros((0, 2))
    nan = float("nan")
    s = StepSummary(nan, nan, nan, nan, g.step_length_m, g.cadence_steps_per_min, nan, nan, nan, nan, nan, 0, 0)
    c = StepChecks(nan, nan, nan, nan, None, nan, nan)
    return StepResult(False, -1, message, model, g, integrator, dt, subject, gm.total_mass_kg, gm.gravity_m_s2,
                      e, e, e, e, e, e, e2, e2, e2, e2, e2, e2, e2, e2, e, s, c)
