"""The batched series helpers of gaitdyn.dynamics are the per-sample code, bit for bit (or to round-off where the
batched route sums differently, as stated per test)."""

from __future__ import annotations

import numpy as np
import pytest

from gaitdyn.body import Subject
from gaitdyn.dynamics import grf_by_cause, grf_by_cause_series, load_model


def _random_trajectory(gm, n, seed):
    rng = np.random.default_rng(seed)
    q = rng.uniform(-0.6, 0.6, (n, gm.nq))
    v = rng.uniform(-3, 3, (n, gm.nv))
    tau = rng.uniform(-60, 60, (n, gm.nv))
    return q, v, tau


def _close(x, y, scale):
    np.testing.assert_allclose(x, y, rtol=0, atol=1e-12 * max(1.0, scale))


@pytest.mark.parametrize("name", ["ip", "hat", "biped7"])
def test_grf_by_cause_series_is_the_per_sample_split(name):
    """The batched split (M and g from RNEA sweeps, J_com and J̇_com v from the planar kinematics) against the
    per-sample one (CRBA, nonLinearEffects, computeGeneralizedGravity, jacobianCenterOfMass), to 1e-15 × cond(M)
    of the largest part: they sum differently."""
    import pinocchio as pin
    gm = load_model(name, Subject(height_m=1.7, mass_kg=66))
    q, v, tau = _random_trajectory(gm, 37, 3)
    s = grf_by_cause_series(gm, q, v, tau)
    data = gm.data()
    for i in range(len(q)):
        one = grf_by_cause(gm, q[i], v[i], tau[i])
        # everything passes through M⁻¹: the terms' round-off grows by M's condition number (biped7's feet: ~1e4 here),
        # relative to the largest part (the joints' parts can be far larger than the total they sum to)
        M = pin.crba(gm.model, data, q[i])
        cond = float(np.linalg.cond(np.triu(M) + np.triu(M, 1).T))
        scale = 1e-3 * cond * float(np.max(np.abs([one.total, one.gravity, one.velocity, *one.joints.values()])))
        _close(s.total[i], one.total, scale)
        _close(s.gravity[i], one.gravity, scale)
        _close(s.velocity[i], one.velocity, scale)
        _close(s.a[i], one.a, 1e-3 * cond * float(np.max(np.abs(one.a))))
        for nm, part in one.joints.items():
            _close(s.joints[nm][i], part, scale)


@pytest.mark.parametrize("name", ["ip", "hat", "biped7"])
def test_root_wrench_series_is_the_per_sample_wrench(name):
    from gaitdyn.dynamics import root_wrench_series
    from gaitdyn.dynamics.grf import root_wrench_unchecked
    from gaitdyn.dynamics.series import _planar_root_twin
    gm = load_model(name, Subject())
    q, v, a = _random_trajectory(gm, 23, 5)
    s = root_wrench_series(gm, q, v, a)
    data = gm.data()
    assert _planar_root_twin(gm.model) is not None             # the batched route is the one under test
    for i in range(len(q)):
        w = root_wrench_unchecked(gm.model, data, q[i], v[i], a[i])
        scale = max(1.0, float(np.max(np.abs(w.force_N))), float(np.max(np.abs(w.tau))))
        np.testing.assert_allclose(s.force_N[i], w.force_N, rtol=0, atol=1e-14 * scale)
        np.testing.assert_allclose(s.tau[i], w.tau, rtol=0, atol=1e-14 * scale)
        assert s.moment_about_origin_N_m[i] == pytest.approx(w.moment_about_origin_N_m, rel=1e-14, abs=1e-14 * scale)


def _pin_state(gm, n, seed):
    import pinocchio as pin
    rng = np.random.default_rng(seed)
    m = gm.model
    q = np.array([pin.randomConfiguration(m, -np.ones(m.nq), np.ones(m.nq)) for _ in range(n)])
    if m.joints[1].shortname() == "JointModelPlanar":
        phi = rng.uniform(-1, 1, n)
        q[:, 2], q[:, 3] = np.cos(phi), np.sin(phi)
    return q, rng.uniform(-2, 2, (n, m.nv))


