"""The rigid-body quantities of a whole trajectory: one Pinocchio call per sample, in one place.

Domains that need a quantity at every sample of a trajectory (the stance step's curves, a GRF decomposition, the
orthosis cycle) call these instead of looping over Pinocchio themselves. Arguments are arrays with one row per
sample — ``q`` (n, nq), ``v`` and ``a`` (n, nv), ``tau`` (n, nv) — checked once for shape and finiteness; each call
uses one ``pin.Data`` of its own; results are fresh arrays, checked finite. Planar quantities are (x, y) in the world
frame (x forward, y up) in SI units: positions [m], velocities [m/s], accelerations [m/s²], forces [N], moments
[N·m], torques [N·m or N], energies [J].

Equations: the whole-body COM p_com = Σ m_i c_i / m with its first and second time derivatives
(``pin.centerOfMass``); the root wrench is route 3 of :mod:`gaitdyn.dynamics.grf` (the spatial force RNEA transmits
through the root joint, in the world frame); the split by cause is :func:`gaitdyn.dynamics.grf.grf_by_cause` at
every sample (McGrath et al. 2015 Eq 16–19 and 30 in general form).
"""

from __future__ import annotations

import threading
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from ..errors import InvalidInput, NumericalFailure
from .core import _model, as_rows, per_model
from .inverse import (
    _planar_placements,
    mass_matrix_batch,
    planar_accelerations,
    planar_chain,
    planar_points,
    planar_velocities,
    rnea_batch,
)

__all__ = ["COMSeries", "RootWrenchSeries", "GRFSplitSeries", "com_series", "com_acceleration_series",
           "rnea_series", "root_wrench_series", "grf_by_cause_series", "frame_kinematics_series",
           "mechanical_energy_series"]


def _trajectory(model: pin.Model, q, v=None, a=None, *, a_name: str = "a") -> list[np.ndarray | None]:
    Q = as_rows(q, model.nq, "q")
    n = Q.shape[0]
    return [Q] + [None if x is None else as_rows(x, model.nv, nm, n) for x, nm in ((v, "v"), (a, a_name))]


def _checked(op: str, *arrays: np.ndarray) -> None:
    for arr in arrays:
        if not np.all(np.isfinite(arr)):
            raise NumericalFailure(op, "non-finite result (degenerate inertia or singular mass matrix?)")


@dataclass(frozen=True)
class COMSeries:
    """Whole-body COM per sample in the world frame: ``p`` [m], ``v`` [m/s] (n, 2); ``a`` [m/s²] (n, 2) when the
    accelerations were given, else None; ``mass_kg`` the model's total mass."""

    p: np.ndarray
    v: np.ndarray
    a: np.ndarray | None
    mass_kg: float


def com_series(m, q, v, a=None) -> COMSeries:
    """Position, velocity (and, given ``a``, acceleration) of the whole-body COM at every sample.

    A planar model's COM comes from one vectorised planar forward kinematics (Σ m_i c_i / m over the bodies, and
    its derivatives; equal to ``pin.centerOfMass`` to round-off, ``tests/dynamics/test_batched_series.py``); any
    other model from ``pin.centerOfMass`` at every sample."""
    model = _model(m)
    Q, V, A = _trajectory(model, q, v, a)
    n = Q.shape[0]
    chain = planar_chain(model) if n else None
    if chain is not None:
        p, vel, acc, total = _planar_com(model, chain, Q, V, A)
        _checked("centerOfMass", p, vel, *(() if acc is None else (acc,)))
        return COMSeries(p, vel, acc, total)
    data = model.createData()
    com, vcom, acom = data.com, data.vcom, data.acom         # the containers, looked up once (entries are views)
    p, vel, acc = np.zeros((n, 2)), np.zeros((n, 2)), None if A is None else np.zeros((n, 2))
    for i in range(n):
        if A is None:
            pin.centerOfMass(model, data, Q[i], V[i])
        else:
            pin.centerOfMass(model, data, Q[i], V[i], A[i])
            acc[i] = acom[0][:2]
        p[i], vel[i] = com[0][:2], vcom[0][:2]
    _checked("centerOfMass", p, vel, *(() if acc is None else (acc,)))
    return COMSeries(p, vel, acc, float(data.mass[0]) if n else 0.0)


_BODIES: dict[int, tuple] = {}


