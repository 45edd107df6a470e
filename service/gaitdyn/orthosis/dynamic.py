"""``method="dynamic"``: whole-body floating-base inverse dynamics of the 7-member model for motor sizing.

1. Base motion. The prescribed angles fix every segment relative to the hip; the hip's own motion follows from the
   stance foot, which rolls without slipping (``_contacts``: a roll-over arc on the shank by default, or pivoting
   about the heel or toe). In double support the two feet rarely agree, so the hip height and forward velocity are
   bridged smoothly from one single support to the next. w(t) is the right foot's share of the load (1 in right
   single support, 0 in left, a C¹ transition ``3s² − 2s³`` across each double support).
2. Total ground reaction. RNEA of the free body (no external force) gives the wrench the world must supply at the
   base; its force is the GRF (equal to m a_com − m g⃗, checked) and its moment fixes the centre of pressure
   (COP) in single support: x_cop = M_O / F_y for a force on the floor (y = 0).
3. Split between the feet in double support, by rule:
   ``smooth_transition``  each foot carries its share w or 1 − w of both force components; both COPs are offset
                          from their contact points by the same distance so the moment balances (our choice, in
                          the spirit of Ren et al. 2008's smooth-transition assumption, whose exact law we did not
                          have);
   ``min_torque``         the foot forces and COPs minimising the sum of squared hip and knee torques (ankles
                          included with the same weight) subject to the whole-body equations, unilateral vertical
                          force, friction |f_x| ≤ μ f_y and the COP within each foot (SLSQP);
   ``measured``           the caller's per-foot GRF and COP; the whole-body residual is reported.
4. Joint torques: RNEA with the foot forces applied; the base wrench that remains is the residual of the
   prescribed motion, reported per sample (never put on the trunk).

Ground slope α (uphill +) is modelled in a slope-aligned frame (x along the ground): gravity becomes
g(−sin α, −cos α) there, applied as an extra base acceleration (exact for RNEA), and the trunk tilt, given from
the true vertical, becomes β4 − α relative to the ground normal.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from scipy.interpolate import CubicSpline
from scipy.optimize import minimize

from ..body.anthropometry import HEEL_FRACTION_OF_FOOT, TOE_FRACTION_OF_FOOT
from ..dynamics import GaitModel, inverse_dynamics
from ..errors import InvalidInput
from .kinematics import CycleKinematics

__all__ = ["DynamicResult", "run_dynamic", "DOUBLE_SUPPORT_RULES", "CONTACT_MODELS"]

DOUBLE_SUPPORT_RULES = ("smooth_transition", "min_torque", "measured")
CONTACT_MODELS = ("rollover", "foot_ends")
MEMBERS = ("right_foot", "right_shank", "right_thigh", "trunk", "left_thigh", "left_shank", "left_foot")
HINGE_OF = {"right_hip": (2, 3), "right_knee": (1, 2), "right_ankle": (0, 1),
            "left_hip": (4, 3), "left_knee": (5, 4), "left_ankle": (6, 5)}   # (child, parent) member indices


@dataclass
class DynamicResult:
    """Per sample: ``tau`` hinge torques by joint name (Pinocchio sign: parent on child, CCW +) [N·m];
    ``feet`` per side: ``force`` (n, 2) [N], ``cop_x`` (n,) [m, world], ``contact_x``, ``heel_x``, ``toe_x`` (foot
    extent on the floor); ``w`` the right foot's load share; ``grf`` (n, 2) total [N]; ``grf_newton`` (n, 2) from
    m a_com − m g⃗; ``residual_force`` (n, 2) [N] and ``residual_moment`` (n,) [N·m]; ``cop_outside_m`` per side
    (distance of the COP outside its foot, 0 inside); ``hip_xy``, ``hip_v``, ``hip_a`` the base motion."""

    tau: dict
    feet: dict
    w: np.ndarray
    grf: np.ndarray
    grf_newton: np.ndarray
    residual_force: np.ndarray
    residual_moment: np.ndarray
    hip_xy: np.ndarray
    hip_v: np.ndarray
    hip_a: np.ndarray
    double_support: np.ndarray
    rule: str
    warnings: list = field(default_factory=list)


def _smooth(s):
    s = np.clip(s, 0.0, 1.0)
    return s * s * (3 - 2 * s)


def load_share(pct: np.ndarray, ds_pct: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """w (right foot's share), its time derivative factor dw/dpct, and the double-support mask."""
    w = np.where(pct < 50.0, 1.0, 0.0)
    dw = np.zeros_like(pct)
    ds1 = pct < ds_pct
    ds2 = (pct >= 50.0) & (pct < 50.0 + ds_pct)
    s1, s2 = pct[ds1] / ds_pct, (pct[ds2] - 50.0) / ds_pct
    w[ds1] = _smooth(s1)
    w[ds2] = 1.0 - _smooth(s2)
    dw[ds1] = 6 * s1 * (1 - s1) / ds_pct
    dw[ds2] = -6 * s2 * (1 - s2) / ds_pct
    return w, dw, ds1 | ds2


class _SideMotion:
    """Hip height and velocity implied by one foot's fixed contact point on the uniform cycle grid; the bridge
    end conditions use periodic central differences (second order) of the implied velocity."""

    def __init__(self, hip_rel, hip_vel, t, T):
        closed = np.isclose(t[-1] - t[0], T)
        k = len(t) - 1 if closed else len(t)
        self.t, self.T, self.dt = t[:k], T, T / k
        self.y, self.vx, self._vy = hip_rel[:k, 1], hip_vel[:k, 0], hip_vel[:k, 1]
        d = lambda a: (np.roll(a, -1) - np.roll(a, 1)) / (2 * self.dt)      # noqa: E731
        self._ax, self._ay = d(self.vx), d(self._vy)
        if closed:
            self.y, self.vx = hip_rel[:, 1], hip_vel[:, 0]

    def _at(self, arr, t0):
        k = len(self.t)
        return float(np.interp((t0 % self.T) / self.dt, np.arange(k + 1), np.append(arr[:k], arr[0])))

    def state_y(self, t0):
        return self._at(self.y, t0), self._at(self._vy, t0), self._at(self._ay, t0)

    def state_vx(self, t0):
        return self._at(self.vx, t0), self._at(self._ax, t0)


def _hermite5(t, ta, tb, ya, yb):
    """Quintic matching value, first and second derivative at both ends."""
    h = tb - ta
    A = np.array([[1, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0], [0, 0, 2, 0, 0, 0],
                  [1, h, h ** 2, h ** 3, h ** 4, h ** 5], [0, 1, 2 * h, 3 * h ** 2, 4 * h ** 3, 5 * h ** 4],
                  [0, 0, 2, 6 * h, 12 * h ** 2, 20 * h ** 3]], float)
    c = np.linalg.solve(A, np.array([*ya, *yb]))
    s = t - ta
    return sum(c[k] * s ** k for k in range(6))


def _hermite3(t, ta, tb, ya, yb):
    """Cubic matching value and first derivative at both ends."""
    h = tb - ta
    A = np.array([[1, 0, 0, 0], [0, 1, 0, 0], [1, h, h ** 2, h ** 3], [0, 1, 2 * h, 3 * h ** 2]], float)
    c = np.linalg.solve(A, np.array([*ya, *yb]))
    s = t - ta
    return sum(c[k] * s ** k for k in range(4))


def _periodic_lowpass(t, T, y, cutoff_hz):
    """Zero-lag periodic low-pass (|H|² = 1/(1 + (f/f_c)⁴)) of samples on a uniform grid over one cycle."""
    if cutoff_hz is None:
        return y
    closed = np.isclose(t[-1] - t[0], T)
    z = y[:-1] if closed else y
    Z = np.fft.rfft(z)
    f = np.fft.rfftfreq(z.size, d=T / z.size)
    out = np.fft.irfft(Z / (1.0 + (f / cutoff_hz) ** 4), n=z.size)
    return np.append(out, out[0]) if closed else out


def _contacts(beta, omega, L, model: str, radius_fraction: float):
    """Per side: the hip-relative position and velocity of the stance contact point (a material point at rest on
    the floor when that foot is loaded), and the heel/toe/ankle positions bounding the foot's support.

    ``rollover``: the shank-ankle-foot rolls on a circular arc fixed to the shank (radius R = ``radius_fraction`` ×
    thigh+shank length, centre C on the shank axis R above the ankle; the roll-over shapes of Hansen et al. 2004
    are arcs of about 0.3 leg lengths). Rolling without slip: the contact is the arc point below C, whose material
    velocity is v_C + ω_shank R x̂. ``foot_ends``: the foot pivots about its heel or toe end, whichever is lower.
    The support runs from the heel (0.154 foot lengths behind the ankle) to the toe (1.395 ahead), along the
    ankle→metatarsal axis (Winter's Appendix A markers).
    """
    u = np.stack([-np.sin(beta), np.cos(beta)], axis=2)                         # (n, 7, 2)
    du = np.stack([-np.cos(beta), -np.sin(beta)], axis=2) * omega[:, :, None]     # u̇
    out = {}
    for side, (th, sh, ft) in (("right", (2, 1, 0)), ("left", (4, 5, 6))):
        knee, knee_v = -L[th] * u[:, th], -L[th] * du[:, th]
        ankle, ankle_v = knee - L[sh] * u[:, sh], knee_v - L[sh] * du[:, sh]
        heel = ankle + HEEL_FRACTION_OF_FOOT * L[ft] * u[:, ft]
        toe = ankle - TOE_FRACTION_OF_FOOT * L[ft] * u[:, ft]
        if model == "rollover":
            R = radius_fraction * (L[th] + L[sh])
            c, c_v = ankle + R * u[:, sh], ankle_v + R * du[:, sh]
            contact = c - np.array([0.0, R])
            contact_v = c_v + np.stack([R * omega[:, sh], np.zeros(len(beta))], axis=1)
        else:
            heel_v = ankle_v + HEEL_FRACTION_OF_FOOT * L[ft] * du[:, ft]
            toe_v = ankle_v - TOE_FRACTION_OF_FOOT * L[ft] * du[:, ft]
            heel_low = (heel[:, 1] <= toe[:, 1])[:, None]
            contact, contact_v = np.where(heel_low, heel, toe), np.where(heel_low, heel_v, toe_v)
        out[side] = dict(contact=contact, contact_v=contact_v, heel=heel, toe=toe, ankle=ankle)
    return out


def run_dynamic(gm: GaitModel, ck: CycleKinematics, *, rule: str = "smooth_transition",
                double_support_percent: float = 12.0, friction_coefficient: float = 0.8,
                measured_grf: dict | None = None, ground_slope_rad: float = 0.0,
                base_cutoff_hz: float | None = 6.0, contact_model: str = "rollover",
                rollover_radius_fraction: float = 0.3) -> DynamicResult:
    if rule not in DOUBLE_SUPPORT_RULES:
        raise InvalidInput("double_support", f"must be one of {', '.join(DOUBLE_SUPPORT_RULES)}")
    if gm.name != "biped7_floating":
        raise InvalidInput("model", "the dynamic method runs on the biped7_floating model")
    if contact_model not in CONTACT_MODELS:
        raise InvalidInput("contact_model", f"must be one of {', '.join(CONTACT_MODELS)}")
    b = gm.body
    L = np.array([b.segment(nm).length_m for nm in MEMBERS])
    T, t = ck.period_s, ck.t
    n = t.size
    pct = 100.0 * t / T
    beta = ck.beta.copy()
    beta -= ground_slope_rad                     # angles from the ground normal in the slope frame
    omega, wdot = ck.omega, ck.wdot

    # ---- 1. base motion from the loaded foot's non-slipping contact point
    geo = _contacts(beta, omega, L, contact_model, rollover_radius_fraction)
    w, dw_dpct, ds = load_share(pct, double_support_percent)
    contact = {side: geo[side]["contact"] for side in geo}
    contact_v = {side: geo[side]["contact_v"] for side in geo}
    # In single support the hip is where the stance foot's fixed contact point puts it. In double support the two
    # feet rarely agree (angles and segment lengths do not close the loop exactly), so the hip height is bridged by
    # a quintic (C² at both ends) from the last single-support state to the next, and the forward velocity by a
    # cubic (C¹): nothing in the prescribed angles fixes them there.
    ref = {side: _SideMotion(-contact[side], -contact_v[side], t, T) for side in ("right", "left")}
    right_ss = (pct >= double_support_percent) & (pct < 50.0)
    hip_y = np.where(right_ss, ref["right"].y, ref["left"].y)
    vx = np.where(right_ss, ref["right"].vx, ref["left"].vx)
    for lo, prev, nxt in ((0.0, "left", "right"), (50.0, "right", "left")):
        ta, tb = lo * T / 100.0, (lo + double_support_percent) * T / 100.0
        sel = (t >= ta) & (t < tb)
        hip_y[sel] = _hermite5(t[sel], ta, tb, ref[prev].state_y(ta), ref[nxt].state_y(tb))
        vx[sel] = _hermite3(t[sel], ta, tb, ref[prev].state_vx(ta), ref[nxt].state_vx(tb))
    # The contact point may switch ends during single support (heel → instep): the hip motion is low-passed like
    # the angles (zero-lag periodic filter) before it is differentiated.
    hip_y, vx = _periodic_lowpass(t, T, hip_y, base_cutoff_hz), _periodic_lowpass(t, T, vx, base_cutoff_hz)
    grid_closed = np.isclose(t[-1] - t[0], T)
    tt = t if grid_closed else np.append(t, T)
    closed = lambda y: y.copy() if grid_closed else np.append(y, y[0])            # noqa: E731
    y_c, vx_c = closed(hip_y), closed(vx)
    y_c[-1], vx_c[-1] = y_c[0], vx_c[0]
    sy, sx = CubicSpline(tt, y_c, bc_type="periodic"), CubicSpline(tt, vx_c, bc_type="periodic")
    vy, ax, ay = sy(t, 1), sx(t, 1), sy(t, 2)
    x_spline = sx.antiderivative()
    hip_x = x_spline(t) - x_spline(0.0)
    hip = np.stack([hip_x, hip_y], axis=1)
    hip_v, hip_a = np.stack([vx, vy], axis=1), np.stack([ax, ay], axis=1)

    # ---- Pinocchio state (base linear velocity in the base frame; gravity on a slope as extra base acceleration)
    g = gm.gravity_m_s2
    dg = np.array([-g * np.sin(ground_slope_rad), g * (1 - np.cos(ground_slope_rad))])   # g' − g⃗ (model −g ŷ)
    q, v, a = np.zeros((n, gm.nq)), np.zeros((n, gm.nv)), np.zeros((n, gm.nv))
    c4, s4 = np.cos(beta[:, 3]), np.sin(beta[:, 3])
    q[:, 0:2], q[:, 2], q[:, 3] = hip, c4, s4
    vl = np.stack([c4 * vx + s4 * vy, -s4 * vx + c4 * vy], axis=1)
    aw = hip_a - dg
    al = np.stack([c4 * aw[:, 0] + s4 * aw[:, 1], -s4 * aw[:, 0] + c4 * aw[:, 1]], axis=1)
    al += omega[:, 3:4] * np.stack([vl[:, 1], -vl[:, 0]], axis=1)
    v[:, 0:2], v[:, 2], a[:, 0:2], a[:, 2] = vl, omega[:, 3], al, wdot[:, 3]
    for jn, (ch, pa) in HINGE_OF.items():
        iq, iv = gm.q_index(jn), gm.v_index(jn)
        q[:, iq] = beta[:, ch] - beta[:, pa]
        v[:, iv] = omega[:, ch] - omega[:, pa]
        a[:, iv] = wdot[:, ch] - wdot[:, pa]

    # ---- 2. total ground reaction (free-body RNEA)
    free = inverse_dynamics(gm, q, v, a)
    F = free.base_force_W                                                # (n, 2)
    M_O = free.base_moment + hip[:, 0] * F[:, 1] - hip[:, 1] * F[:, 0]  # about the world origin
    data = gm.data()
    grf_newton = np.zeros((n, 2))
    m_tot = gm.total_mass_kg
    for i in range(n):
        pin.centerOfMass(gm.model, data, q[i], v[i], a[i])
        grf_newton[i] = m_tot * data.acom[0][:2] + m_tot * np.array([0.0, g])   # model gravity −g ŷ: shifted by dg

    # floor geometry of each foot: world x of the contact point, ankle/heel and instep/toe ends
    feet = {}
    for side in ("right", "left"):
        g_ = geo[side]
        cx = hip[:, 0] + contact[side][:, 0]
        hx, tx = hip[:, 0] + g_["heel"][:, 0], hip[:, 0] + g_["toe"][:, 0]
        feet[side] = {"contact_x": cx, "heel_x": np.minimum(hx, tx), "toe_x": np.maximum(hx, tx),
                      "ankle_x": hip[:, 0] + g_["ankle"][:, 0]}

    # ---- 3. split between the feet
    warnings: list[str] = []
    fR, fL = np.zeros((n, 2)), np.zeros((n, 2))
    copR, copL = feet["right"]["contact_x"].copy(), feet["left"]["contact_x"].copy()
    if rule == "measured":
        if measured_grf is None:
            raise InvalidInput("measured_grf", "double_support='measured' needs the per-foot GRF")
        for side, fv, cp in (("right", fR, None), ("left", fL, None)):
            mg = measured_grf[side]
            fv[:, 0], fv[:, 1] = mg["grf_x_N"], mg["grf_y_N"]
        # measured COPs are forward of each foot's ankle
        copR = feet["right"]["ankle_x"] + np.asarray(measured_grf["right"]["cop_x_m"], float)
        copL = feet["left"]["ankle_x"] + np.asarray(measured_grf["left"]["cop_x_m"], float)
    else:
        for i in range(n):
            if not ds[i]:
                side_f, other = (fR, fL) if w[i] >= 0.5 else (fL, fR)
                side_f[i] = F[i]
                cop = M_O[i] / F[i, 1] if F[i, 1] > 1e-9 else np.nan
                (copR if w[i] >= 0.5 else copL)[i] = cop
                continue
            if rule == "smooth_transition" or F[i, 1] <= 0:
                fR[i], fL[i] = w[i] * F[i], (1 - w[i]) * F[i]
                xr, xl = feet["right"]["contact_x"][i], feet["left"]["contact_x"][i]
                delta = (M_O[i] - xr * fR[i, 1] - xl * fL[i, 1]) / F[i, 1]
                copR[i], copL[i] = xr + delta, xl + delta
            else:
                fR[i], fL[i], copR[i], copL[i] = _min_torque_split(gm, q[i], v[i], a[i], F[i], M_O[i], w[i], feet,
                                                                  i, friction_coefficient, warnings)
    # ---- 4. joint torques with the feet forces applied
    pts = lambda cx: np.stack([np.nan_to_num(cx), np.zeros(n)], axis=1)   # noqa: E731
    out = inverse_dynamics(gm, q, v, a, {"right_ankle": (fR, pts(copR)), "left_ankle": (fL, pts(copL))})
    tau = {jn: out.torque(jn) for jn in HINGE_OF}
    res_f = out.base_force_W
    res_m = out.base_moment
    for side, cop, fv in (("right", copR, fR), ("left", copL, fL)):
        loaded = fv[:, 1] > 1e-6 * m_tot * g
        lo, hi = feet[side]["heel_x"], feet[side]["toe_x"]
        outside = np.where(loaded, np.maximum(lo - cop, 0) + np.maximum(cop - hi, 0), 0.0)
        feet[side].update(force=fv, cop_x=np.where(loaded, cop, np.nan), cop_outside_m=np.nan_to_num(outside))
        if np.any(outside > 1e-3):
            k = int(np.argmax(outside))
            warnings.append(f"{side} COP leaves the foot by up to {outside[k] * 100:.1f} cm (at {pct[k]:.0f} % of the "
                            "cycle): the prescribed motion needs a longer foot or an ankle moment the model has not")
    return DynamicResult(tau, feet, w, F, grf_newton, res_f, res_m, hip, hip_v, hip_a, ds, rule, warnings)


def _min_torque_split(gm, q, v, a, F, M_O, w, feet, i, mu, warnings):
    """QP over the two foot wrenches (fx, fy, moment about the contact point) per foot."""
    xr, xl = feet["right"]["contact_x"][i], feet["left"]["contact_x"][i]
    # hinge torques are affine in the six wrench components: build the map with unit wrenches
    n1 = np.ones((1, 2))
    base = inverse_dynamics(gm, q[None], v[None], a[None]).tau[0]
    cols = []
    for side, x0 in (("right", xr), ("left", xl)):
        jn = f"{side}_ankle"
        for f, mz in (((1.0, 0.0), 0.0), ((0.0, 1.0), 0.0), ((0.0, 0.0), 1.0)):
            r = inverse_dynamics(gm, q[None], v[None], a[None],
                                 {jn: (np.array([f]), np.array([[x0, 0.0]]), np.array([mz]))}).tau[0]
            cols.append(r - base)
    A = np.array(cols).T[3:]                    # hinge rows only
    b0 = base[3:]
    E = np.array([[1, 0, 0, 1, 0, 0], [0, 1, 0, 0, 1, 0], [0, xr, 1, 0, xl, 1]], float)
    e = np.array([F[0], F[1], M_O])
    lim = []
    for side, x0 in (("right", xr), ("left", xl)):
        lim.append((feet[side]["heel_x"][i] - x0, feet[side]["toe_x"][i] - x0))
    cons = [{"type": "eq", "fun": lambda z: E @ z - e, "jac": lambda z: E}]
    G, h = [], []
    for k, (lo, hi) in enumerate(lim):
        o = 3 * k
        rows = [(o + 1, -1.0, None)]            # fy ≥ 0
        G += [np.eye(6)[o + 1]]
        h += [0.0]
        G += [np.eye(6)[o + 1] * mu - np.eye(6)[o], np.eye(6)[o + 1] * mu + np.eye(6)[o]]   # μ fy ∓ fx ≥ 0
        h += [0.0, 0.0]
        # COP within the foot: moment about the contact m = (x_cop − x0) fy ∈ [lo fy, hi fy]
        G += [np.eye(6)[o + 2] - lo * np.eye(6)[o + 1], hi * np.eye(6)[o + 1] - np.eye(6)[o + 2]]
        h += [0.0, 0.0]
        del rows
    G, h = np.array(G), np.array(h)
    cons.append({"type": "ineq", "fun": lambda z: G @ z - h, "jac": lambda z: G})
    z0 = np.array([w * F[0], w * F[1], 0.0, (1 - w) * F[0], (1 - w) * F[1], 0.0])
    z0[2] = w * (M_O - xr * z0[1] - xl * z0[4])
    z0[5] = (1 - w) * (M_O - xr * z0[1] - xl * z0[4])
    fun = lambda z: float(np.sum((b0 + A @ z) ** 2))                     # noqa: E731
    jac = lambda z: 2 * A.T @ (b0 + A @ z)                               # noqa: E731
    sol = minimize(fun, z0, jac=jac, constraints=cons, method="SLSQP", options={"maxiter": 200, "ftol": 1e-12})
    z = sol.x if sol.success else z0
    if not sol.success:
        warnings.append(f"min_torque: no feasible split at sample {i} ({sol.message}); smooth transition used")
    fR, fL = z[0:2], z[3:5]
    copR = xr + (z[2] / fR[1] if fR[1] > 1e-9 else 0.0)
    copL = xl + (z[5] / fL[1] if fL[1] > 1e-9 else 0.0)
    del n1
    return fR, fL, copR, copL
