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

import threading
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
from scipy.interpolate import CubicSpline

from ..errors import InvalidInput, NumericalFailure
from .core import per_model
from .loading import GaitModel

__all__ = ["floating_base_motion", "inverse_dynamics", "InverseDynamics", "segment_angle", "rnea_batch",
           "aba_batch", "mass_matrix_batch", "planar_chain", "generalized_external_forces", "PlanarJoint",
           "planar_points", "planar_velocities"]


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
    # One spline through every column (a spline per column gives the same bits: the banded solve treats each
    # right-hand side alone), its first and second derivatives evaluated once.
    k = H.shape[1]
    sp = CubicSpline(t, np.concatenate([P, phi[:, None], H], axis=1), axis=0)
    d1, d2 = sp(t, 1), sp(t, 2)
    pd, pdd, w, wd = d1[:, 0:2], d2[:, 0:2], d1[:, 2], d2[:, 2]
    c, s = np.cos(phi), np.sin(phi)
    v_lin = np.stack([c * pd[:, 0] + s * pd[:, 1], -s * pd[:, 0] + c * pd[:, 1]], axis=1)
    a_lin = np.stack([c * pdd[:, 0] + s * pdd[:, 1], -s * pdd[:, 0] + c * pdd[:, 1]], axis=1)
    a_lin += w[:, None] * np.stack([v_lin[:, 1], -v_lin[:, 0]], axis=1)
    if k:
        Hd = d1[:, 3:] if hinge_v is None else np.asarray(hinge_v, float)
        Hdd = d2[:, 3:] if hinge_a is None else np.asarray(hinge_a, float)
    else:
        Hd = Hdd = H
    q = np.concatenate([P, c[:, None], s[:, None], H], axis=1)
    v = np.concatenate([v_lin, w[:, None], Hd], axis=1)
    a = np.concatenate([a_lin, wd[:, None], Hdd], axis=1)
    return q, v, a


def columns(*cols) -> np.ndarray:
    """``np.stack(cols, axis=1)`` of equal-length 1-D float arrays, without its dispatch (the same values)."""
    out = np.empty((cols[0].shape[0], len(cols)))
    for k, col in enumerate(cols):
        out[:, k] = col
    return out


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


def inverse_dynamics(gm: GaitModel, q, v, a, forces: dict | None = None, *, batched: bool | None = None
                     ) -> InverseDynamics:
    """RNEA at every sample with external forces ``{joint_name: (f_W (n, 2) [N], p_W (n, 2) [m][, m_z (n,) [N·m]])}``:
    a planar force acting at a world point on that joint's body, plus an optional pure couple about z. Several
    entries may name the same body through ``{"body#k": ...}`` keys (the text after ``#`` is ignored).
    Requires a floating-base model.

    Two routes, agreeing to round-off (``tests/dynamics/test_batched_inverse.py``):

    - batched (``batched=True``): τ = RNEA(q, v, a) − Σ_b J_bᵀ F_b, the RNEA of the whole trial in one C++ call
      (``pin.rneaInParallel``, bit-equal to ``pin.rnea``) and the external forces folded in as generalised forces
      from a planar forward kinematics vectorised over the samples (:func:`generalized_external_forces`); ~10× faster
      per frame. A model that is not a planar tree of hinges, sliders and a planar root falls back to the other route.
    - per frame (``batched=False``): RNEA with ``fext`` (each wrench moved into its body frame) frame by frame.

    The default (``None``) takes the batched route when no external forces are given — it is then bit-equal to the
    per-frame one — and the per-frame route otherwise: with forces the two sum in a different order, which moves
    quantities that are pure round-off (a whole-body residual of ~1e-12 N) and results a downstream optimiser
    amplifies, so callers opt in."""
    model = gm.model
    if not gm.floating_base:
        raise InvalidInput("model", "inverse_dynamics needs a model with a planar floating base")
    q, v, a = (np.asarray(x, float) for x in (q, v, a))
    n = q.shape[0]
    if q.shape != (n, model.nq) or v.shape != (n, model.nv) or a.shape != (n, model.nv):
        raise InvalidInput("trajectory", f"q must be (n, {model.nq}), v and a (n, {model.nv})")
    if not (np.isfinite(q).all() and np.isfinite(v).all() and np.isfinite(a).all()):
        raise InvalidInput("trajectory", "q, v and a must be finite")
    F_W = _world_wrenches(model, forces or {}, n)
    use_batch = (not F_W) if batched is None else batched
    chain = planar_chain(model) if use_batch and F_W else None
    if use_batch and (chain is not None or not F_W):      # batched RNEA in C++, external forces folded in as Jᵀ f
        tau = rnea_batch(model, q, v, a)
        if F_W:
            tau -= generalized_external_forces(chain, q, F_W, model.nv)
    else:                                                 # RNEA with fext, frame by frame
        tau = _rnea_fext_per_frame(model, _thread_data(model), q, v, a, F_W)
    return _result(model, q, tau)