def _bodies(model: pin.Model) -> tuple:
    """(joint id, COM lever x, y, mass) of every body, the total mass, and the levers and masses as (nb, 1) columns;
    kept per model (read-only once built)."""
    def build():
        rows = tuple((i, float(model.inertias[i].lever[0]), float(model.inertias[i].lever[1]),
                      float(model.inertias[i].mass)) for i in range(1, model.njoints))
        cols = tuple(np.array([[r[k]] for r in rows]) for k in (1, 2, 3))     # lever x, lever y, mass: (nb, 1)
        for arr in cols:
            arr.flags.writeable = False
        return rows, float(sum(r[3] for r in rows)), cols
    return per_model(_BODIES, model, build)


_LAST_FRAMES = threading.local()      # (chain, shapes and bytes of q, v, a, stacked frames) of this thread's last call


def _stacked_frames(chain, Q, V, A) -> tuple:
    """The planar kinematics of every joint frame (index 1 …) as (nj, n) arrays: cos φ, sin φ, x, y, ω, vx, vy (and
    α, ax, ay given ``A``). Kinematics only (no mass, no lever enters): the last result is kept per thread and
    returned again for an equal chain and equal q, v, a (a cohort of models differing in mass, a repeated cycle);
    read-only."""
    key = (Q.shape, Q.tobytes(), V.tobytes(), None if A is None else A.tobytes())
    last = getattr(_LAST_FRAMES, "entry", None)
    if last is not None and last[1] == key and (last[0] is chain or last[0] == chain):
        return last[2]
    frames = _planar_placements(chain, Q)
    vels = planar_velocities(chain, frames, V)
    out = [np.array([f[k] for f in frames[1:]]) for k in range(4)] + [np.array([w[k] for w in vels[1:]])
                                                                      for k in range(3)]
    if A is not None:
        accs = planar_accelerations(chain, frames, vels, V, A)
        out += [np.array([x[k] for x in accs[1:]]) for k in range(3)]
    for arr in out:
        arr.flags.writeable = False
    _LAST_FRAMES.entry = (chain, key, tuple(out))
    return _LAST_FRAMES.entry[2]


def _planar_com(model: pin.Model, chain, Q, V, A):
    """Σ m_i c_i / m and its derivatives from the vectorised planar kinematics: every body's COM point by the same
    expressions as :func:`planar_points` (element for element), then each coordinate's sum over the bodies in body
    order from +0.0 (numpy's reduction along the first axis adds row after row), i.e. the same operations, in the
    same order, as summing :func:`planar_points`' (n, 2) results one body at a time (so the same bits)."""
    _, total, (lx, ly, m) = _bodies(model)
    pts = _com_points(_stacked_frames(chain, Q, V, A), lx, ly)
    sums = np.add.reduce(pts * m, axis=1, initial=0.0)      # (coordinate, sample): bodies row after row
    p, vel, *acc = (_over(sums[k:k + 2], total) for k in range(0, pts.shape[0], 2))
    return p, vel, (acc[0] if acc else None), total


_LAST_POINTS = threading.local()      # (stacked frames, levers' bytes, points) of this thread's last call


def _com_points(fr: tuple, lx: np.ndarray, ly: np.ndarray) -> np.ndarray:
    """Every body's COM point, (coordinate, body, sample): x, y, vx, vy (and ax, ay when ``fr`` has accelerations),
    by :func:`planar_points`' expressions. Kinematics only (the COM levers are geometry; no mass enters): the last
    result is kept per thread and returned again for the same stacked frames and equal levers; read-only."""
    key = (lx.tobytes(), ly.tobytes())
    last = getattr(_LAST_POINTS, "entry", None)
    if last is not None and last[0] is fr and last[1] == key:
        return last[2]
    c, s, x, y, w, vx, vy = fr[:7]                  # row k is joint k + 1, as the bodies (every joint after the universe)
    rx, ry = c * lx - s * ly, s * lx + c * ly
    pts = [x + rx, y + ry, vx - w * ry, vy + w * rx]
    if len(fr) > 7:
        al, ax, ay = fr[7:]
        pts += [ax - al * ry - w * w * rx, ay + al * rx - w * w * ry]
    out = np.array(pts)
    out.flags.writeable = False
    _LAST_POINTS.entry = (fr, key, out)
    return out


def _over(xy: np.ndarray, total: float) -> np.ndarray:
    """(2, n) sums → (n, 2) C-ordered, divided by the total mass (as ``columns(x, y) / total``)."""
    out = np.empty((xy.shape[1], 2))
    out[...] = xy.T
    out /= total
    return out


