"""OpenSim parity: our inverse dynamics of OpenSim's own files equals OpenSim 4.6's InverseDynamicsTool (fixtures in
``opensim_fixtures/``, made by ``bench/make_opensim_fixtures.py``) to ≤ 0.01 N·m RMS — including a CustomJoint knee
whose translations are SimmSplines of the knee angle, which only the driven-joint method reproduces — and OpenSim's
own planar gait model (``gait10dof18musc``, from opensim-core's tests: OpenSim 3 format, the Yamaguchi–Zajac knee's
splines inside MultiplierFunctions, talus/calcaneus/toes welded, a lumbar joint) with that test's ExternalLoads file.
Measured (max RMS over the coordinates): leg_pin 3.1e-9, biped 3.4e-9, gait10dof18musc 7.1e-5 N·m (pelvis_tilt;
knees 4e-6). The last is OpenSim's, not ours: OpenSim 4.6 upgrades an OpenSim 3 file with its joint locations and
inertias rounded to six significant digits (the back joint at −0.103175206 m becomes −0.103175, the pelvis's Izz
0.058707499355607 becomes 0.0587075 — visible in the model it prints back); we read the file's own digits, and our
reading of OpenSim's printed upgrade equals its tool's moments to 3e-9 (checked 2026-12-22 with the bench's opensim)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from gaitdyn.io import (
    FileFormatError,
    parse_external_loads,
    parse_storage,
    read_external_loads,
    read_osim,
    read_storage,
)
from gaitdyn.io.functions import Constant
from gaitdyn.trials import opensim_inverse_dynamics

FIX = Path(__file__).resolve().parent / "opensim_fixtures"
CASES = ("leg_pin", "biped_spline_knee", "gait10dof18musc")


def _files(stem):
    return (read_osim(FIX / f"{stem}.osim"), read_storage(FIX / f"{stem}_coordinates.mot"),
            read_storage(FIX / f"{stem}_grf.mot"), read_external_loads(FIX / f"{stem}_external_loads.xml"),
            read_storage(FIX / f"{stem}_id.sto"))


@pytest.mark.parametrize("stem", CASES)
def test_generalised_forces_equal_opensim(stem):
    model, coords, grf, loads, ref = _files(stem)
    r = opensim_inverse_dynamics(model, coords, grf, loads)
    assert set(r.labels) == set(ref.labels)
    np.testing.assert_allclose(r.time_s, ref.time_s, atol=1e-9)
    rms = {lab: float(np.sqrt(np.mean((r.generalized_forces[:, j] - ref.column(lab)) ** 2)))
           for j, lab in enumerate(r.labels)}
    assert max(rms.values()) <= 0.01, rms
    assert min(float(np.sqrt(np.mean(ref.column(lab) ** 2))) for lab in r.labels) > 5.0   # not vacuous
    print(stem, "max RMS vs OpenSim [N·m or N]:", max(rms.values()))


def test_the_spline_translation_matters():
    """Dropping the knee's coupled translation (a plain pin knee) misses OpenSim by far more than the tolerance."""
    model, coords, grf, loads, ref = _files("biped_spline_knee")
    frozen = []
    for d in model.dofs:
        if d.kind in ("tx", "ty"):
            k, f, w = d.terms[0]
            c0 = float(f(np.array([model.defaults[k]]))[0])
            d = dataclasses.replace(d, terms=((k, Constant(c0), w),))
        frozen.append(d)
    rigid = dataclasses.replace(model, dofs=tuple(frozen))
    r = opensim_inverse_dynamics(rigid, coords, grf, loads)
    err = r.force("knee_angle_r") - ref.column("knee_angle_r_moment")
    assert np.sqrt(np.mean(err ** 2)) > 0.5


