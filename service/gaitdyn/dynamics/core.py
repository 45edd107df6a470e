"""Thin, checked wrappers over Pinocchio's rigid-body algorithms.

Equation of motion: M(q) a + h(q, v) = tau + Σ J_iᵀ f_ext,i, with h = C(q, v) v + g(q) the bias forces.
Each function takes a :class:`~gaitdyn.dynamics.loading.GaitModel` (or a bare ``pin.Model``), validates the size
and finiteness of its arguments, uses its own ``pin.Data`` unless one is passed (pass one in hot loops), and returns
fresh arrays (never live views of ``data``), checked finite.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import partial

import numpy as np
import pinocchio as pin

from ..errors import InvalidInput, NumericalFailure

__all__ = ["rnea", "aba", "mass_matrix", "bias_forces", "generalized_gravity", "com_kinematics", "COMState",
           "external_forces", "kinetic_energy", "potential_energy", "as_vector", "as_rows", "symmetrize_upper",
           "Workspace"]


def per_model(cache: dict, model: pin.Model, build, bound: int = 256):
    """``build()``'s value kept in ``cache`` for ``model`` (keyed by its id, the entry holding the model itself, so an
    id reused by a later model cannot hit): gaitdyn's models are read-only once built. The cache is emptied when it
    holds more than ``bound`` models."""
    hit = cache.get(id(model))
    if hit is not None and hit[0] is model:
        return hit[1]
    if len(cache) > bound:
        cache.clear()
    value = build()
    cache[id(model)] = (model, value)
    return value


def _model(m) -> pin.Model:
    return m if isinstance(m, pin.Model) else m.model


def as_vector(x, n: int, name: str) -> np.ndarray:
    """``x`` as a float64 vector of length ``n`` (a copy), or InvalidInput naming ``name``."""
    try:
        arr = np.array(x, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError):
        raise InvalidInput(name, "must be a sequence of numbers") from None
    if arr.shape != (n,):
        raise InvalidInput(name, f"must have {n} entries, got {arr.size}")
    if not np.all(np.isfinite(arr)):
        raise InvalidInput(name, "must be finite (no NaN or infinity)")
    return arr


def as_rows(x, width: int, name: str, n: int | None = None, *, within: str = "") -> np.ndarray:
    """``x`` as a float64 (n, width) array, one row per sample (a vector when ``width`` is 1), or InvalidInput
    naming ``name`` (inside the request record ``within``)."""
    try:
        arr = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError):
        raise InvalidInput(name, "must be a list of equal-length lists of numbers", within) from None
    if arr.ndim == 1 and width == 1:
        arr = arr[:, None]
    if arr.ndim != 2 or arr.shape[1] != width or (n is not None and arr.shape[0] != n):
        raise InvalidInput(name, f"must have shape ({'n' if n is None else n} samples, {width}), got {arr.shape}",
                           within)
    if not np.all(np.isfinite(arr)):
        raise InvalidInput(name, "must be finite (no NaN or infinity)", within)
    return arr


_TRIL: dict[int, tuple[np.ndarray, np.ndarray]] = {}


def symmetrize_upper(M: np.ndarray) -> np.ndarray:
    """Copy the upper triangle onto the lower one in place (Pinocchio's CRBA fills only the upper triangle)."""
    n = M.shape[0]
    il = _TRIL.get(n)
    if il is None:
        il = _TRIL[n] = np.tril_indices(n, -1)
    M[il] = M.T[il]
    return M


def _finite(x: np.ndarray, op: str) -> np.ndarray:
    if not np.all(np.isfinite(x)):
        raise NumericalFailure(op, "non-finite result (degenerate inertia or singular mass matrix?)")
    return x


def _qva(model: pin.Model, q, v=None, a=None):
    out = [as_vector(q, model.nq, "q")]
    if v is not None:
        out.append(as_vector(v, model.nv, "v"))
    if a is not None:
        out.append(as_vector(a, model.nv, "a"))
    return out


def external_forces(m, data: pin.Data, q, forces_W: Mapping[str, tuple]) -> pin.StdVec_Force:
    """External forces for ``rnea``: ``{joint_name: (f_W, p_W)}`` with a planar force f_W = (fx, fy) [N] acting at
    the world point p_W = (x, y) [m] on the body of that joint. Returned in each joint's LOCAL frame (Pinocchio's
    convention for ``fext``). Calls ``forwardKinematics`` on ``data``."""
    model = _model(m)
    (q,) = _qva(model, q)
    pin.forwardKinematics(model, data, q)
    fext = pin.StdVec_Force()
    for _ in range(model.njoints):
        fext.append(pin.Force.Zero())
    for name, (f, p) in forces_W.items():
        if not model.existJointName(name):
            raise InvalidInput("fext", f"unknown joint {name!r}")
        f2, p2 = as_vector(f, 2, f"fext[{name}].force"), as_vector(p, 2, f"fext[{name}].point")
        lin = np.array([f2[0], f2[1], 0.0])
        ang = np.cross(np.array([p2[0], p2[1], 0.0]), lin)          # moment about the world origin
        jid = model.getJointId(name)
        fext[jid] = fext[jid] + data.oMi[jid].actInv(pin.Force(lin, ang))
    return fext


def rnea(m, q, v, a, fext: pin.StdVec_Force | None = None, data: pin.Data | None = None) -> np.ndarray:
    """Inverse dynamics: tau = M(q) a + h(q, v) − Σ J_iᵀ f_ext,i  (Featherstone's RNEA)."""
    model = _model(m)
    q, v, a = _qva(model, q, v, a)
    data = data or model.createData()
    tau = pin.rnea(model, data, q, v, a) if fext is None else pin.rnea(model, data, q, v, a, fext)
    return _finite(np.array(tau), "rnea")


def aba(m, q, v, tau, data: pin.Data | None = None) -> np.ndarray:
    """Forward dynamics: a = M(q)⁻¹ (tau − h(q, v))  (Featherstone's articulated-body algorithm)."""
    model = _model(m)
    q, v = _qva(model, q, v)
    tau = as_vector(tau, model.nv, "tau")
    data = data or model.createData()
    return _finite(np.array(pin.aba(model, data, q, v, tau)), "aba")


def mass_matrix(m, q, data: pin.Data | None = None) -> np.ndarray:
    """Joint-space inertia M(q) (CRBA), symmetrised: Pinocchio fills only the upper triangle."""
    model = _model(m)
    (q,) = _qva(model, q)
    data = data or model.createData()
    return _finite(symmetrize_upper(np.array(pin.crba(model, data, q))), "crba")


def bias_forces(m, q, v, data: pin.Data | None = None) -> np.ndarray:
    """h(q, v) = C(q, v) v + g(q) (Pinocchio ``nonLinearEffects``)."""
    model = _model(m)
    q, v = _qva(model, q, v)
    data = data or model.createData()
    return _finite(np.array(pin.nonLinearEffects(model, data, q, v)), "nonLinearEffects")


def generalized_gravity(m, q, data: pin.Data | None = None) -> np.ndarray:
    """g(q), the generalised gravity torque (``computeGeneralizedGravity``)."""
    model = _model(m)
    (q,) = _qva(model, q)
    data = data or model.createData()
    return _finite(np.array(pin.computeGeneralizedGravity(model, data, q)), "computeGeneralizedGravity")


@dataclass(frozen=True)
class COMState:
    """Whole-body centre of mass in the world frame [m, m/s, m/s²] (3-vectors; z is zero for planar motion)."""

    p: np.ndarray
    v: np.ndarray
    a: np.ndarray
    mass_kg: float


def com_kinematics(m, q, v=None, a=None, data: pin.Data | None = None) -> COMState:
    """Position, velocity and acceleration of the whole-body COM (``pin.centerOfMass``); v, a default to zero."""
    model = _model(m)
    q, v, a = _qva(model, q, np.zeros(model.nv) if v is None else v, np.zeros(model.nv) if a is None else a)
    data = data or model.createData()
    pin.centerOfMass(model, data, q, v, a)
    st = COMState(np.array(data.com[0]), np.array(data.vcom[0]), np.array(data.acom[0]), float(data.mass[0]))
    _finite(np.concatenate([st.p, st.v, st.a]), "centerOfMass")
    return st


def kinetic_energy(m, q, v, data: pin.Data | None = None) -> float:
    model = _model(m)
    q, v = _qva(model, q, v)
    data = data or model.createData()
    return float(pin.computeKineticEnergy(model, data, q, v))


def potential_energy(m, q, data: pin.Data | None = None) -> float:
    """Gravitational potential energy relative to the world origin (m g y_com for gravity along −y)."""
    model = _model(m)
    (q,) = _qva(model, q)
    data = data or model.createData()
    return float(pin.computePotentialEnergy(model, data, q))


class Workspace:
    """One private ``pin.Data`` for a hot loop (an integrator's right-hand side) whose inputs the caller has
    validated once: no size or finiteness checks, so a call costs what Pinocchio costs. Results are fresh arrays,
    never views of ``data``; the caller checks what leaves its loop with ``np.isfinite``. Counts ``aba`` calls.
    """

    def __init__(self, m):
        self.model = _model(m)
        self.data = self.model.createData()
        self.aba_calls = 0
        # The same calls bound to this model and data, for the innermost loops (no Python frame per call); a caller
        # of ``raw_aba`` counts its calls in ``aba_calls`` itself.
        self.raw_aba = partial(pin.aba, self.model, self.data)
        self.raw_crba = partial(pin.crba, self.model, self.data)
        self.raw_nle = partial(pin.nonLinearEffects, self.model, self.data)

    def aba(self, q: np.ndarray, v: np.ndarray, tau: np.ndarray) -> np.ndarray:
        """a = M(q)⁻¹ (tau − h(q, v)) (Featherstone's articulated-body algorithm)."""
        self.aba_calls += 1
        return pin.aba(self.model, self.data, q, v, tau)

    def crba_upper(self, q: np.ndarray) -> np.ndarray:
        """M(q) with only its upper triangle filled (Pinocchio's CRBA; :func:`mass_matrix` symmetrises)."""
        return pin.crba(self.model, self.data, q)

    def bias_forces(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """h(q, v) = C(q, v) v + g(q)."""
        return pin.nonLinearEffects(self.model, self.data, q, v)

    def rnea_derivatives(self, q: np.ndarray, v: np.ndarray, a: np.ndarray
                         ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(∂tau/∂q, ∂tau/∂v, ∂tau/∂a) of RNEA at (q, v, a), each (nv, nv); ∂tau/∂a = M(q), upper triangle only."""
        dq, dv, da = pin.computeRNEADerivatives(self.model, self.data, q, v, a)
        return np.array(dq), np.array(dv), np.array(da)
