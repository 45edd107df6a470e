"""``POST /v1/stance/simulations``: one stance step of the IP or HAT model, or a batch of them."""

from __future__ import annotations

from dataclasses import asdict

import numpy as np
from fastapi import APIRouter, Request

from ... import __version__
from ...stance import simulate_step
from ...stance.compare import compare_to_normative
from ..batch import csv_response, run_batch, wants_csv
from ..common import to_subject
from ..problems import Problem
from .schemas import ResolvedInputs, StanceChecks, StanceCurves, StanceSimulation, StanceSimulationRequest, StanceSummary
from ..limits import BatchOf

router = APIRouter(prefix="/v1/stance", tags=["stance"], responses={422: {"model": Problem}, 413: {"model": Problem}})

StanceBatch = BatchOf(StanceSimulationRequest, "StanceSimulationBatch")


def _l(a) -> list:
    return np.asarray(a, float).tolist()


def simulate(req: StanceSimulationRequest) -> StanceSimulation:
    subject = to_subject(req.subject)
    gait = ({"preset": req.gait.preset} if req.gait.preset else
            {"cadence_steps_per_min": req.gait.cadence_steps_per_min, "step_length_m": req.gait.step_length_m})
    r = simulate_step(req.model, subject, gait, integrator=req.integrator.method, dt_s=req.integrator.dt_s,
                      samples=req.samples)
    bw = r.body_weight_N
    curves = StanceCurves(
        time_s=_l(r.t), step_percent=_l(r.step_percent), gait_cycle_percent=_l(r.gait_cycle_percent),
        theta_rad=_l(r.theta), theta_dot_rad_per_s=_l(r.theta_dot), theta_ddot_rad_per_s2=_l(r.theta_ddot),
        hip_position_x_m=_l(r.hip_position_xy[:, 0]), hip_position_y_m=_l(r.hip_position_xy[:, 1]),
        hip_velocity_x_m_per_s=_l(r.hip_velocity_xy[:, 0]), hip_velocity_y_m_per_s=_l(r.hip_velocity_xy[:, 1]),
        com_position_x_m=_l(r.com_position_xy[:, 0]), com_position_y_m=_l(r.com_position_xy[:, 1]),
        com_velocity_x_m_per_s=_l(r.com_velocity_xy[:, 0]), com_velocity_y_m_per_s=_l(r.com_velocity_xy[:, 1]),
        grf_x_N=_l(r.grf_xy[:, 0]), grf_y_N=_l(r.grf_xy[:, 1]), grf_x_bw=_l(r.grf_xy[:, 0] / bw),
        grf_y_bw=_l(r.grf_xy[:, 1] / bw),
        grf_gravitational_x_N=_l(r.grf_gravitational_xy[:, 0]), grf_gravitational_y_N=_l(r.grf_gravitational_xy[:, 1]),
        grf_centripetal_x_N=_l(r.grf_centripetal_xy[:, 0]), grf_centripetal_y_N=_l(r.grf_centripetal_xy[:, 1]),
        grf_muscular_x_N=_l(r.grf_muscular_xy[:, 0]), grf_muscular_y_N=_l(r.grf_muscular_xy[:, 1]),
        hip_moment_N_m=_l(r.hip_moment), hip_moment_N_m_per_kg=_l(r.hip_moment_per_kg))
    normative = None
    if req.compare_to_normative:
        n = compare_to_normative(r)
        normative = {"speed_group": n.speed_group, "population": n.population, "rows": n.rows}
    resolved = ResolvedInputs(
        model=req.model,
        subject={"preset": subject.preset, "height_m": subject.height_m, "mass_kg": subject.mass_kg,
                 "segments": {k: asdict(v) for k, v in subject.segments}, "added_masses": [asdict(a) for a in
                                                                                         subject.added_masses]},
        gait={"cadence_steps_per_min": r.gait.cadence_steps_per_min, "step_length_m": r.gait.step_length_m,
              "preset": r.gait.preset, "source": r.gait.source},
        integrator={"method": r.integrator, "dt_s": r.dt_s}, samples=req.samples, software_version=__version__)
    return StanceSimulation(success=r.success, message=r.message, summary=StanceSummary(**asdict(r.summary)),
                            curves=curves, checks=StanceChecks(**asdict(r.checks)), normative_comparison=normative,
                            inputs=resolved)


def _batch(cases: list) -> dict:
    """A whole batch is one budgeted task (module level: it must pickle to the compute process)."""
    return run_batch(cases, simulate, StanceBatch)


@router.post("/simulations", operation_id="stance-simulate", summary="Simulate one stance step (IP or HAT)",
             response_model=StanceSimulation | StanceBatch.response,
             responses={200: {"content": {"text/csv": {}}, "description": "the result (JSON or, with Accept: "
                                                                          "text/csv, one tidy CSV of the curves)"}})
def simulate_endpoint(body: StanceBatch.body, request: Request):
    if isinstance(body, StanceBatch.request):
        return request.app.state.compute.run(_batch, body.cases)
    out = request.app.state.compute.run(simulate, body)
    if wants_csv(request):
        return csv_response(out.curves.model_dump(), "stance_simulation.csv")
    return out