def test_bad_loads_and_motions_name_the_file_and_place():
    model, coords, grf, loads, _ = _files("biped_spline_knee")
    text = (FIX / "biped_spline_knee_external_loads.xml").read_text().replace(
        "<applied_to_body>calcn_l</applied_to_body>", "<applied_to_body>foot_l</applied_to_body>")
    with pytest.raises(FileFormatError) as e:
        opensim_inverse_dynamics(model, coords, grf, parse_external_loads(text, "loads.xml"))
    assert e.value.file == "loads.xml" and "grf_calcn_l" in e.value.place and "foot_l" in e.value.reason
    extra = parse_storage((FIX / "biped_spline_knee_coordinates.mot").read_text().replace(
        "pelvis_tilt", "pelvis_list", 1), "ik.mot")
    with pytest.raises(FileFormatError, match=r"ik.mot \(column 'pelvis_list'\): not a coordinate"):
        opensim_inverse_dynamics(model, extra, grf, loads)
    no_grf = parse_storage((FIX / "biped_spline_knee_grf.mot").read_text().replace(
        "l_ground_force_vy", "l_ground_force_wy"), "grf.mot")
    with pytest.raises(FileFormatError, match=r"grf.mot \(column 'l_ground_force_vy'\): no such column"):
        opensim_inverse_dynamics(model, coords, no_grf, loads)


def test_missing_coordinates_take_their_defaults_with_a_warning():
    model, coords, grf, loads, _ = _files("leg_pin")
    k = coords.labels.index("ankle_angle")
    keep = [j for j in range(len(coords.labels)) if j != k]
    fewer = dataclasses.replace(coords, data=coords.data[:, keep], labels=tuple(coords.labels[j] for j in keep))
    r = opensim_inverse_dynamics(model, fewer, grf, loads)
    assert any("ankle_angle" in w for w in r.warnings)
    np.testing.assert_allclose(r.values[:, model.coordinate_index("ankle_angle")], 0.0)


def _coord(name, motion="rotational"):
    return (f'<Coordinate name="{name}"><motion_type>{motion}</motion_type><default_value>0</default_value>'
            "<locked>false</locked></Coordinate>")


def _axis(name, coord, axis, func):
    return (f'<TransformAxis name="{name}"><coordinates>{coord}</coordinates><axis>{axis}</axis>'
            f"<function>{func}</function></TransformAxis>")


def _body3(name, mass, com, izz, joint=""):
    return (f'<Body name="{name}"><mass>{mass}</mass><mass_center>{com}</mass_center><inertia_xx>{izz * 0.9!r}'
            f"</inertia_xx><inertia_yy>{izz * 0.3!r}</inertia_yy><inertia_zz>{izz}</inertia_zz><inertia_xy>0"
            f"</inertia_xy><inertia_xz>0</inertia_xz><inertia_yz>0</inertia_yz><Joint>{joint}</Joint></Body>")


def _pin3(name, parent, loc_in_parent, ori_in_parent, loc, coord):
    return (f'<PinJoint name="{name}"><parent_body>{parent}</parent_body><location_in_parent>{loc_in_parent}'
            f"</location_in_parent><orientation_in_parent>{ori_in_parent}</orientation_in_parent><location>{loc}"
            f"</location><orientation>0 0 0</orientation><CoordinateSet><objects>{_coord(coord)}</objects>"
            "</CoordinateSet><reverse>false</reverse></PinJoint>")


LINEAR = "<LinearFunction><coefficients> 1 0</coefficients></LinearFunction>"
ZERO = "<Constant><value>0</value></Constant>"
# leg_pin.osim written the OpenSim 3 way: joints inside their child bodies, inertia_xx… elements, <function>
# wrappers, the root a CustomJoint (rz, tx, ty) with a constant z offset wrapped in a MultiplierFunction
ROOT3 = ('<CustomJoint name="hip_base"><parent_body>ground</parent_body><location_in_parent>0 0 0'
         "</location_in_parent><orientation_in_parent>0 0 0</orientation_in_parent><location>0 0 0</location>"
         "<orientation>0 0 0</orientation><CoordinateSet><objects>" + _coord("thigh_rz")
         + _coord("hip_tx", "translational") + _coord("hip_ty", "translational")
         + "</objects></CoordinateSet><reverse>false</reverse><SpatialTransform>"
         + _axis("rotation1", "thigh_rz", "0 0 1", LINEAR) + _axis("rotation2", "", "1 0 0", ZERO)
         + _axis("rotation3", "", "0 1 0", ZERO) + _axis("translation1", "hip_tx", "1 0 0", LINEAR)
         + _axis("translation2", "hip_ty", "0 1 0", LINEAR)
         + _axis("translation3", "", "0 0 1", "<MultiplierFunction><function><Constant><value>0.02</value>"
                 "</Constant></function><scale>1</scale></MultiplierFunction>")
         + "</SpatialTransform></CustomJoint>")
