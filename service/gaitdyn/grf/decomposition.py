"""GRF decomposition for any model rooted at its stance contact and any trajectory (capability 2).

Given samples of q (and optionally v, a) over time, and the joint torques (given, or from inverse dynamics), the
GRF at every sample is split by cause into gravity, velocity (centripetal and Coriolis) and each joint's torque,
the parts summing to the total to round-off (``gaitdyn.dynamics.grf``; for the IP and HAT this is exactly
McGrath et al. 2015 Eq 16–19 and 30). The contact model is a pin (hinge) at the stance contact: the induced
accelerations, hence the split, depend on that choice (Chen 2006).

Derivatives: when v or a are not given they are taken from a not-a-knot cubic spline through the samples
(``scipy.interpolate.CubicSpline``), which needs at least 4 samples at strictly increasing times.
When torques are given, the total of the split is the GRF those torques *produce* (forward dynamics); it is
compared with the GRF the given kinematics require (Newton), and the difference is reported.

Plausibility (:mod:`.plausibility`): a motion no human body makes (joint speeds beyond 200 rad/s, accelerations beyond
1e5 rad/s², given torques beyond 50 N·m/kg) is refused naming its field and the allowed range; a result no gait
produces (beyond 10 body weights, the floor pulling, joints beyond sprinting) comes with ``quality.trustworthy``
False and its reasons, which ``warnings`` repeats with the cautions that leave the verdict unchanged.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, get_args

import numpy as np
from scipy.interpolate import CubicSpline

from ..body import Subject
from ..dynamics import (
    GaitModel,
    as_rows,
    com_acceleration_series,
    grf_by_cause_series,
    load_model,
    load_urdf,
    rnea_series,
)
from ..errors import InvalidInput, InvalidModel, NumericalFailure
from . import plausibility

__all__ = ["GRFDecomposition", "decompose_grf", "decomposition_model", "MAX_SAMPLES", "SERVICE_MAX_SAMPLES", "TauSource", "TAU_SOURCES",
           "TIME_RANGE_S", "TRAJECTORY_BOUND"]

#: Samples the library accepts, and the tighter bound of the HTTP service (CPU budget per case).
MAX_SAMPLES = 20_000
SERVICE_MAX_SAMPLES = 2000
#: Where the torques of a decomposition come from.
TauSource = Literal["given", "inverse_dynamics"]
TAU_SOURCES: tuple[str, ...] = get_args(TauSource)
#: Bounds of the trajectory values the service accepts: time [s]; |q|, |v|, |a|, |tau| [rad, rad/s, rad/s², N·m].
TIME_RANGE_S = (-1e4, 1e4)
TRAJECTORY_BOUND = 1e6
_TRAJECTORY = "trajectory"            # the request record the samples belong to: errors name trajectory.<field>


@dataclass
class GRFDecomposition:
    """Arrays (n, 2) in N unless noted; ``joints`` maps every hinge name to its part."""

    time_s: np.ndarray
    total: np.ndarray
    gravity: np.ndarray
    velocity: np.ndarray
    joints: dict[str, np.ndarray]
    tau: np.ndarray                   # (n, nv) torques used [N·m]
    tau_source: TauSource
    derivatives: str                  # how v and a were obtained
    kinematic_total: np.ndarray       # Newton GRF of the given (q, v, a)
    contact_model: str = "pin joint at the stance contact (the model's root hinge)"
    #: how far the result can be trusted (:func:`.plausibility.assess`): trustworthy, reasons, peaks, thresholds
    quality: dict = field(default_factory=dict)
    #: what to check before using the numbers: every quality reason first, then the cautions
    warnings: list[str] = field(default_factory=list)

    @property
    def split_residual_N(self) -> float:
        s = self.gravity + self.velocity + sum(self.joints.values(), np.zeros_like(self.total))
        return float(np.max(np.abs(self.total - s)))

    @property
    def dynamic_vs_kinematic_N(self) -> float:
        """Max |GRF produced by the torques − GRF required by the kinematics| (0 to round-off for ID torques)."""
        return float(np.max(np.abs(self.total - self.kinematic_total)))


def _wire(field: str) -> str:
    """The wire path of a trajectory field (``trajectory.q_rad``), as the errors name it."""
    return f"{_TRAJECTORY}.{field}"


def _matrix(x, n: int, width: int, name: str) -> np.ndarray:
    return as_rows(x, width, _wire(name), n)


def decomposition_model(model: str = "hat", subject: Subject | None = None, *, urdf: str | None = None) -> GaitModel:
    """The model of a decomposition: the built-in ``model`` for ``subject``, or, given ``urdf``, a caller's planar
    URDF (:func:`~gaitdyn.dynamics.load_urdf`); a refused URDF is an InvalidModel at ``model.urdf``, the offending
    element in its reason."""
    if urdf is None:
        return load_model(model, subject)
    try:
        return load_urdf(urdf)
    except InvalidModel as exc:
        raise InvalidModel("model.urdf", f"{exc.element}: {exc.reason}") from None


def _derivatives(t: np.ndarray, Q: np.ndarray, v, a, nv: int) -> tuple[np.ndarray, np.ndarray, str]:
    """V and A: given, or from not-a-knot cubic splines of q (and v); and how they were obtained."""
    n = t.size
    if v is None or a is None:
        if n < 4:
            raise InvalidInput(_wire("time_s"), "at least 4 samples are needed to differentiate q (or give v and a)")
        if np.any(np.diff(t) <= 0):
            raise InvalidInput(_wire("time_s"), "must be strictly increasing")
    q_spline = CubicSpline(t, Q, axis=0) if v is None else None     # one spline of q for both v and a
    V = _matrix(v, n, nv, "v_rad_per_s") if v is not None else q_spline(t, 1)
    if a is not None:
        A = _matrix(a, n, nv, "a_rad_per_s2")
    else:
        A = CubicSpline(t, V, axis=0)(t, 1) if v is not None else q_spline(t, 2)
    how = ("given" if v is not None and a is not None else
           "v and a from a cubic spline of q" if v is None and a is None else
           "a from a cubic spline of v" if a is None else "v from a cubic spline of q")
    return V, A, how


def decompose_grf(gm: GaitModel, time_s, q, v=None, a=None, tau=None) -> GRFDecomposition:
    """Split the GRF of trajectory (time_s [s], q [rad][, v [rad/s], a [rad/s²]]) on ``gm`` (a fixed-base model
    rooted at its contact), under torques ``tau`` [N·m] or those of inverse dynamics. Rows are samples, columns
    the model's coordinates in q order. Refusals are InvalidInput whose ``argument`` (and ``field_path``) is the
    failing field's wire path: ``trajectory.time_s``, ``trajectory.q_rad``, ``trajectory.v_rad_per_s``,
    ``trajectory.a_rad_per_s2``, ``trajectory.tau_N_m``, or ``model``; a physically impossible motion is an
    :class:`~.plausibility.ImpossibleMotion` (an InvalidInput with its ``allowed`` range). The result carries
    ``quality`` and ``warnings`` (:func:`.plausibility.assess`)."""
    model = gm.model
    if gm.floating_base or model.joints[1].nq != 1:
        raise InvalidInput("model", "the decomposition needs a model rooted at its stance contact by a hinge "
                                    "(use biped7, not biped7_floating)")
    t = np.array(time_s, dtype=np.float64).reshape(-1) if np.ndim(time_s) else np.zeros(0)
    n = t.size
    if not 1 <= n <= MAX_SAMPLES:
        raise InvalidInput(_wire("time_s"), f"needs 1 to {MAX_SAMPLES} samples, got {n}")
    if not np.all(np.isfinite(t)):
        raise InvalidInput(_wire("time_s"), "must be finite")
    Q = _matrix(q, n, model.nq, "q_rad")
    V, A, derivs = _derivatives(t, Q, v, a, model.nv)
    names = list(gm.joint_names)
    plausibility.check_motion(t, Q, V, A, v is not None, a is not None, names)     # no human moves so: refused
    if tau is None:
        TAU, source = rnea_series(gm, Q, V, A), "inverse_dynamics"
    else:
        TAU, source = _matrix(tau, n, model.nv, "tau_N_m"), "given"
        plausibility.check_torques(t, TAU, gm.total_mass_kg, names)
    split = grf_by_cause_series(gm, Q, V, TAU)
    mg = gm.total_mass_kg * np.array(model.gravity.linear[:2])
    kin = gm.total_mass_kg * com_acceleration_series(gm, Q, V, A) - mg      # Newton: the GRF the motion needs
    for arr in (split.total, split.gravity, split.velocity, kin, TAU, *split.joints.values()):
        if not np.all(np.isfinite(arr)):
            raise NumericalFailure("decompose_grf", "non-finite result")
    quality, warnings = plausibility.assess(plausibility.Decomposed(
        t, Q, V, A, TAU, split.total, kin, gm.total_mass_kg, gm.gravity_m_s2, tuple(names),
        splined=v is None or a is None, tau_given=tau is not None))
    return GRFDecomposition(t, split.total, split.gravity, split.velocity, split.joints, TAU, source, derivs, kin,
                            quality=quality, warnings=warnings)
