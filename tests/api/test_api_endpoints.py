"""Every endpoint through TestClient with the lifespan, asserting physics values against the core library, plus
batches, CSV, the committed OpenAPI document, auth, request ids and metrics."""

from __future__ import annotations

import csv
import io
import json
import math

import numpy as np
import pytest
from fastapi.testclient import TestClient

from gaitdyn.api import create_app
from gaitdyn.api.openapi_export import document
from gaitdyn.api.settings import Settings
from gaitdyn.body import Subject
from gaitdyn.dynamics import load_model
from gaitdyn.orthosis import specify_torque
from gaitdyn.stance import simulate_step

from ..conftest import ROOT


@pytest.fixture(scope="module")
def client(default_client):
    return default_client


def test_openapi_document_is_committed_and_current():
    committed = (ROOT / "openapi.json").read_text(encoding="utf-8")
    assert committed == document(), "regenerate: python -m gaitdyn.api.openapi_export openapi.json"
    ops = {op["operationId"] for p in json.loads(committed)["paths"].values() for op in p.values()}
    assert {"stance-simulate", "grf-decompose", "orthosis-specify-torque", "models-list", "models-get",
            "presets-list", "health-live", "health-ready", "metrics"} <= ops


def test_stance_values_equal_the_core(client):
    body = {"model": "hat", "subject": {"height_m": 1.75, "mass_kg": 72},
            "gait": {"cadence_steps_per_min": 100, "step_length_m": 0.7}, "samples": 51}
    r = client.post("/v1/stance/simulations", json=body)
    assert r.status_code == 200, r.text
    d = r.json()
    core = simulate_step("hat", Subject(height_m=1.75, mass_kg=72),
                         {"cadence_steps_per_min": 100, "step_length_m": 0.7}, samples=51)
    s = d["summary"]
    assert s["initial_angular_velocity_rad_per_s"] == pytest.approx(core.summary.initial_angular_velocity_rad_per_s,
                                                                    rel=1e-12)
    assert s["step_time_s"] == pytest.approx(0.6) and s["walking_speed_m_per_s"] == pytest.approx(0.7 * 100 / 60)
    c = d["curves"]
    assert len(c["time_s"]) == 51 and c["gait_cycle_percent"][0] == 5.0
    np.testing.assert_allclose(c["grf_y_N"], core.grf_xy[:, 1], rtol=1e-12)
    np.testing.assert_allclose(c["hip_moment_N_m"], core.hip_moment, rtol=1e-12, atol=1e-12)
    parts = np.array(c["grf_gravitational_y_N"]) + c["grf_centripetal_y_N"] + np.array(c["grf_muscular_y_N"])
    np.testing.assert_allclose(parts, c["grf_y_N"], atol=1e-9)
    assert d["inputs"]["subject"]["mass_kg"] == 72 and d["inputs"]["gait"]["step_length_m"] == 0.7
    assert d["inputs"]["software_version"] and d["checks"]["rnea_hip_moment_residual_N_m"] < 1e-9


@pytest.mark.parametrize("model", ["ip", "hat"])
def test_stance_energy_method_equals_the_reference_integrator(client, model):
    """``integrator.method = "energy"`` (the θ-domain solution, no time integration) over HTTP: the core's energy
    step to the last bit, and the default dop853 step to dop853's own tolerance, with fewer ABA calls."""
    body = {"model": model, "gait": {"preset": "natural"}, "samples": 41}
    ref = client.post("/v1/stance/simulations", json=body).json()
    r = client.post("/v1/stance/simulations", json={**body, "integrator": {"method": "energy"}})
    assert r.status_code == 200, r.text
    d = r.json()
    assert d["inputs"]["integrator"] == {"method": "energy", "dt_s": None}
    core = simulate_step(model, gait="natural", integrator="energy", samples=41)
    np.testing.assert_allclose(d["curves"]["grf_y_N"], core.grf_xy[:, 1], rtol=1e-12)
    for key in ("theta_rad", "theta_dot_rad_per_s", "grf_x_N", "grf_y_N", "hip_moment_N_m"):
        a, b = np.array(d["curves"][key]), np.array(ref["curves"][key])
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-7 * max(1.0, float(np.max(np.abs(b)))), err_msg=key)
    assert d["summary"]["aba_calls"] < ref["summary"]["aba_calls"] and d["summary"]["integrations"] == 0
    assert d["summary"]["initial_angular_velocity_rad_per_s"] == pytest.approx(
        ref["summary"]["initial_angular_velocity_rad_per_s"], rel=1e-8)