LEG_PIN_V3 = ('<?xml version="1.0" encoding="UTF-8" ?><OpenSimDocument Version="30000"><Model name="leg_pin_v3">'
              "<gravity> 0 -9.80665 0</gravity><BodySet><objects>" + _body3("ground", 0, "0 0 0", 0)
              + _body3("thigh", 7.2, "0.01 -0.18 0", 0.12, ROOT3)
              + _body3("shank", 3.1, "-0.005 -0.17 0", 0.045, _pin3("knee", "thigh", "0 -0.41 0", "0 0 0.05", "0 0 0",
                                                                     "knee_angle"))
              + _body3("foot", 1.0, "0.06 -0.03 0", 0.004, _pin3("ankle", "shank", "0 -0.4 0", "0 0 0",
                                                                 "-0.02 0.01 0", "ankle_angle"))
              + "</objects></BodySet></Model></OpenSimDocument>")


def test_opensim3_document_gives_opensims_answer():
    from gaitdyn.io import parse_osim
    _, coords, grf, loads, ref = _files("leg_pin")
    model = parse_osim(LEG_PIN_V3, "leg_pin_v3.osim")
    assert model.coordinates == ("thigh_rz", "hip_tx", "hip_ty", "knee_angle", "ankle_angle")
    r = opensim_inverse_dynamics(model, coords, grf, loads)
    for j, lab in enumerate(r.labels):
        assert np.sqrt(np.mean((r.generalized_forces[:, j] - ref.column(lab)) ** 2)) <= 0.01, lab


def test_body_poses_equal_pinocchio_frames():
    from gaitdyn.dynamics import frame_kinematics_series
    model, coords, grf, loads, _ = _files("biped_spline_knee")
    r = opensim_inverse_dynamics(model, coords, grf, loads)
    from gaitdyn.trials.filtering import quintic_derivatives
    C, Cd, Cdd = quintic_derivatives(r.time_s, r.values)
    q, v, _ = model.motion(C, Cd, Cdd)
    poses = model.body_poses(q)
    for body in ("pelvis", "femur_r", "tibia_l", "calcn_r", "toes_l"):
        p, _ = frame_kinematics_series(model.gm.model, body, q, v)
        np.testing.assert_allclose(poses[body][:, :2], p, atol=1e-12)


def test_loads_expressed_in_the_foot_give_the_same_moments():
    """The same GRF with its point and force expressed in calcn (as insole data would be) → OpenSim's answer."""
    import dataclasses

    from gaitdyn.trials.filtering import quintic_derivatives
    model, coords, grf, loads, ref = _files("biped_spline_knee")
    r0 = opensim_inverse_dynamics(model, coords, grf, loads)
    C, Cd, Cdd = quintic_derivatives(r0.time_s, r0.values)
    q, _, _ = model.motion(C, Cd, Cdd)
    poses = model.body_poses(q)
    data = grf.data.copy()
    for f in loads.forces:
        pose = poses[f.body]
        c, s = np.cos(pose[:, 2]), np.sin(pose[:, 2])
        iv = [grf.labels.index(x) for x in f.columns(f.force_identifier)]
        ip = [grf.labels.index(x) for x in f.columns(f.point_identifier)]
        F, P = data[:, iv[:2]].copy(), data[:, ip[:2]] - pose[:, :2]
        data[:, iv[0]], data[:, iv[1]] = c * F[:, 0] + s * F[:, 1], -s * F[:, 0] + c * F[:, 1]
        data[:, ip[0]], data[:, ip[1]] = c * P[:, 0] + s * P[:, 1], -s * P[:, 0] + c * P[:, 1]
    local = dataclasses.replace(grf, data=data)
    in_foot = dataclasses.replace(loads, forces=tuple(dataclasses.replace(f, force_frame=f.body, point_frame=f.body)
                                                      for f in loads.forces))
    r = opensim_inverse_dynamics(model, coords, local, in_foot)
    for j, lab in enumerate(r.labels):
        assert np.sqrt(np.mean((r.generalized_forces[:, j] - ref.column(lab)) ** 2)) <= 0.01, lab