def _result(model: pin.Model, q: np.ndarray, tau: np.ndarray) -> InverseDynamics:
    """The torques, checked finite, with the base's residual force in the world frame and its moment."""
    if not np.isfinite(tau).all():
        raise NumericalFailure("inverse_dynamics", "non-finite torques")
    c, s = q[:, 2], q[:, 3]
    base_f = columns(c * tau[:, 0] - s * tau[:, 1], s * tau[:, 0] + c * tau[:, 1])
    return InverseDynamics(tau, base_f, tau[:, 2].copy(), _joint_names(model))


def with_external_forces(gm: GaitModel, free: InverseDynamics, q, v, a, forces: dict) -> InverseDynamics:
    """``inverse_dynamics(gm, q, v, a, forces, batched=True)`` given ``free = inverse_dynamics(gm, q, v, a)`` of the
    same trajectory: the batched route's τ = RNEA(q, v, a) − Σ_b J_bᵀ F_b with the RNEA taken from ``free`` instead
    of a second C++ sweep (bit-equal: the same RNEA values, the same subtraction). The forces are checked as there;
    a model the planar kinematics does not cover takes ``inverse_dynamics`` itself."""
    model = gm.model
    q = np.asarray(q, float)
    chain = planar_chain(model)
    if chain is None or not forces or free.tau.shape != (q.shape[0], model.nv):
        return inverse_dynamics(gm, q, v, a, forces, batched=True)
    F_W = _world_wrenches(model, forces, q.shape[0])
    return _result(model, q, free.tau - generalized_external_forces(chain, q, F_W, model.nv))


def _world_wrenches(model: pin.Model, forces: dict, n: int) -> dict:
    """{joint id: (n, 6) world spatial force [f; moment about the world origin]} of ``inverse_dynamics``' external
    forces (each checked: a known joint, (n, 2) force and point, finite), empty without forces."""
    ids = {}
    for key, spec in forces.items():
        name = key.split("#")[0]
        if not model.existJointName(name):
            raise InvalidInput("forces", f"unknown joint {name!r}")
        f, p = np.asarray(spec[0], float), np.asarray(spec[1], float)
        mz = np.zeros(n) if len(spec) < 3 else np.asarray(spec[2], float).reshape(n)
        if f.shape != (n, 2) or p.shape != (n, 2):
            raise InvalidInput(f"forces[{name}]", "force and point must be (n, 2)")
        if not (np.isfinite(f).all() and np.isfinite(p).all() and np.isfinite(mz).all()):
            raise InvalidInput(f"forces[{name}]", "force, point and couple must be finite")
        ids.setdefault(model.getJointId(name), []).append((f, p, mz))
    F_W = {}
    for jid, specs in ids.items():
        F = np.zeros((n, 6))
        for f, p, mz in specs:
            F[:, 0:2] += f
            F[:, 5] += p[:, 0] * f[:, 1] - p[:, 1] * f[:, 0] + mz
        F_W[jid] = F
    return F_W


_NAMES: dict[int, tuple[pin.Model, tuple[str, ...]]] = {}


def _joint_names(model: pin.Model) -> tuple[str, ...]:
    """The names of the joints after the floating root, kept per model (read-only once built)."""
    return per_model(_NAMES, model, lambda: tuple(model.names[j] for j in range(2, model.njoints)))


def _rnea_fext_per_frame(model: pin.Model, data: pin.Data, q, v, a, F_W: dict) -> np.ndarray:
    """RNEA with the world wrenches ``F_W`` moved into each body frame (oMi⁻¹·F, as RNEA wants), frame by frame."""
    n = q.shape[0]
    tau = np.zeros((n, model.nv))
    fext = pin.StdVec_Force()
    for _ in range(model.njoints):
        fext.append(pin.Force.Zero())
    oMi, rnea, fk, Force = data.oMi, pin.rnea, pin.forwardKinematics, pin.Force   # looked up once
    bodies = [(jid, list(F)) for jid, F in F_W.items()]                           # row views, made once
    for i, (qi, vi, ai) in enumerate(zip(list(q), list(v), list(a), strict=True)):
        if bodies:
            fk(model, data, qi)
            for jid, rows in bodies:
                fext[jid] = oMi[jid].actInv(Force(rows[i]))
        tau[i] = rnea(model, data, qi, vi, ai, fext)
    return tau