@pytest.mark.parametrize("name", ["ip", "hat", "biped7", "biped7_floating"])
def test_planar_frame_and_com_kinematics_equal_pinocchio_to_round_off(name):
    import pinocchio as pin

    from gaitdyn.dynamics import com_series, frame_kinematics_series
    gm = load_model(name, Subject(height_m=1.66, mass_kg=58))
    m, data = gm.model, gm.data()
    q, v = _pin_state(gm, 25, 7)
    a = np.random.default_rng(8).uniform(-6, 6, v.shape)
    com = com_series(gm, q, v)
    com_a = com_series(gm, q, v, a)
    frames = [f.name for f in m.frames if f.name != "universe"]
    series = {f: frame_kinematics_series(gm, f, q, v) for f in frames}
    for i in range(len(q)):
        pin.centerOfMass(m, data, q[i], v[i])
        np.testing.assert_allclose(com.p[i], data.com[0][:2], rtol=0, atol=1e-15)
        np.testing.assert_allclose(com.v[i], data.vcom[0][:2], rtol=0, atol=1e-14)
        pin.centerOfMass(m, data, q[i], v[i], a[i])
        np.testing.assert_allclose(com_a.p[i], data.com[0][:2], rtol=0, atol=1e-15)
        np.testing.assert_allclose(com_a.a[i], data.acom[0][:2], rtol=0, atol=1e-13)
        pin.forwardKinematics(m, data, q[i], v[i])
        pin.updateFramePlacements(m, data)
        for f in frames:
            fid = m.getFrameId(f)
            np.testing.assert_allclose(series[f][0][i], data.oMf[fid].translation[:2], rtol=0, atol=1e-14)
            np.testing.assert_allclose(series[f][1][i], pin.getFrameVelocity(m, data, fid, pin.LOCAL_WORLD_ALIGNED)
                                       .linear[:2], rtol=0, atol=1e-14)


def test_grf_by_cause_series_with_the_callers_terms_is_its_own_to_round_off():
    """The caller's CRBA (upper triangle), bias and gravity give the split the series computes itself, to round-off;
    given the series' own batched terms, the same bits."""
    import pinocchio as pin

    from gaitdyn.dynamics.inverse import mass_matrix_batch, rnea_batch
    gm = load_model("hat", Subject())
    q, v, tau = _random_trajectory(gm, 31, 12)
    data = gm.data()
    M = np.array([pin.crba(gm.model, data, qi) for qi in q])
    h = np.array([pin.nonLinearEffects(gm.model, data, qi, vi) for qi, vi in zip(q, v, strict=True)])
    g = np.array([pin.computeGeneralizedGravity(gm.model, data, qi) for qi in q])
    a, b = grf_by_cause_series(gm, q, v, tau), grf_by_cause_series(gm, q, v, tau, crba_upper=M, bias=h, gravity=g)
    scale = float(np.max(np.abs(a.total)))
    for x, y in ((a.total, b.total), (a.gravity, b.gravity), (a.velocity, b.velocity), (a.joints["hip"], b.joints["hip"])):
        _close(x, y, scale)
    _close(a.a, b.a, float(np.max(np.abs(a.a))))
    Mb, gb = mass_matrix_batch(gm.model, q)
    c = grf_by_cause_series(gm, q, v, tau, crba_upper=Mb, bias=rnea_batch(gm.model, q, v, np.zeros_like(v)), gravity=gb)
    for x, y in ((a.total, c.total), (a.gravity, c.gravity), (a.velocity, c.velocity), (a.a, c.a)):
        assert np.array_equal(x, y)


@pytest.mark.parametrize("name", ["ip", "hat", "biped7"])
def test_batched_aba_and_mass_matrix_equal_the_per_sample_calls(name):
    """``aba_batch`` equals ``pin.aba`` sample by sample and ``mass_matrix_batch``'s RNEA columns ``pin.crba`` (upper
    triangle mirrored) and ``computeGeneralizedGravity``, to round-off (abaInParallel runs its own ABA variant: not
    bit-equal to ``pin.aba``, measured within ~1e-15 relative)."""
    import pinocchio as pin

    from gaitdyn.dynamics.inverse import aba_batch, mass_matrix_batch
    gm = load_model(name, Subject(height_m=1.7, mass_kg=66))
    q, v, tau = _random_trajectory(gm, 29, 21)
    data = gm.data()
    a = aba_batch(gm.model, q, v, tau)
    M, G = mass_matrix_batch(gm.model, q)
    for i in range(len(q)):
        ai = pin.aba(gm.model, data, q[i], v[i], tau[i])
        np.testing.assert_allclose(a[i], ai, rtol=0, atol=1e-12 * max(1.0, float(np.max(np.abs(ai)))))
        ref = pin.crba(gm.model, data, q[i]).copy()
        ref = np.triu(ref) + np.triu(ref, 1).T
        np.testing.assert_allclose(M[i], ref, rtol=0, atol=1e-12 * np.max(np.abs(ref)))
        g = pin.computeGeneralizedGravity(gm.model, data, q[i])
        np.testing.assert_allclose(G[i], g, rtol=0, atol=1e-12 * np.max(np.abs(g)))


