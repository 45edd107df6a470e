"""The per-sample series helpers equal the single-sample wrappers, and keep the physics identities."""

from __future__ import annotations

import ast

import numpy as np
import pinocchio as pin
import pytest

from gaitdyn.body import Subject
from gaitdyn.dynamics import (
    com_acceleration_series,
    com_kinematics,
    com_series,
    frame_kinematics_series,
    grf_by_cause,
    grf_by_cause_series,
    grf_newton,
    grf_root_wrench,
    kinetic_energy,
    load_model,
    mechanical_energy_series,
    potential_energy,
    rnea,
    rnea_series,
    root_wrench_series,
)
from gaitdyn.errors import InvalidInput

from ..conftest import ROOT


def _trajectory(gm, rng, n=7):
    q = rng.uniform(-0.4, 0.4, (n, gm.nq))
    if gm.floating_base:                                # planar base: (x, y, cos φ, sin φ)
        phi = rng.uniform(-0.3, 0.3, n)
        q[:, 2], q[:, 3] = np.cos(phi), np.sin(phi)
    return q, rng.uniform(-3, 3, (n, gm.nv)), rng.uniform(-20, 20, (n, gm.nv))


@pytest.mark.parametrize("model", ["ip", "hat", "biped7"])
def test_series_equal_the_single_sample_wrappers(model, rng):
    gm = load_model(model, Subject(height_m=1.7, mass_kg=66))
    q, v, a = _trajectory(gm, rng)
    tau = rnea_series(gm, q, v, a)
    root = root_wrench_series(gm, q, v, a)
    split = grf_by_cause_series(gm, q, v, tau)
    com = com_series(gm, q, v, a)
    for i in range(len(q)):
        np.testing.assert_array_equal(tau[i], rnea(gm, q[i], v[i], a[i]))
        one = grf_root_wrench(gm, q[i], v[i], a[i])       # the planar-root twin's RNEA: equal to round-off
        f_tol = 1e-14 * max(1.0, float(np.max(np.abs(one.force_N))))
        np.testing.assert_allclose(root.force_N[i], one.force_N, rtol=0, atol=f_tol)
        assert root.moment_about_origin_N_m[i] == pytest.approx(one.moment_about_origin_N_m, rel=1e-14, abs=1e-12)
        s = grf_by_cause(gm, q[i], v[i], tau[i])
        # batched terms (RNEA sweeps, planar COM kinematics): round-off of the largest part, grown by M's condition
        M = pin.crba(gm.model, gm.data(), q[i])
        cond = float(np.linalg.cond(np.triu(M) + np.triu(M, 1).T))
        tol = 1e-15 * cond * max(1.0, float(np.max(np.abs([s.total, *s.joints.values()]))))
        np.testing.assert_allclose(split.total[i], s.total, rtol=0, atol=tol)
        for j in s.joints:
            np.testing.assert_allclose(split.joints[j][i], s.joints[j], rtol=0, atol=tol)
        c = com_kinematics(gm, q[i], v[i], a[i])
        np.testing.assert_allclose(com.p[i], c.p[:2], rtol=0, atol=1e-15)
        np.testing.assert_allclose(com.a[i], c.a[:2], rtol=0, atol=1e-12)
    # the parts sum to the total up to round-off of the largest part (biped7's random states: parts of ~7e4 N)
    largest = float(np.max(np.abs([split.total, *split.joints.values()])))
    assert np.max(split.residual_N) < 1e-13 * largest
    # Newton: m a_com − m g⃗ equals the root-wrench GRF (the torques are those of inverse dynamics)
    g = np.array([0.0, -gm.gravity_m_s2])
    np.testing.assert_allclose(gm.total_mass_kg * (com_acceleration_series(gm, q, v, a) - g), root.force_N,
                               rtol=0, atol=1e-8)
    np.testing.assert_allclose(split.total, root.force_N, rtol=0, atol=1e-8)
    np.testing.assert_allclose(root.force_N[0], grf_newton(gm, q[0], v[0], a[0]), rtol=0, atol=1e-8)


def test_com_acceleration_series_on_a_floating_base(rng):
    gm = load_model("biped7_floating")
    q, v, a = _trajectory(gm, rng)
    acc = com_acceleration_series(gm, q, v, a)
    assert acc.shape == (len(q), 2)
    for i in range(len(q)):
        np.testing.assert_allclose(acc[i], com_kinematics(gm, q[i], v[i], a[i]).a[:2], rtol=0, atol=1e-12)


def test_frame_and_energy_series(rng):
    gm = load_model("ip")
    q, v, _ = _trajectory(gm, rng)
    p, vel = frame_kinematics_series(gm, "hip_center", q, v)
    l1 = gm.body.segment("leg").length_m
    np.testing.assert_allclose(p, l1 * np.stack([-np.sin(q[:, 0]), np.cos(q[:, 0])], axis=1), atol=1e-14)
    np.testing.assert_allclose(vel, l1 * v * np.stack([-np.cos(q[:, 0]), -np.sin(q[:, 0])], axis=1), atol=1e-13)
    e = mechanical_energy_series(gm, q, v)
    np.testing.assert_allclose(e, [kinetic_energy(gm, q[i], v[i]) + potential_energy(gm, q[i]) for i in range(len(q))],
                               rtol=1e-15)


def test_series_refuse_bad_shapes_by_name():
    gm = load_model("hat")
    with pytest.raises(InvalidInput) as ei:
        rnea_series(gm, np.zeros((3, 2)), np.zeros((2, 2)), np.zeros((3, 2)))
    assert ei.value.argument == "v"
    with pytest.raises(InvalidInput):
        com_series(gm, np.full((3, 2), np.nan), np.zeros((3, 2)))
    with pytest.raises(InvalidInput):
        grf_by_cause_series(load_model("biped7_floating"), np.zeros((1, 10)), np.zeros((1, 9)), np.zeros((1, 9)))


def _imports(path):
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            yield from (a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            yield node.module.split(".")[0]


def test_only_dynamics_imports_pinocchio():
    """gaitdyn.dynamics is the one package on Pinocchio (gaitdyn.orthosis is pending its rewrite, issue 11)."""
    pkg = ROOT / "service" / "gaitdyn"
    pending = {"orthosis"}
    offenders = [str(p.relative_to(pkg)) for p in pkg.rglob("*.py")
                 if p.relative_to(pkg).parts[0] not in {"dynamics", *pending} and "pinocchio" in set(_imports(p))]
    assert offenders == []