_DATAS = threading.local()          # a pin.Data per model and thread for the per-frame route (never shared across threads)


def _thread_data(model: pin.Model) -> pin.Data:
    """This thread's ``pin.Data`` for ``model`` (creating one costs ~50-100 µs, more than a short trajectory's RNEA;
    RNEA and forward kinematics overwrite every entry they read, so reuse does not change a bit)."""
    datas = getattr(_DATAS, "by_model", None)
    if datas is None:
        datas = _DATAS.by_model = {}
    return per_model(datas, model, model.createData, 64)


_POOLS = threading.local()          # a pin.ModelPool (its own Data) per model and thread: never shared across threads


def _pool(model: pin.Model):
    """This thread's ``pin.ModelPool`` (a copy of the model with its own Data) for ``model``: the model must not
    change after its first batched call — gaitdyn's models are read-only once built (``gaitdyn.dynamics.loading``)."""
    pools = getattr(_POOLS, "by_model", None)
    if pools is None:
        pools = _POOLS.by_model = {}
    return per_model(pools, model, lambda: pin.ModelPool(model, 1), 64)


def _rows(model: pin.Model, out, n: int) -> np.ndarray:
    """(nv, n) from a batched call ((nv,) when n = 1) → (n, nv), C-ordered."""
    return np.ascontiguousarray(np.asarray(out).reshape(model.nv, n).T)