@pytest.mark.parametrize("name", ["ip", "hat"])
def test_stance_terms_series_equal_the_per_sample_route(name):
    """The stance outputs' batched α, τ_hip, M and h against CRBA + bias + ABA at each sample (the route the
    integrators' right-hand side takes), to round-off; one ABA call counted per sample."""
    import pinocchio as pin

    from gaitdyn.stance.dynamics import StanceDynamics
    gm = load_model(name, Subject())
    sd = StanceDynamics(gm)
    theta, omega = np.linspace(0.35, -0.35, 41), np.linspace(-1.4, -2.1, 41)
    alpha, tau_hip, M, h, g = sd.terms_series(theta, omega)
    assert sd.aba_calls == 41
    data = gm.data()
    for i, (th, om) in enumerate(zip(theta, omega, strict=True)):
        q, v = th * sd.d, om * sd.d
        Mi = pin.crba(gm.model, data, q).copy()
        hi = pin.nonLinearEffects(gm.model, data, q, v).copy()
        tau = np.zeros(gm.nv)
        if sd.hat:
            tau[1] = (Mi[0, 1] - Mi[1, 1]) * (-hi[0] / (Mi[0, 0] - Mi[0, 1])) + hi[1]
        a = pin.aba(gm.model, data, q, v, tau)[0]
        assert alpha[i] == pytest.approx(a, rel=1e-13, abs=1e-13)
        assert tau_hip[i] == pytest.approx(tau[-1] if sd.hat else 0.0, rel=1e-13, abs=1e-12)
        np.testing.assert_allclose(h[i], hi, rtol=1e-13, atol=1e-12)
        np.testing.assert_allclose(g[i], pin.computeGeneralizedGravity(gm.model, data, q), rtol=1e-13, atol=1e-12)
        np.testing.assert_allclose(np.triu(M[i]), np.triu(Mi), rtol=1e-13, atol=1e-13)
        assert sd.alpha(th, om) == pytest.approx(alpha[i], rel=1e-13, abs=1e-13)   # the integrators' route


def test_a_root_hinge_not_about_the_world_z_takes_the_per_sample_route():
    """The planar-root twin maps the root's force in the plane: a root placement tilted out of it (even by 1e-8 rad)
    must not take it, and then the series is the per-sample wrench again."""
    import pinocchio as pin

    from gaitdyn.dynamics import root_wrench_series
    from gaitdyn.dynamics.grf import root_wrench_unchecked
    from gaitdyn.dynamics.series import _planar_root_twin
    gm = load_model("hat", Subject())
    assert _planar_root_twin(gm.model) is not None
    tilted = pin.Model(gm.model)
    tilted.jointPlacements[1] = pin.SE3(pin.rpy.rpyToMatrix(1e-8, 0.0, 0.0), np.zeros(3))
    assert _planar_root_twin(tilted) is None
    q, v, a = _random_trajectory(gm, 9, 8)
    s = root_wrench_series(tilted, q, v, a)
    data = tilted.createData()
    for i in range(len(q)):
        w = root_wrench_unchecked(tilted, data, q[i], v[i], a[i])
        assert np.array_equal(s.force_N[i], w.force_N) and s.moment_about_origin_N_m[i] == w.moment_about_origin_N_m


def test_the_mass_matrix_and_bias_come_together():
    from gaitdyn.errors import InvalidInput
    gm = load_model("hat", Subject())
    q, v, tau = _random_trajectory(gm, 5, 2)
    with pytest.raises(InvalidInput, match="together"):
        grf_by_cause_series(gm, q, v, tau, crba_upper=np.zeros((5, 2, 2)))
    with pytest.raises(InvalidInput, match="together"):
        grf_by_cause_series(gm, q, v, tau, bias=np.zeros((5, 2)))