def com_acceleration_series(m, q, v, a) -> np.ndarray:
    """Whole-body COM acceleration (x, y) [m/s²] at every sample, (n, 2): J_com a + J̇_com v."""
    return com_series(m, q, v, a).a


def rnea_series(m, q, v, a) -> np.ndarray:
    """Inverse dynamics tau = M(q) a + h(q, v) at every sample, (n, nv)."""
    model = _model(m)
    Q, V, A = _trajectory(model, q, v, a)
    data = model.createData()
    tau = np.array([pin.rnea(model, data, Q[i], V[i], A[i]) for i in range(Q.shape[0])]).reshape(-1, model.nv)
    _checked("rnea", tau)
    return tau


@dataclass(frozen=True)
class RootWrenchSeries:
    """Per sample, the wrench the world exerts on the model through its root joint, in the world frame:
    ``force_N`` (n, 2), ``moment_about_origin_N_m`` (n,) about z at the world origin; ``tau`` (n, nv) the joint
    torques of the same RNEA."""

    force_N: np.ndarray
    moment_about_origin_N_m: np.ndarray
    tau: np.ndarray


def root_wrench_series(m, q, v, a) -> RootWrenchSeries:
    """GRF route 3 at every sample: RNEA, then the root joint's transmitted force mapped to the world frame.

    A model rooted by a hinge about z (the stance models, the fixed-foot biped) takes one batched RNEA of its planar-root
    twin (:func:`_planar_root_twin`): with the root's translations held at zero, the planar joint's generalised forces
    are the root's transmitted force in its own frame and the moment about its axis — the same spatial force RNEA
    transmits through the hinge (equal to the per-sample route to round-off; tests/dynamics/test_batched_series.py).
    Any other model: ``pin.rnea`` and the root's ``oMi`` at every sample."""
    model = _model(m)
    Q, V, A = _trajectory(model, q, v, a)
    n = Q.shape[0]
    twin = _planar_root_twin(model) if n else None
    if twin is not None:
        force, moment, tau = _twin_root_wrench(model, twin, Q, V, A)
    else:
        data = model.createData()
        force, moment, tau = np.zeros((n, 2)), np.zeros(n), np.zeros((n, model.nv))
        oMi, f = data.oMi, data.f                         # the containers, looked up once
        for i in range(n):                                # root_wrench_unchecked, inlined (the same calls)
            tau[i] = pin.rnea(model, data, Q[i], V[i], A[i])
            pin.updateGlobalPlacements(model, data)       # rnea does not refresh oMi
            f_W = oMi[1].act(f[1])
            force[i], moment[i] = f_W.linear[:2], f_W.angular[2]
    _checked("root_wrench_series", force, moment, tau)
    return RootWrenchSeries(force, moment, tau)


_TWINS: dict[int, tuple] = {}


def _planar_root_twin(model: pin.Model) -> pin.Model | None:
    """The model with its root hinge (joint 1, revolute about z, placed by a rotation about z) replaced by a planar
    joint at the same placement, every other joint, placement and inertia copied in order (so joint i is joint i);
    None for any other model (or one with armature, which RNEA adds and the twin would not carry). Kept per model
    (read-only once built)."""
    return per_model(_TWINS, model, lambda: _build_twin(model))


def _build_twin(model: pin.Model) -> pin.Model | None:
    """The twin of :func:`_planar_root_twin`, or None."""
    R = model.jointPlacements[1].rotation if model.njoints > 1 else None
    about_z = R is not None and all(abs(R[i, j]) <= 1e-15 for i, j in ((0, 2), (1, 2), (2, 0), (2, 1)))
    if not (about_z and model.joints[1].shortname() == "JointModelRZ" and abs(R[2, 2] - 1.0) <= 1e-15
            and not np.any(np.asarray(model.armature))):
        return None
    twin = pin.Model()
    twin.gravity = model.gravity
    for i in range(1, model.njoints):
        joint = pin.JointModelPlanar() if i == 1 else model.joints[i]
        j = twin.addJoint(model.parents[i], joint, model.jointPlacements[i], model.names[i])
        twin.appendBodyToJoint(j, model.inertias[i], pin.SE3.Identity())
    return twin