def rnea_batch(model: pin.Model, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
    """RNEA (no external forces) at every row of q (n, nq), v and a (n, nv) in one C++ loop
    (``pin.rneaInParallel`` on one thread, same kernel as ``pin.rnea``); returns (n, nv). The ``pin.ModelPool`` (a copy
    of the model) is kept per model and thread (:func:`_pool`)."""
    pool = _pool(model)
    if q.shape[0] == 0:
        return np.zeros((0, model.nv))
    Q, V, A = (np.asfortranarray(x.T) for x in (q, v, a))
    return _rows(model, pin.rneaInParallel(1, pool, Q, V, A), q.shape[0])


def aba_batch(model: pin.Model, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """Forward dynamics (ABA, no external forces) at every row of q (n, nq), v and tau (n, nv) in one C++ loop
    (``pin.abaInParallel`` on one thread; equal to ``pin.aba`` to round-off, not bit for bit: its own ABA variant);
    returns the accelerations (n, nv)."""
    pool = _pool(model)
    if q.shape[0] == 0:
        return np.zeros((0, model.nv))
    Q, V, T = (np.asfortranarray(x.T) for x in (q, v, tau))
    return _rows(model, pin.abaInParallel(1, pool, Q, V, T), q.shape[0])


def mass_matrix_batch(model: pin.Model, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The joint-space inertia M(q) (n, nv, nv) and the generalised gravity G(q) (n, nv) at every row of q, from
    nv + 1 batched RNEA sweeps: G = RNEA(q, 0, 0), and column j of M = RNEA(q, 0, e_j) of the model without gravity
    (RNEA is linear in a at zero velocity and zero gravity: no subtraction of G, whose size would cost M's small
    entries their digits). Both triangles are filled; equal to ``pin.crba`` to round-off
    (tests/dynamics/test_batched_series.py)."""
    n, nv = q.shape[0], model.nv
    zero = np.zeros((n, nv))
    G = rnea_batch(model, q, zero, zero)
    weightless = _weightless(model)
    M = np.empty((n, nv, nv))
    for j in range(nv):
        e = np.zeros((n, nv))
        e[:, j] = 1.0
        M[:, :, j] = rnea_batch(weightless, q, zero, e)
    return M, G


_WEIGHTLESS: dict[int, tuple] = {}


def _weightless(model: pin.Model) -> pin.Model:
    """A copy of ``model`` with zero gravity, kept per model (read-only once built)."""
    def build():
        copy = pin.Model(model)
        copy.gravity = pin.Motion.Zero()
        return copy
    return per_model(_WEIGHTLESS, model, build, 64)


@dataclass(frozen=True)
class PlanarJoint:
    """A joint of a planar tree: ``kind`` ``planar`` (root: x, y, cos φ, sin φ), ``revolute`` (``sign`` +1 about +z,
    −1 about −z), ``prismatic`` (unit ``axis`` in its frame's xy plane) or ``fixed_z`` (moves out of the plane:
    no planar generalised force); its placement in the parent joint's frame as (angle about z, x, y)."""

    parent: int
    kind: str
    idx_q: int
    idx_v: int
    placement: tuple[float, float, float]
    sign: float = 1.0
    axis: tuple[float, float] = (1.0, 0.0)


_CHAINS: dict[int, tuple[pin.Model, tuple[PlanarJoint, ...] | None]] = {}


def planar_chain(model: pin.Model) -> tuple[PlanarJoint, ...] | None:
    """The model's joints (index 1 …) as :class:`PlanarJoint`, or None when some joint or placement leaves the
    sagittal plane (a rotation not about z, or a joint type the planar kinematics does not know)."""
    def build():
        out = []
        for i in range(1, model.njoints):
            out.append(_planar_joint(model, i))
            if out[-1] is None:
                return None
        return tuple(out)
    return per_model(_CHAINS, model, build)


def _planar_joint(model: pin.Model, i: int) -> PlanarJoint | None:
    M = model.jointPlacements[i]
    R = M.rotation
    if abs(R[2, 2] - 1.0) > 1e-12 or abs(R[0, 2]) > 1e-12 or abs(R[1, 2]) > 1e-12:
        return None
    place = (float(np.arctan2(R[1, 0], R[0, 0])), float(M.translation[0]), float(M.translation[1]))
    j = model.joints[i]
    name = j.shortname()
    base = {"parent": int(model.parents[i]), "idx_q": int(j.idx_q), "idx_v": int(j.idx_v), "placement": place}
    if name == "JointModelPlanar":
        return PlanarJoint(kind="planar", **base)
    if name == "JointModelRZ":
        return PlanarJoint(kind="revolute", **base)
    if name in ("JointModelPX", "JointModelPY"):
        return PlanarJoint(kind="prismatic", axis=(1.0, 0.0) if name == "JointModelPX" else (0.0, 1.0), **base)
    if name == "JointModelPZ":
        return PlanarJoint(kind="fixed_z", **base)
    if name in ("JointModelRevoluteUnaligned", "JointModelPrismaticUnaligned"):
        ax = np.asarray(j.extract().axis, float)
        if name == "JointModelRevoluteUnaligned" and abs(ax[0]) < 1e-12 and abs(ax[1]) < 1e-12 and ax[2] != 0:
            return PlanarJoint(kind="revolute", sign=float(np.sign(ax[2])), **base)
        if name == "JointModelPrismaticUnaligned" and abs(ax[2]) < 1e-12:
            return PlanarJoint(kind="prismatic", axis=(float(ax[0]), float(ax[1])), **base)
    return None


def planar_velocities(chain: tuple[PlanarJoint, ...], frames: list[tuple], v: np.ndarray) -> list[tuple]:
    """World angular velocity ω and origin velocity (vx, vy) of every joint frame at every sample, from
    :func:`_planar_placements`'s frames; index 0 is the universe (at rest)."""
    zero = np.zeros(v.shape[0])
    vel = [(zero, zero, zero)]
    for i, jt in enumerate(chain, start=1):
        w, vx, vy = vel[jt.parent]
        _, _, xp, yp = frames[jt.parent]
        c, s, x, y = frames[i]
        vx, vy = vx - w * (y - yp), vy + w * (x - xp)          # the parent's rotation carries the joint's origin
        if jt.kind == "planar":
            lx, ly = v[:, jt.idx_v], v[:, jt.idx_v + 1]        # in the joint's own (child) frame
            vx, vy, w = vx + c * lx - s * ly, vy + s * lx + c * ly, w + v[:, jt.idx_v + 2]
        elif jt.kind == "revolute":
            w = w + jt.sign * v[:, jt.idx_v]
        elif jt.kind == "prismatic":
            ux, uy = jt.axis
            vx, vy = vx + v[:, jt.idx_v] * (c * ux - s * uy), vy + v[:, jt.idx_v] * (s * ux + c * uy)
        vel.append((w, vx, vy))
    return vel


def planar_accelerations(chain: tuple[PlanarJoint, ...], frames: list[tuple], vel: list[tuple], v: np.ndarray,
                         a: np.ndarray) -> list[tuple]:
    """World angular acceleration α and origin acceleration (ax, ay) of every joint frame at every sample (index 0
    the universe): the parent's α × r − ω² r, plus for a sliding joint its Coriolis 2 ω × v_rel and its relative
    acceleration (the planar joint's a is the rate of its child-frame v, so a_rel = R a + ω_J ẑ × R v)."""
    zero = np.zeros(v.shape[0])
    acc = [(zero, zero, zero)]
    for i, jt in enumerate(chain, start=1):
        al, ax, ay = acc[jt.parent]
        w, _, _ = vel[jt.parent]
        _, _, xp, yp = frames[jt.parent]
        c, s, x, y = frames[i]
        rx, ry = x - xp, y - yp
        ax, ay = ax - al * ry - w * w * rx, ay + al * rx - w * w * ry
        if jt.kind == "planar":
            lvx, lvy = c * v[:, jt.idx_v] - s * v[:, jt.idx_v + 1], s * v[:, jt.idx_v] + c * v[:, jt.idx_v + 1]
            lax, lay = c * a[:, jt.idx_v] - s * a[:, jt.idx_v + 1], s * a[:, jt.idx_v] + c * a[:, jt.idx_v + 1]
            wj = v[:, jt.idx_v + 2]
            ax, ay = ax + lax - wj * lvy - 2 * w * lvy, ay + lay + wj * lvx + 2 * w * lvx
            al = al + a[:, jt.idx_v + 2]
        elif jt.kind == "revolute":
            al = al + jt.sign * a[:, jt.idx_v]
        elif jt.kind == "prismatic":
            ux, uy = jt.axis
            uwx, uwy = c * ux - s * uy, s * ux + c * uy
            d1, d2 = v[:, jt.idx_v], a[:, jt.idx_v]
            ax, ay = ax + d2 * uwx - 2 * w * d1 * uwy, ay + d2 * uwy + 2 * w * d1 * uwx
        acc.append((al, ax, ay))
    return acc


def planar_points(chain: tuple[PlanarJoint, ...], q: np.ndarray, v: np.ndarray, points: list[tuple[int, float, float]],
                  a: np.ndarray | None = None) -> list[tuple]:
    """World position and velocity ((n, 2), (n, 2)) — and, given ``a``, acceleration (n, 2) — of points fixed in
    joint frames, ``(joint id, x, y)`` in that frame, at every sample, from one vectorised planar forward
    kinematics."""
    frames = _planar_placements(chain, q)
    vel = planar_velocities(chain, frames, v)
    acc = None if a is None else planar_accelerations(chain, frames, vel, v, a)
    out = []
    for jid, px, py in points:
        c, s, x, y = frames[jid]
        w, vx, vy = vel[jid]
        rx, ry = c * px - s * py, s * px + c * py
        pv = (np.stack([x + rx, y + ry], axis=1), np.stack([vx - w * ry, vy + w * rx], axis=1))
        if acc is not None:
            al, ax, ay = acc[jid]
            pv += (np.stack([ax - al * ry - w * w * rx, ay + al * rx - w * w * ry], axis=1),)
        out.append(pv)
    return out


def clear_reuse() -> None:
    """Forget this thread's last planar placements (benchmarks timing repeated calls with equal inputs)."""
    _LAST_PLACEMENTS.entry = None


_LAST_PLACEMENTS = threading.local()     # (chain, q's shape and bytes, frames) of the last call in this thread


def _planar_placements(chain: tuple[PlanarJoint, ...], q: np.ndarray) -> list[tuple]:
    """World frame of every joint at every sample: (cos φ, sin φ, x, y) arrays (n,), after the joint's motion;
    index 0 is the universe. The last result is kept per thread and returned again for an equal chain (the frames
    depend on its values only: models differing in mass share them) and equal q values (a cycle's COM and its
    external forces share one q): callers only read the frames."""
    q = np.asarray(q, float)
    key = q.tobytes()
    last = getattr(_LAST_PLACEMENTS, "entry", None)
    if last is not None and last[1] == q.shape and last[2] == key and (last[0] is chain or last[0] == chain):
        return last[3]
    frames = _compute_placements(chain, q)
    _LAST_PLACEMENTS.entry = (chain, q.shape, key, frames)
    return frames


def _compute_placements(chain: tuple[PlanarJoint, ...], q: np.ndarray) -> list[tuple]:
    n = q.shape[0]
    one, zero = np.ones(n), np.zeros(n)
    frames = [(one, zero, zero, zero)]
    for jt in chain:
        c, s, x, y = frames[jt.parent]
        th, tx, ty = jt.placement
        x, y = x + c * tx - s * ty, y + s * tx + c * ty
        if th != 0.0:
            ct, st = np.cos(th), np.sin(th)
            c, s = c * ct - s * st, s * ct + c * st
        if jt.kind == "planar":
            qx, qy, qc, qs = (q[:, jt.idx_q + k] for k in range(4))
            x, y = x + c * qx - s * qy, y + s * qx + c * qy
            c, s = c * qc - s * qs, s * qc + c * qs
        elif jt.kind == "revolute":
            qc, qs = np.cos(q[:, jt.idx_q]), jt.sign * np.sin(q[:, jt.idx_q])
            c, s = c * qc - s * qs, s * qc + c * qs
        elif jt.kind == "prismatic":
            d = q[:, jt.idx_q]
            ux, uy = jt.axis
            x, y = x + d * (c * ux - s * uy), y + d * (s * ux + c * uy)
        frames.append((c, s, x, y))
    return frames


def generalized_external_forces(chain: tuple[PlanarJoint, ...], q: np.ndarray, F_W: dict, nv: int) -> np.ndarray:
    """Σ_b J_bᵀ F_b (n, nv): the generalised forces of world wrenches ``F_W`` {joint id: (n, 6) [f; moment about the
    world origin]} on the bodies of those joints, from the planar kinematics. For each joint on a body's path to
    the root: a hinge takes the moment about its axis, (p − o) × f + m_z; a slider the force along its axis; the
    planar root the force in its own frame and the moment about its origin. A body's hinges are taken together as
    one (k, n) array operation (each column gets the same value as from its own expression; bodies in order)."""
    frames = _planar_placements(chain, q)
    out = np.zeros((nv, q.shape[0]))                 # built a coordinate per row; returned as its (n, nv) transpose
    for jid, F in F_W.items():
        fx, fy, mO = F[:, 0], F[:, 1], F[:, 5]
        hinges, idx, signs, others = _path(chain, jid)
        if hinges:
            x, y = _hinge_xy(frames, hinges)
            out[idx] += signs * (mO - (x * fy - y * fx))
        for k in others:
            jt = chain[k - 1]
            c, s, x, y = frames[k]
            if jt.kind == "prismatic":
                # the slider's axis in the world: its frame before the motion (sliding does not rotate)
                ux, uy = jt.axis
                out[jt.idx_v] += (c * ux - s * uy) * fx + (s * ux + c * uy) * fy
            elif jt.kind == "planar":
                out[jt.idx_v] += c * fx + s * fy
                out[jt.idx_v + 1] += -s * fx + c * fy
                out[jt.idx_v + 2] += mO - (x * fy - y * fx)
    return out.T


_LAST_HINGES = threading.local()      # (placements, {hinge ids: their stacked x, y}) of this thread's last call


def _hinge_xy(frames: list, hinges: tuple) -> tuple[np.ndarray, np.ndarray]:
    """The world x and y of these hinges' frames as (k, n) arrays, kept per thread for the same placements (the list
    :func:`_planar_placements` returns again for equal q); read-only."""
    last = getattr(_LAST_HINGES, "entry", None)
    if last is None or last[0] is not frames:
        last = _LAST_HINGES.entry = (frames, {})
    hit = last[1].get(hinges)
    if hit is None:
        hit = tuple(np.array([frames[k][i] for k in hinges]) for i in (2, 3))
        for arr in hit:
            arr.flags.writeable = False
        last[1][hinges] = hit
    return hit


_PATHS: dict[tuple[int, int], tuple] = {}


def _path(chain: tuple[PlanarJoint, ...], jid: int) -> tuple:
    """The joints from ``jid`` to the root: the hinges (ids, their v indices, their signs as a (k, 1) column) and
    the others (ids, in path order); kept per chain (read-only)."""
    hit = _PATHS.get((id(chain), jid))
    if hit is not None and hit[0] is chain:
        return hit[1]
    hinges, others, k = [], [], jid
    while k > 0:
        (hinges if chain[k - 1].kind == "revolute" else others).append(k)
        k = chain[k - 1].parent
    idx = np.array([chain[k - 1].idx_v for k in hinges], dtype=int)
    signs = np.array([[chain[k - 1].sign] for k in hinges])
    out = (tuple(hinges), idx, signs, tuple(others))
    if len(_PATHS) > 1024:
        _PATHS.clear()
    _PATHS[(id(chain), jid)] = (chain, out)
    return out
