"""``POST /v1/trials/inverse-dynamics`` through the real app (in-process compute): the C3D and OpenSim multipart
forms and the JSON form give the library's numbers with the names DESIGN.md fixes; CSV and .sto exports; bad files
and bad requests are 422 problems naming the part and the place."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from fastapi.testclient import TestClient

from gaitdyn.api import create_app
from gaitdyn.api.settings import Settings
from gaitdyn.api.trials.settings import TrialSettings, get_trial_settings
from gaitdyn.io import parse_storage, read_c3d, read_storage
from gaitdyn.trials import JOINTS, c3d_inverse_dynamics

URL = "/v1/trials/inverse-dynamics"
FIX = Path(__file__).resolve().parent / "opensim_fixtures"
C3D = ("c3d_plugin_gait_child_btkdata", "PiG_Motion-FlatFoot-Full.c3d")


@pytest.fixture(scope="module")
def client():
    app = create_app(Settings(isolate_compute=False, max_body_bytes=20_000_000))
    with TestClient(app) as c:
        yield c


@pytest.fixture(scope="module")
def c3d_bytes(ref_data):
    return (ref_data / C3D[0] / C3D[1]).read_bytes()


def _opensim_files(stem="biped_spline_knee"):
    return {"model": (f"{stem}.osim", (FIX / f"{stem}.osim").read_bytes()),
            "coordinates": ("ik.mot", (FIX / f"{stem}_coordinates.mot").read_bytes()),
            "grf": ("grf.mot", (FIX / f"{stem}_grf.mot").read_bytes()),
            "external_loads": ("loads.xml", (FIX / f"{stem}_external_loads.xml").read_bytes())}


def _problem(r, field):
    assert r.status_code == 422, r.text
    assert r.headers["content-type"].startswith("application/problem+json")
    body = r.json()
    assert body["field"] == field, body
    return body


def test_c3d_upload_gives_the_library_result(client, c3d_bytes, ref_data):
    r = client.post(URL, files={"c3d": ("walk.c3d", c3d_bytes, "application/octet-stream")})
    assert r.status_code == 200, r.text
    d = r.json()
    assert set(d["joints"]) == set(JOINTS) and d["grf_source"] == "measured" and d["body_mass_kg"] == 47.5
    assert d["time_s"][0] == pytest.approx(1.47) and len(d["time_s"]) == 315
    assert {e["kind"] for e in d["events"]} == {"foot_strike", "foot_off"} and len(d["events"]) == 12
    assert d["filter_cutoff_hz"] == 6.0 and d["events_source"] == "file" and len(d["strides"]) == 5
    assert set(d["cycle"]) == set(JOINTS) and len(d["cycle"]["right_knee"]["mean_moment_N_m"]) == 101
    lib = c3d_inverse_dynamics(read_c3d(ref_data / C3D[0] / C3D[1]))
    ours = np.array([np.nan if v is None else v for v in d["joints"]["right_hip"]["moment_N_m"]])
    np.testing.assert_allclose(ours, lib.moments_N_m["right_hip"], equal_nan=True, rtol=1e-12, atol=1e-12)
    per_kg = np.array([np.nan if v is None else v for v in d["joints"]["left_ankle"]["moment_N_m_per_kg"]])
    np.testing.assert_allclose(per_kg, lib.moments_N_m["left_ankle"] / 47.5, equal_nan=True)


def test_c3d_options_subject_csv_and_sto(client, c3d_bytes):
    files = {"c3d": ("walk.c3d", c3d_bytes)}
    data = {"options": json.dumps({"filter_cutoff_hz": 10}), "subject": json.dumps({"mass_kg": 50})}
    d = client.post(URL, files=files, data=data).json()
    assert d["filter_cutoff_hz"] == 10 and d["body_mass_kg"] == 50
    r = client.post(URL, files=files, headers={"accept": "text/csv"})
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/csv")
    header = r.text.splitlines()[0].split(",")
    assert header[:3] == ["time_s", "right_hip_moment_N_m", "right_hip_moment_N_m_per_kg"]
    sto = client.post(URL + "?format=sto", files=files)
    assert sto.status_code == 200
    t = parse_storage(sto.text, "out.sto", allow_nan=True)          # NaN: a foot down on no plate
    assert np.isnan(t.column("right_hip_moment")).any() and np.isfinite(t.column("right_hip_moment")).sum() > 150
    assert t.labels == tuple(f"{j}_moment" for j in JOINTS) and t.time_s.size == 315


@pytest.mark.parametrize("stem", ["biped_spline_knee", "gait10dof18musc"])
def test_opensim_upload_equals_opensim(client, stem):
    """Our planar biped and OpenSim's own gait10dof18musc (OpenSim 3 format, its test's ExternalLoads layout)."""
    r = client.post(URL, files=_opensim_files(stem), data={"options": json.dumps({"filter_cutoff_hz": 0})})
    assert r.status_code == 200, r.text
    d = r.json()
    ref = read_storage(FIX / f"{stem}_id.sto")
    for lab, vals in d["generalized_forces"].items():
        assert np.sqrt(np.mean((np.array(vals) - ref.column(lab)) ** 2)) <= 0.01, lab
    assert d["joint_mapping"]["right_knee"] == "−knee_angle_r" and d["source"] == "opensim"
    # gait10dof18musc: OpenSim 4.6 upgrades an OpenSim 3 file with its joint locations and inertias rounded to six
    # significant digits (−0.103175206 → −0.103175); we read the file's digits (test_opensim_parity: 7e-5 N·m RMS)
    atol = 1e-4 if stem == "gait10dof18musc" else 1e-6
    np.testing.assert_allclose(d["joints"]["right_knee"]["moment_N_m"], -ref.column("knee_angle_r_moment"), atol=atol)
    sto = client.post(URL + "?format=sto", files=_opensim_files(stem), data={"options": '{"filter_cutoff_hz": 0}'})
    back = parse_storage(sto.text, "id.sto")
    assert set(back.labels) == set(ref.labels)
    np.testing.assert_allclose(back.column("hip_flexion_l_moment"), ref.column("hip_flexion_l_moment"), atol=atol)


def test_json_trial(client, ref_data):
    trial = read_c3d(ref_data / C3D[0] / C3D[1])
    lib = c3d_inverse_dynamics(trial)
    sl = slice(90, 230)                                   # a window with both plate contacts, no gaps
    jc = {side: {f"{k}_xy_m": trial.sagittal(v)[sl].tolist() for k, v in trial.joint_centres_m[side].items()}
          for side in ("right", "left")}
    ta = trial.analog_time_s
    grf = {}
    for c in lib.contacts:
        p = trial.plates[c["plate"] - 1]
        sel = (ta >= trial.time_s[sl][0] - 1e-9) & (ta <= trial.time_s[sl][-1] + 1e-9)
        F, P = trial.sagittal(p.force_N[sel]), trial.sagittal(p.cop_m[sel])
        grf[c["side"]] = {"time_s": ta[sel].tolist(), "grf_x_N": F[:, 0].tolist(), "grf_y_N": F[:, 1].tolist(),
                          "cop_x_m": P[:, 0].tolist(), "cop_y_m": P[:, 1].tolist()}
    events = [{"side": e.side, "kind": e.kind, "time_s": e.time_s} for e in trial.events]
    body = {"subject": {"mass_kg": 47.5}, "trial": {"time_s": trial.time_s[sl].tolist(), "joint_centres": jc,
                                                     "grf": grf, "events": events}}
    r = client.post(URL, json=body)
    assert r.status_code == 200, r.text
    d = r.json()
    assert d["source"] == "json" and len(d["time_s"]) == 140
    ours = np.array([np.nan if v is None else v for v in d["joints"]["right_ankle"]["moment_N_m"]])
    ok = np.isfinite(ours) & np.isfinite(lib.moments_N_m["right_ankle"][sl])
    assert ok.sum() > 80                                 # same physics; only the filter's end effects differ
    mid = ok & (np.arange(140) > 20) & (np.arange(140) < 120)
    assert np.max(np.abs(ours[mid] - lib.moments_N_m["right_ankle"][sl][mid])) < 0.5


@pytest.mark.parametrize(("files", "field", "text"), [
    ({"c3d": ("walk.c3d", b"")}, "c3d", "empty"),
    ({"c3d": ("walk.c3d", b"not a c3d" * 100)}, "c3d", "not a C3D"),
    ({"video": ("x.mp4", b"123")}, "video", "unknown part"),
    ({"model": ("m.osim", b"<x/>")}, "multipart", "no trial files"),
])
def test_bad_uploads(client, files, field, text):
    assert text in _problem(client.post(URL, files=files), field)["detail"]


def test_bad_files_name_part_and_place(client, c3d_bytes):
    b = _problem(client.post(URL, files={"c3d": ("walk.c3d", c3d_bytes[:300_000])}), "c3d")
    assert "data section" in b["detail"] and "truncated" in b["detail"]
    files = _opensim_files()
    files["coordinates"] = ("ik.mot", files["coordinates"][1].replace(b"0.01000000", b"0.00000000", 1))
    f2 = dict(files)
    f2["coordinates"] = ("ik.mot", (FIX / "biped_spline_knee_coordinates.mot").read_text().replace(
        "\n0.01\t", "\n0\t", 1).encode())
    b = _problem(client.post(URL, files=f2), "coordinates")
    assert "line 9, column 'time'" in b["detail"] and "time repeats" in b["detail"]
    f3 = dict(_opensim_files())
    f3["external_loads"] = ("loads.xml", b'<?xml version="1.0"?><!DOCTYPE x [<!ENTITY a "b">]><x>&a;</x>')
    assert "refused" in _problem(client.post(URL, files=f3), "external_loads")["detail"]
    f4 = dict(_opensim_files())
    del f4["grf"], f4["external_loads"]
    assert "not wired for trials" in _problem(client.post(URL, files=f4), "grf")["detail"]
    b = _problem(client.post(URL, files={"c3d": ("w.c3d", c3d_bytes)}, data={"options": '{"filter_cutoff_hz": -1}'}),
                 "options.filter_cutoff_hz")
    assert b["allowed"] == "ge 0.0"


def test_file_size_limit_is_a_setting(client, c3d_bytes):
    client.app.dependency_overrides[get_trial_settings] = lambda: TrialSettings(max_file_bytes=100_000)
    try:
        b = _problem(client.post(URL, files={"c3d": ("w.c3d", c3d_bytes)}), "c3d")
        assert "GAITDYN_TRIAL_MAX_FILE_BYTES" in b["allowed"]
        client.app.dependency_overrides[get_trial_settings] = lambda: TrialSettings(max_frames=100)
        assert "at most 100 frames" in _problem(client.post(URL, files={"c3d": ("w.c3d", c3d_bytes)}), "c3d")["detail"]
    finally:
        client.app.dependency_overrides.clear()


