"""Whole-body and segment-chain inverse dynamics with a planar floating base and measured external forces.

A planar floating base (``pin.JointModelPlanar``) has q = (x, y, cos φ, sin φ) and v = (vₓ, v_y, ω) with the
linear velocity in the base's LOCAL frame; Pinocchio's joint acceleration is the time derivative of that v. For a
base at world position p(t) with orientation φ(t) and R(φ) its rotation:

    v_lin = Rᵀ ṗ,    a_lin = d/dt (Rᵀ ṗ) = Rᵀ p̈ + φ̇ (v_lin,y, −v_lin,x).

``inverse_dynamics`` runs RNEA with the given external forces (each a planar force at a world point on a named
joint's body). Its base entries are the wrench the world would have to apply at the base to produce the motion:
for a chain cut at a joint (a leg with its base at the hip) that is the proximal joint's reaction force and moment;
for a whole body it is the residual of the prescribed motion (zero when the external forces are consistent).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from scipy.interpolate import CubicSpline

from ..errors import InvalidInput, NumericalFailure
from .loading import GaitModel

__all__ = ["floating_base_motion", "inverse_dynamics", "InverseDynamics", "segment_angle"]


def segment_angle(low_xy: np.ndarray, high_xy: np.ndarray) -> np.ndarray:
    """Angle β from vertical, counter-clockwise positive, of the segment from ``low`` to ``high`` points (unwrapped):
    u = (−sin β, cos β) ⇒ β = atan2(−uₓ, u_y)."""
    d = np.asarray(high_xy, float) - np.asarray(low_xy, float)
    return np.unwrap(np.arctan2(-d[..., 0], d[..., 1]))


def floating_base_motion(t, base_xy, base_angle, hinge_q=None, *, hinge_v=None, hinge_a=None):
    """q (n, 4 + k), v and a (n, 3 + k) for a planar floating base from time samples, derivatives from not-a-knot
    cubic splines (``scipy.interpolate.CubicSpline``) unless hinge velocities/accelerations are given."""
    t = np.asarray(t, float)
    P = np.asarray(base_xy, float)
    phi = np.asarray(base_angle, float)
    n = t.size
    H = np.zeros((n, 0)) if hinge_q is None else np.asarray(hinge_q, float).reshape(n, -1)
    if P.shape != (n, 2) or phi.shape != (n,):
        raise InvalidInput("base", "base_xy must be (n, 2) and base_angle (n,)")
    sp, sphi = CubicSpline(t, P, axis=0), CubicSpline(t, phi)
    pd, pdd, w, wd = sp(t, 1), sp(t, 2), sphi(t, 1), sphi(t, 2)
    c, s = np.cos(phi), np.sin(phi)
    v_lin = np.stack([c * pd[:, 0] + s * pd[:, 1], -s * pd[:, 0] + c * pd[:, 1]], axis=1)
    a_lin = np.stack([c * pdd[:, 0] + s * pdd[:, 1], -s * pdd[:, 0] + c * pdd[:, 1]], axis=1)
    a_lin += w[:, None] * np.stack([v_lin[:, 1], -v_lin[:, 0]], axis=1)
    if H.shape[1]:
        sh = CubicSpline(t, H, axis=0)
        Hd = sh(t, 1) if hinge_v is None else np.asarray(hinge_v, float)
        Hdd = sh(t, 2) if hinge_a is None else np.asarray(hinge_a, float)
    else:
        Hd = Hdd = H
    q = np.concatenate([P, c[:, None], s[:, None], H], axis=1)
    v = np.concatenate([v_lin, w[:, None], Hd], axis=1)
    a = np.concatenate([a_lin, wd[:, None], Hdd], axis=1)
    return q, v, a


@dataclass
class InverseDynamics:
    """``tau`` (n, nv): joint torques [N·m] (base entries in the base frame); ``base_force_W`` (n, 2) [N] and
    ``base_moment`` (n,) [N·m, about the base origin]: the wrench the world must apply at the base."""

    tau: np.ndarray
    base_force_W: np.ndarray
    base_moment: np.ndarray
    joint_names: tuple[str, ...]

    def torque(self, joint: str) -> np.ndarray:
        return self.tau[:, 3 + self.joint_names.index(joint)]


def inverse_dynamics(gm: GaitModel, q, v, a, forces: dict | None = None) -> InverseDynamics:
    """RNEA at every sample with external forces ``{joint_name: (f_W (n, 2) [N], p_W (n, 2) [m][, m_z (n,) [N·m]])}``:
    a planar force acting at a world point on that joint's body, plus an optional pure couple about z. Several
    entries may name the same body through ``{"body#k": ...}`` keys (the text after ``#`` is ignored).
    Requires a floating-base model."""
    model = gm.model
    if not gm.floating_base:
        raise InvalidInput("model", "inverse_dynamics needs a model with a planar floating base")
    q, v, a = (np.asarray(x, float) for x in (q, v, a))
    n = q.shape[0]
    if q.shape != (n, model.nq) or v.shape != (n, model.nv) or a.shape != (n, model.nv):
        raise InvalidInput("trajectory", f"q must be (n, {model.nq}), v and a (n, {model.nv})")
    if not (np.all(np.isfinite(q)) and np.all(np.isfinite(v)) and np.all(np.isfinite(a))):
        raise InvalidInput("trajectory", "q, v and a must be finite")
    forces = forces or {}
    ids = {}
    for key, spec in forces.items():
        name = key.split("#")[0]
        if not model.existJointName(name):
            raise InvalidInput("forces", f"unknown joint {name!r}")
        f, p = np.asarray(spec[0], float), np.asarray(spec[1], float)
        mz = np.zeros(n) if len(spec) < 3 else np.asarray(spec[2], float).reshape(n)
        if f.shape != (n, 2) or p.shape != (n, 2):
            raise InvalidInput(f"forces[{name}]", "force and point must be (n, 2)")
        if not (np.all(np.isfinite(f)) and np.all(np.isfinite(p)) and np.all(np.isfinite(mz))):
            raise InvalidInput(f"forces[{name}]", "force, point and couple must be finite")
        ids.setdefault(model.getJointId(name), []).append((f, p, mz))
    # World spatial force per body, all samples at once (force, moment about the world origin), so the per-sample
    # loop only moves it into the body frame (oMi⁻¹·F, as RNEA wants) — the loop is Python-bound, keep it short.
    F_W = {}
    for jid, specs in ids.items():
        F = np.zeros((n, 6))
        for f, p, mz in specs:
            F[:, 0:2] += f
            F[:, 5] += p[:, 0] * f[:, 1] - p[:, 1] * f[:, 0] + mz
        F_W[jid] = F
    data = gm.data()
    tau = np.zeros((n, model.nv))
    fext = pin.StdVec_Force()
    for _ in range(model.njoints):
        fext.append(pin.Force.Zero())
    for i in range(n):
        if F_W:
            pin.forwardKinematics(model, data, q[i])
            for jid, F in F_W.items():
                fext[jid] = data.oMi[jid].actInv(pin.Force(F[i]))
        tau[i] = pin.rnea(model, data, q[i], v[i], a[i], fext)
    if not np.all(np.isfinite(tau)):
        raise NumericalFailure("inverse_dynamics", "non-finite torques")
    c, s = q[:, 2], q[:, 3]
    base_f = np.stack([c * tau[:, 0] - s * tau[:, 1], s * tau[:, 0] + c * tau[:, 1]], axis=1)
    names = tuple(model.names[j] for j in range(2, model.njoints))
    return InverseDynamics(tau, base_f, tau[:, 2].copy(), names)