def _twin_root_wrench(model: pin.Model, twin: pin.Model, Q, V, A):
    """(force (n, 2) in the world, moment about the world origin (n,), the model's tau (n, nv)) from one batched RNEA
    of the planar-root twin: q = (0, 0, cos θ, sin θ, q_rest), v = (0, 0, θ̇, v_rest), a = (0, 0, θ̈, a_rest)."""
    n = Q.shape[0]
    c, s = np.cos(Q[:, 0]), np.sin(Q[:, 0])
    z = np.zeros((n, 2))
    T = rnea_batch(twin, np.hstack([z, c[:, None], s[:, None], Q[:, 1:]]), np.hstack([z, V]), np.hstack([z, A]))
    placement = model.jointPlacements[1]
    c0, s0 = placement.rotation[0, 0], placement.rotation[1, 0]
    fx, fy = c * T[:, 0] - s * T[:, 1], s * T[:, 0] + c * T[:, 1]      # the joint's frame → its placement's
    force = np.empty((n, 2))
    force[:, 0], force[:, 1] = c0 * fx - s0 * fy, s0 * fx + c0 * fy    # → the world
    px, py = placement.translation[0], placement.translation[1]
    moment = T[:, 2] + px * force[:, 1] - py * force[:, 0]            # about the hinge → about the origin
    return force, moment, np.ascontiguousarray(T[:, 2:])


@dataclass(frozen=True)
class GRFSplitSeries:
    """The GRF split by cause at every sample, each (n, 2) [N]; ``joints`` maps every hinge name to its torque's
    part; ``a`` (n, nv) the accelerations the torques produce [rad/s² for hinges]; ``residual_N`` (n,) the
    round-off |total − Σ parts| (max over x, y) per sample."""

    total: np.ndarray
    gravity: np.ndarray
    velocity: np.ndarray
    joints: dict[str, np.ndarray]
    a: np.ndarray

    @property
    def residual_N(self) -> np.ndarray:
        s = self.gravity + self.velocity + sum(self.joints.values(), np.zeros_like(self.total))
        return np.max(np.abs(self.total - s), axis=1)