def test_stance_defaults_normative_and_csv(client):
    r = client.post("/v1/stance/simulations", json={"compare_to_normative": True})
    d = r.json()
    assert d["summary"]["step_time_s"] == pytest.approx(60 / 105)
    assert "children" in d["normative_comparison"]["population"]
    r = client.post("/v1/stance/simulations", json={"model": "ip", "samples": 11}, headers={"accept": "text/csv"})
    assert r.status_code == 200 and r.headers["content-type"].startswith("text/csv")
    rows = list(csv.DictReader(io.StringIO(r.text)))
    assert len(rows) == 11 and "grf_y_N" in rows[0] and "hip_moment_N_m" in rows[0]
    j = client.post("/v1/stance/simulations", json={"model": "ip", "samples": 11}).json()
    assert float(rows[5]["grf_y_N"]) == j["curves"]["grf_y_N"][5]


def test_stance_batch_keeps_order_and_isolates_failures(client):
    cases = [{"model": "ip"}, {"model": "hat", "gait": {"cadence_steps_per_min": 105, "step_length_m": 2.2}},
             {"model": "hat", "samples": 0}, {"model": "hat", "gait": {"preset": "slow"}}]
    r = client.post("/v1/stance/simulations", json={"cases": cases})
    assert r.status_code == 200
    res = r.json()["results"]
    assert [("summary" in x) for x in res] == [True, False, False, True]
    assert res[1]["field"] == "cases.1.gait.step_length_m" and "1.908" in res[1]["allowed"]
    assert res[2]["field"] == "cases.2.samples" and res[2]["status"] == 422
    assert res[3]["summary"]["cadence_steps_per_min"] == 87.0


def test_grf_decomposition_builtin_and_urdf(client):
    core = simulate_step("hat", samples=41)
    q = np.stack([core.theta, -core.theta], 1)
    v = np.stack([core.theta_dot, -core.theta_dot], 1)
    a = np.stack([core.theta_ddot, -core.theta_ddot], 1)
    traj = {"time_s": core.t.tolist(), "q_rad": q.tolist(), "v_rad_per_s": v.tolist(), "a_rad_per_s2": a.tolist()}
    d = client.post("/v1/grf/decompositions", json={"model": "hat", "trajectory": traj}).json()
    np.testing.assert_allclose(d["total"]["y_N"], core.grf_xy[:, 1], atol=1e-9)
    np.testing.assert_allclose(d["components"]["actuators"]["hip"]["x_N"], core.grf_muscular_xy[:, 0], atol=1e-9)
    assert d["tau_source"] == "inverse_dynamics" and d["split_residual_N"] < 1e-9
    d2 = client.post("/v1/grf/decompositions", json={"model": {"urdf": load_model("hat").urdf}, "trajectory": traj})
    assert d2.status_code == 200 and d2.json()["total"] == d["total"]
    r = client.post("/v1/grf/decompositions", json={"model": "hat", "trajectory": traj}, headers={"accept": "text/csv"})
    assert r.text.splitlines()[0].startswith("time_s,total_x_N,total_y_N,gravity_x_N")


def test_orthosis_values_equal_the_core(client):
    r = client.post("/v1/orthosis/torque-specifications",
                    json={"subject": {"height_m": 1.7, "mass_kg": 68}, "motor": {"gear_ratio": 120, "efficiency": 0.85,
                                                                               "peak_torque_N_m": 2.0}})
    assert r.status_code == 200, r.text
    d = r.json()
    from gaitdyn.orthosis import MotorData
    core = specify_torque(Subject(height_m=1.7, mass_kg=68), motor=MotorData(gear_ratio=120, efficiency=0.85,
                                                                            peak_torque_N_m=2.0))
    for j in ("right_hip", "right_knee", "left_hip", "left_knee", "right_ankle", "left_ankle"):
        assert d["joints"][j]["peak_torque_N_m"] == pytest.approx(core.joints[j].spec.peak_torque_N_m, rel=1e-12)
        assert d["joints"][j]["positive_work_J"] == pytest.approx(core.joints[j].spec.positive_work_J, rel=1e-12)
    assert d["joints"]["right_hip"]["motor"]["peak_motor_torque_N_m"] == pytest.approx(
        core.joints["right_hip"].motor.peak_motor_torque_N_m)
    assert len(d["gait_cycle_percent"]) == 101 and d["gait_cycle_percent"][-1] == 100.0
    assert d["feet"]["right"]["weight_fraction"][30] == pytest.approx(1.0)
    assert "NaN" not in r.text and "Infinity" not in r.text


def test_orthosis_farrell_with_given_angles_and_batch(client, ref_data):
    rows = list(csv.DictReader(open(ref_data / "schwartz2008_normative_children_five_speeds"
                                 / "schwartz2008_sagittal_wide.csv")))
    kin = {"hip_flexion_deg": [float(x["hip_flexion_deg_free_mean"]) for x in rows],
           "knee_flexion_deg": [float(x["knee_flexion_deg_free_mean"]) for x in rows]}
    body = {"method": "farrell", "kinematics": kin, "cadence_cycles_per_min": 50, "filter_cutoff_hz": None}
    r = client.post("/v1/orthosis/torque-specifications", json={"cases": [body, {**body, "cadence_cycles_per_min": 0}]})
    res = r.json()["results"]
    # the listing's reading on these data: peak right hip 1650 ft·lbf (tests/test_orthosis_farrell.py)
    assert res[0]["joints"]["right_hip"]["peak_torque_N_m"] / 1.3558179483314 == pytest.approx(1650, abs=1)
    assert res[1]["field"] == "cases.1.cadence_cycles_per_min"
    c = client.post("/v1/orthosis/torque-specifications", json=body, headers={"accept": "text/csv"})
    table = [line for line in c.text.splitlines() if not line.startswith("#")]     # quality/warnings come first
    assert c.text.startswith("# ") and "right_hip_torque_N_m" in table[0] and len(table) == 101


