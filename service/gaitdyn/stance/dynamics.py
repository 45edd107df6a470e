"""Reduced one-degree-of-freedom stance dynamics of the IP and HAT models, evaluated through Pinocchio.

McGrath et al. (2015): the IP obeys (m d_t² + I) θ̈ = m g d_t sin θ (Eq 6–7). The HAT obeys the 2×2 system of
Eq 23 with the hip moment M chosen at every instant so that the HAT's angular acceleration is zero; the HAT starts
upright at rest, so it stays upright (θ2 ≡ 0) and the system has one degree of freedom θ = θ1.

In Pinocchio coordinates (q = [θ1, θ2 − θ1], hinges about +z) the HAT state is q = θ d, v = ω d, a = α d with
d = (1, −1). The hip torque τ_hip (= −M, see ``gaitdyn.body.models``) solves, with CRBA M(q) and bias h(q, v),

    M(q) d α − e_hip τ_hip = −h(q, v)        (two equations, unknowns α and τ_hip; the pivot is passive)

and the acceleration used by the integrators is then ABA(q, v, [0, τ_hip]) (forward dynamics through Pinocchio;
it equals α d to round-off). For the IP, α = ABA(q, v, 0).

The second-order Taylor integrator also needs the jerk j = dα/dt. With g(θ, ω, α) = RNEA(θ d, ω d, α d)[pivot] ≡ 0
(the pivot carries no torque), j = −(g_θ ω + g_ω α)/g_α, with the partial derivatives from
``pin.computeRNEADerivatives`` (g_α is M(q)[pivot] · d). Every Pinocchio call goes through one
:class:`gaitdyn.dynamics.Workspace` (a private ``pin.Data``, no per-call checks: this is the integrators' hot loop).
"""

from __future__ import annotations

import numpy as np

from ..dynamics import GaitModel, Workspace
from ..dynamics.inverse import aba_batch, mass_matrix_batch, rnea_batch

__all__ = ["StanceDynamics"]


class StanceDynamics:
    """α(θ, ω), the hip moment and the jerk for an ``ip`` or ``hat`` GaitModel; counts Pinocchio ABA calls.

    The integrators call :meth:`alpha` hundreds of times per step, so it works on preallocated q, v, τ vectors and
    calls the workspace directly (the arithmetic is the one spelled out in :meth:`hip_torque`, operation for operation).
    """

    def __init__(self, gm: GaitModel):
        if gm.name not in ("ip", "hat"):
            raise ValueError("stance dynamics are defined for the ip and hat models")
        self.gm = gm
        self.ws = Workspace(gm)                      # private to this simulation
        self.hat = gm.name == "hat"
        self.d = np.array([1.0, -1.0]) if self.hat else np.array([1.0])
        self._tau = np.zeros(gm.nv)
        self._q = np.zeros(gm.nv)                    # θ d and ω d, written in place (θ·1 = θ, θ·(−1) = −θ exactly)
        self._v = np.zeros(gm.nv)
        self._crba, self._nle, self._aba = self.ws.raw_crba, self.ws.raw_nle, self.ws.raw_aba

    @property
    def aba_calls(self) -> int:
        return self.ws.aba_calls

    def _set(self, theta: float, omega: float) -> None:
        q, v = self._q, self._v
        q[0], v[0] = theta, omega
        if self.hat:
            q[1], v[1] = -theta, -omega

    def _hip(self) -> float:
        """τ_hip at the state in ``_q``, ``_v`` (see :meth:`hip_torque`)."""
        M = self._crba(self._q)                      # upper triangle (CRBA)
        h = self._nle(self._q, self._v)
        m00, m01, m11 = M[0, 0], M[0, 1], M[1, 1]
        md0, md1 = m00 - m01, m01 - m11              # M d with d = (1, −1); CRBA fills the upper triangle
        # rows: pivot  Md0 α = −h0 ;  hip  Md1 α − τ = −h1
        alpha = -h[0] / md0
        return float(md1 * alpha + h[1])

    def hip_torque(self, theta: float, omega: float) -> float:
        """Pinocchio hip joint torque τ_hip [N·m] keeping the HAT upright (CRBA + bias); 0 for the IP."""
        if not self.hat:
            return 0.0
        self._set(theta, omega)
        return self._hip()

    def terms_series(self, theta: np.ndarray, omega: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                                           np.ndarray, np.ndarray]:
        """(α (n,), τ_hip (n,), M (n, nv, nv), h (n, nv), g (n, nv)) at every sample of an arc, in batched C++ sweeps
        instead of three Pinocchio calls per sample: M and g from RNEA sweeps (:func:`mass_matrix_batch`, equal to
        CRBA and computeGeneralizedGravity to round-off), h = RNEA(q, v, 0), τ_hip by :meth:`hip_torque`'s expression, α = ABA(q, v, [0, τ_hip])
        (``abaInParallel``: ``pin.aba`` to round-off). Counts one ABA call per sample. The per-sample outputs of a
        step (``simulate._outputs``) use it; the integrators keep :meth:`alpha`."""
        model, n = self.gm.model, theta.shape[0]
        Q, V = theta[:, None] * self.d, omega[:, None] * self.d
        M, G = mass_matrix_batch(model, Q)
        h = rnea_batch(model, Q, V, np.zeros((n, model.nv)))
        tau = np.zeros((n, model.nv))
        if self.hat:
            m01 = M[:, 0, 1]
            tau[:, 1] = (m01 - M[:, 1, 1]) * (-h[:, 0] / (M[:, 0, 0] - m01)) + h[:, 1]
        self.ws.aba_calls += n
        return aba_batch(model, Q, V, tau)[:, 0], tau[:, -1] if self.hat else np.zeros(n), M, h, G

    def alpha(self, theta: float, omega: float) -> float:
        """θ̈1 [rad/s²] at (θ [rad], ω [rad/s]): τ_hip by :meth:`hip_torque`'s expression, then ABA, inlined on the
        preallocated vectors (the integrators' right-hand side)."""
        q, v, tau = self._q, self._v, self._tau
        q[0], v[0] = theta, omega
        if self.hat:
            q[1], v[1] = -theta, -omega
            M = self._crba(q)
            h = self._nle(q, v)
            m01 = M[0, 1]
            tau[1] = float((m01 - M[1, 1]) * (-h[0] / (M[0, 0] - m01)) + h[1])
        self.ws.aba_calls += 1
        return float(self._aba(q, v, tau)[0])

    def jerk(self, theta: float, omega: float, alpha: float) -> float:
        """dα/dt [rad/s³] from the RNEA derivatives (module docstring)."""
        d = self.d
        dq, dv, da = self.ws.rnea_derivatives(theta * d, omega * d, alpha * d)
        g_th, g_om, g_al = dq[0] @ d, dv[0] @ d, da[0] @ d     # row 0 of M lies in CRBA's upper triangle
        return float(-(g_th * omega + g_om * alpha) / g_al)