def _com_jacobian_series(model: pin.Model, Q: np.ndarray, V: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(J_com (n, 2, nv), J̇_com v (n, 2)) at every sample. A planar chain: the COM acceleration of the vectorised
    planar kinematics is J_com a + J̇_com v, so column j is its value at (v = 0, a = e_j) and J̇_com v its value at
    (v, a = 0); any other model: ``pin.jacobianCenterOfMass`` and ``pin.centerOfMass(q, v, 0)`` per sample."""
    n, nv = Q.shape[0], model.nv
    J, JDV = np.empty((n, 2, nv)), np.empty((n, 2))
    chain = planar_chain(model) if n else None
    zero = np.zeros((n, nv))
    if chain is not None:                 # one call over nv + 1 stacked copies of the samples: (v, 0), (0, e_j)
        Qs = np.tile(Q, (nv + 1, 1))
        Vs = np.concatenate([V, np.zeros((nv * n, nv))])
        As = np.zeros(((nv + 1) * n, nv))
        for j in range(nv):
            As[(j + 1) * n:(j + 2) * n, j] = 1.0
        acc = _planar_com(model, chain, Qs, Vs, As)[2]
        JDV[...] = acc[:n]
        for j in range(nv):
            J[:, :, j] = acc[(j + 1) * n:(j + 2) * n]
        return J, JDV
    data = model.createData()
    acom = data.acom
    for i in range(n):
        J[i] = pin.jacobianCenterOfMass(model, data, Q[i]).reshape(3, nv)[:2]
        pin.centerOfMass(model, data, Q[i], V[i], zero[i])
        JDV[i] = acom[0][:2]                                 # J̇_com v (a = 0)
    return J, JDV


def grf_by_cause_series(m, q, v, tau, *, crba_upper=None, bias=None, gravity=None) -> GRFSplitSeries:
    """:func:`~gaitdyn.dynamics.grf.grf_by_cause` at every sample (a model rooted at its stance contact).

    The terms come from batched sweeps — M and g from nv + 1 RNEA sweeps (:func:`mass_matrix_batch`), C v + g from
    one more, J_com and J̇_com v from the vectorised planar kinematics of the COM at (v = 0, a = e_j) and (v, a = 0)
    (``pin.jacobianCenterOfMass`` and ``pin.centerOfMass`` per sample for a model that is not a planar chain) —
    then the split's algebra runs once over the stacked arrays, the operations of
    :func:`~gaitdyn.dynamics.grf.split_unchecked` (numpy's stacked ``inv`` and ``matmul``): equal to the per-sample
    split to round-off (``tests/dynamics/test_batched_series.py``). A caller that already has M (upper triangle at
    least), the bias C v + g and g at these states passes them as ``crba_upper`` (n, nv, nv), ``bias`` (n, nv) and
    ``gravity`` (n, nv)."""
    model = _model(m)
    if model.joints[1].nq != 1:
        raise InvalidInput("model", "the split needs a model rooted at its stance contact by a hinge")
    Q, V, TAU = _trajectory(model, q, v, tau, a_name="tau")
    n, nv = Q.shape[0], model.nv
    zero = np.zeros((n, nv))
    if (crba_upper is None) != (bias is None):
        raise InvalidInput("crba_upper" if crba_upper is None else "bias",
                           "give the mass matrix and the bias together (they must come from the same states), or neither")
    if crba_upper is not None:
        M, NLE = np.array(crba_upper, dtype=float).reshape(n, nv, nv), np.array(bias, dtype=float).reshape(n, nv)
    else:
        M, G_rnea = mass_matrix_batch(model, Q)
        NLE = rnea_batch(model, Q, V, zero)
        gravity = G_rnea if gravity is None else gravity
    G = rnea_batch(model, Q, zero, zero) if gravity is None else np.array(gravity, dtype=float).reshape(n, nv)
    J, JDV = _com_jacobian_series(model, Q, V)
    data = model.createData()
    pin.centerOfMass(model, data, Q[0] if n else pin.neutral(model))    # data.mass[0], summed as Pinocchio does
    mass = float(data.mass[0])
    il = np.tril_indices(nv, -1)
    M[:, il[0], il[1]] = M[:, il[1], il[0]]                 # CRBA fills only the upper triangle
    C = NLE - G                                              # C(q, v) v
    Minv = np.linalg.inv(M)

    def mv(A, x):                                            # per-sample A @ x
        return (A @ x[..., None])[..., 0]

    a_g, a_v = mv(Minv, -G), mv(Minv, -C)
    mg = mass * np.array(model.gravity.linear[:2])
    JM = mass * (J @ Minv)                                   # (n, 2, nv): column j is the GRF per unit τ_j
    joints = {model.names[i]: JM[:, :, model.joints[i].idx_v] * TAU[:, model.joints[i].idx_v, None]
              for i in range(1, model.njoints)}
    acc = a_g + a_v + mv(Minv, TAU)
    total = mass * (mv(J, acc) + JDV) - mg
    grav = mass * mv(J, a_g) - mg
    vel = mass * (mv(J, a_v) + JDV)
    _checked("grf_by_cause_series", total, grav, vel, acc, *joints.values())
    return GRFSplitSeries(total, grav, vel, joints, acc)


def frame_kinematics_series(m, frame: str, q, v) -> tuple[np.ndarray, np.ndarray]:
    """World position [m] and velocity [m/s] (x, y) of the origin of the Pinocchio frame ``frame`` at every
    sample, each (n, 2) (the velocity in the world-aligned frame at that origin)."""
    model = _model(m)
    if not model.existFrame(frame):
        raise InvalidInput("frame", f"unknown frame {frame!r}")
    fid = model.getFrameId(frame)
    Q, V, _ = _trajectory(model, q, v)
    n = Q.shape[0]
    chain = planar_chain(model) if n else None
    if chain is not None:                             # one vectorised planar forward kinematics (round-off equal)
        f = model.frames[fid]
        ((p, vel),) = planar_points(chain, Q, V, [(int(f.parentJoint), float(f.placement.translation[0]),
                                                    float(f.placement.translation[1]))])
        _checked("frame_kinematics_series", p, vel)
        return p, vel
    data = model.createData()
    p, vel = np.zeros((n, 2)), np.zeros((n, 2))
    for i in range(n):
        pin.forwardKinematics(model, data, Q[i], V[i])
        pin.updateFramePlacement(model, data, fid)
        vel[i] = pin.getFrameVelocity(model, data, fid, pin.LOCAL_WORLD_ALIGNED).linear[:2]
        p[i] = data.oMf[fid].translation[:2]
    _checked("frame_kinematics_series", p, vel)
    return p, vel


def mechanical_energy_series(m, q, v) -> np.ndarray:
    """Kinetic + gravitational potential energy [J] at every sample, (n,); the potential is relative to the world
    origin (m g y_com for gravity along −y)."""
    model = _model(m)
    Q, V, _ = _trajectory(model, q, v)
    data = model.createData()
    e = np.array([pin.computeKineticEnergy(model, data, Q[i], V[i]) + pin.computePotentialEnergy(model, data, Q[i])
                  for i in range(Q.shape[0])])
    _checked("mechanical_energy_series", e)
    return e