def test_models_and_presets(client):
    assert client.get("/v1/presets").json()["walking"]["presets"]["natural"]["cadence_steps_per_min"] == 105.0
    d = client.get("/v1/models/biped7").json()
    assert d["joints"][0] == "right_contact" and d["total_mass_kg"] == pytest.approx(80.0)


@pytest.mark.slow                                           # its own app and compute process: 1.3-3 s measured
def test_auth_request_id_metrics():
    with TestClient(create_app(Settings(api_key="s3cret"))) as c:
        assert c.get("/healthz").status_code == 200                        # health stays open for probes
        r = c.post("/v1/stance/simulations", json={})
        assert r.status_code == 401 and r.json()["field"] == "X-API-Key" and "s3cret" not in r.text
        r = c.post("/v1/stance/simulations", json={"model": "ip", "samples": 3}, headers={"X-API-Key": "s3cret",
                                                                                           "X-Request-Id": "abc123"})
        assert r.status_code == 200 and r.headers["x-request-id"] == "abc123"
        assert c.get("/metrics").status_code == 401                        # metrics behind the key too (issue 16)
        m = c.get("/metrics", headers={"X-API-Key": "s3cret"}).text
        assert 'gaitdyn_requests_total{method="POST",route="/v1/stance/simulations",status="200"}' in m


def test_no_nan_or_infinity_token_in_any_response(client):
    for r in (client.post("/v1/orthosis/torque-specifications", json={"double_support": "min_torque"}),
              client.post("/v1/stance/simulations", json={"model": "ip"}), client.get("/v1/models/hat")):
        assert r.status_code == 200
        json.loads(r.text, parse_constant=lambda c: (_ for _ in ()).throw(AssertionError(c)))
        assert all(math.isfinite(x) for x in r.json().get("curves", {}).get("grf_y_N", [0.0]))


def test_svg_figures(client):
    r = client.post("/v1/stance/simulations?format=svg", json={"model": "hat"})
    assert r.status_code == 200 and r.headers["content-type"].startswith("image/svg+xml")
    import xml.etree.ElementTree as ET
    root = ET.fromstring(r.text)
    ns = "{http://www.w3.org/2000/svg}"
    assert len(root.findall(f".//{ns}polyline")) == 9          # 4 + 4 GRF lines and the hip moment
    assert len(root.findall(f".//{ns}polygon")) == 0           # an adult: no band (children's only for children)
    assert "No adult normative band" in r.text
    r = client.post("/v1/stance/simulations?format=svg", json={"model": "hat", "subject": {"height_m": 1.3,
                                                                                             "mass_kg": 30}})
    assert len(ET.fromstring(r.text).findall(f".//{ns}polygon")) == 3      # a child: Schwartz's three bands
    assert "children, Schwartz 2008" in r.text
    r = client.post("/v1/orthosis/torque-specifications?format=svg", json={})
    assert r.status_code == 200 and "Hip torque (flexion +)" in r.text and "Ankle torque" in r.text
    r = client.post("/v1/grf/decompositions?format=svg",
                    json={"model": "ip", "trajectory": {"time_s": [0, 0.1, 0.2, 0.3], "q_rad": [[0.3], [0.2], [0.1], [0]]}})
    assert r.status_code == 200 and ET.fromstring(r.text).tag == f"{ns}svg"


def test_access_log_has_ids_and_no_bodies(client):
    import logging

    records = []

    class Grab(logging.Handler):
        def emit(self, record):
            records.append(record.getMessage())
    h = Grab()
    logging.getLogger("gaitdyn.access").addHandler(h)
    try:
        client.post("/v1/stance/simulations", json={"model": "ip", "samples": 3,
                                                    "subject": {"added_masses": [{"segment": "leg", "mass_kg": 1.234567,
                                                                                  "position_from_proximal_m": 0.1,
                                                                                  "label": "SECRET-PATIENT-42"}]}})
    finally:
        logging.getLogger("gaitdyn.access").removeHandler(h)
    line = json.loads(records[-1])
    assert line["path"] == "/v1/stance/simulations" and line["status"] == 200 and len(line["request_id"]) == 32
    assert not any("SECRET-PATIENT-42" in r or "1.234567" in r for r in records)
