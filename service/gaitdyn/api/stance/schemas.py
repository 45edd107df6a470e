"""Schemas of ``POST /v1/stance/simulations`` (McGrath et al. 2015 IP/HAT stance step)."""

from __future__ import annotations

from typing import Annotated

from pydantic import ConfigDict, Field, model_validator

from ...stance.integrators import ADAPTIVE_METHODS, DEFAULT_DT_S, DEFAULT_METHOD, DT_RANGE_S, IntegratorMethod
from ...stance.presets import CADENCE_RANGE, DEFAULT_PRESET, STEP_LENGTH_RANGE, GaitPreset
from ...stance.simulate import DEFAULT_SAMPLES, DEFAULT_STANCE_MODEL, SERVICE_SAMPLES_RANGE, StanceModelName
from ..common import Finite, RequestModel, ResponseModel, SubjectIn
from ..limits import BatchOf

MAX_STANCE_SAMPLES = SERVICE_SAMPLES_RANGE[1]


class GaitPresetIn(RequestModel):
    """A walking preset: slow/natural/fast are assumed values for the 1.80 m reference subject (see
    GET /v1/presets), Froude-scaled to the subject's height."""

    preset: GaitPreset = Field(description="slow, natural or fast (cadence 87/105/123 steps/min, steps "
                                           "0.68/0.75/0.81 m for 1.80 m; assumed values, see GET /v1/presets)")


class GaitExplicitIn(RequestModel):
    """An explicit cadence and step length."""

    cadence_steps_per_min: Finite(ge=CADENCE_RANGE[0], le=CADENCE_RANGE[1], description="[steps/min]")
    step_length_m: Finite(ge=STEP_LENGTH_RANGE[0], le=STEP_LENGTH_RANGE[1], description="[m]")


GaitIn = GaitPresetIn | GaitExplicitIn


class IntegratorIn(RequestModel):
    method: IntegratorMethod = Field(DEFAULT_METHOD, description="taylor2: the paper's 2nd-order Taylor expansion; "
                                                                 "rk4: fixed-step Runge-Kutta; dop853: adaptive "
                                                                 "(scipy's DOP853) with an event at θ = −θ0, the "
                                                                 "default; energy: no time integration, the arc's "
                                                                 "exact θ-domain solution (equal to dop853 to ~1e-9 "
                                                                 "relative, 2-3x faster)")
    dt_s: Finite(ge=DT_RANGE_S[0], le=DT_RANGE_S[1]) | None = Field(
        None, description=f"fixed step [s] for taylor2/rk4 (default {DEFAULT_DT_S['rk4']:g}); omit for dop853 "
                          "and energy")

    @model_validator(mode="after")
    def _dt(self):
        if self.method in ADAPTIVE_METHODS and self.dt_s is not None:
            raise ValueError(f"{self.method} chooses its own steps: omit dt_s")
        return self


MAX_NORMATIVE_SAMPLES = 1001


def _curve(lo: float, hi: float):
    return Annotated[list[Finite(ge=lo, le=hi)], Field(min_length=2, max_length=MAX_NORMATIVE_SAMPLES)]


class StanceBandCurveIn(RequestModel):
    """One quantity's band: mean and SD per sample of the band's ``gait_cycle_percent``, in the units its field
    names."""

    mean: _curve(-1000.0, 1000.0) = Field(description="mean per sample, in the quantity's units")
    sd: _curve(0.0, 1000.0) = Field(description="standard deviation per sample (≥ 0), in the quantity's units")


class StanceNormativeIn(RequestModel):
    """A normative band the caller brings (e.g. an adult set of their lab's): drawn as mean ± 1 SD on the
    ``?format=svg`` figure's panels; the numbers of the result do not use it. Without one, adults get no band
    (none could be shipped) and child-sized subjects Schwartz et al. 2008's children's bands."""

    source: str = Field(min_length=1, max_length=80, description="what the band is, shown in the legend (e.g. 'adults, "
                                                                  "comfortable speed, lab X 2024')")
    gait_cycle_percent: Annotated[list[Finite(ge=0.0, le=100.0)], Field(min_length=2, max_length=MAX_NORMATIVE_SAMPLES)] \
        = Field(description="sample grid, increasing, % of the gait cycle from heel strike (the step spans 5–55 %)")
    grf_vertical_percent_bw: StanceBandCurveIn | None = Field(None, description="vertical GRF [% body weight]")
    grf_fore_aft_percent_bw: StanceBandCurveIn | None = Field(None, description="fore-aft GRF, anterior + "
                                                                                "[% body weight]")
    hip_moment_N_m_per_kg: StanceBandCurveIn | None = Field(None, description="hip moment, flexion + (the papers' M; "
                                                                              "an internal extensor moment is "
                                                                              "negative) [N·m/kg]")

    @model_validator(mode="after")
    def _shape(self):
        x = self.gait_cycle_percent
        if any(b <= a for a, b in zip(x, x[1:], strict=False)):
            raise ValueError("gait_cycle_percent must increase strictly")
        given = [q for q in STANCE_BAND_QUANTITIES if getattr(self, q) is not None]
        if not given:
            raise ValueError(f"give at least one of {', '.join(STANCE_BAND_QUANTITIES)}")
        for q in given:
            for name in ("mean", "sd"):
                if len(getattr(getattr(self, q), name)) != len(x):
                    raise ValueError(f"{q}.{name} must have {len(x)} samples like gait_cycle_percent, got "
                                     f"{len(getattr(getattr(self, q), name))}")
        return self


#: the figure panels a posted stance band can go on
STANCE_BAND_QUANTITIES = ("grf_fore_aft_percent_bw", "grf_vertical_percent_bw", "hip_moment_N_m_per_kg")


class StanceSimulationRequest(RequestModel):
    model_config = ConfigDict(extra="forbid", json_schema_extra={"examples": [
        {"model": "hat", "subject": {"height_m": 1.8, "mass_kg": 80}, "gait": {"preset": "natural"}},
        {"model": "ip", "gait": {"cadence_steps_per_min": 100, "step_length_m": 0.7},
         "integrator": {"method": "taylor2", "dt_s": 0.001}, "samples": 51}]})
    model: StanceModelName = Field(DEFAULT_STANCE_MODEL, description="ip: leg + point mass at the hip; hat: leg + HAT")
    subject: SubjectIn = Field(default_factory=SubjectIn, description="who walks (default: the 1.80 m, 80 kg "
                                                                      "reference subject)")
    gait: GaitIn = Field(default_factory=lambda: GaitPresetIn(preset=DEFAULT_PRESET),
                         description="a walking preset or an explicit cadence and step length (default natural)")
    integrator: IntegratorIn = Field(default_factory=IntegratorIn, description="how the step is integrated "
                                                                               "(default dop853)")
    samples: int = Field(DEFAULT_SAMPLES, ge=SERVICE_SAMPLES_RANGE[0], le=MAX_STANCE_SAMPLES, strict=True,
                         description="points resampled uniformly in time over the step, both ends included")
    compare_to_normative: bool = Field(False, description="add Table 1(b/c)-style comparison with Schwartz 2008 "
                                                          "(children) in SD units")
    normative: StanceNormativeIn | None = Field(None, description="a normative band to draw on the ?format=svg "
                                                                  "figure (mean ± 1 SD per panel); not used by the "
                                                                  "numbers")


class StanceSummary(ResponseModel):
    initial_angle_rad: float = Field(description="θ0 from 2 l sin θ0 = step length [rad]")
    initial_angular_velocity_rad_per_s: float = Field(description="θ̇0 from the shooting [rad/s] (negative: forward)")
    final_angular_velocity_rad_per_s: float = Field(description="θ̇ at the end of the arc (θ = −θ0) [rad/s]")
    step_time_s: float = Field(description="duration of the stance arc, θ0 to −θ0 (60 / cadence) [s]")
    step_length_m: float = Field(description="step length used, 2 l sin θ0 [m]")
    cadence_steps_per_min: float = Field(description="cadence used [steps/min]")
    walking_speed_m_per_s: float = Field(description="step length / step time [m/s]")
    mean_vertical_grf_bw: float = Field(description="time mean of the vertical GRF over the step [body weights]")
    peak_vertical_grf_bw: float = Field(description="largest vertical GRF over the step [body weights]")
    min_vertical_grf_bw: float = Field(description="smallest vertical GRF over the step (mid-stance for the IP) "
                                                   "[body weights]")
    peak_hip_moment_N_m: float = Field(description="max |M| [N·m] (0 for the IP)")
    aba_calls: int = Field(description="forward-dynamics (Pinocchio ABA) evaluations: the shooting's (counted even "
                                       "when its result was reused) plus the outputs'")
    integrations: int = Field(description="arc integrations the shooting for θ̇0 needed (0 when reused, and for "
                                          "the energy method, which integrates nothing in time)")


class StanceCurves(ResponseModel):
    time_s: list[float] = Field(description="time from the start of the step (θ = θ0) [s]")
    step_percent: list[float] = Field(description="0–100 % of the step")
    gait_cycle_percent: list[float] = Field(description="5 % to 55 % of the gait cycle")
    theta_rad: list[float] = Field(description="leg angle from vertical, counter-clockwise + [rad]")
    theta_dot_rad_per_s: list[float] = Field(description="leg angular velocity, counter-clockwise + (negative: "
                                                         "forward) [rad/s]")
    theta_ddot_rad_per_s2: list[float] = Field(description="leg angular acceleration, counter-clockwise + [rad/s²]")
    hip_position_x_m: list[float] = Field(description="hip forward of the ground pivot [m]")
    hip_position_y_m: list[float] = Field(description="hip height above the ground pivot [m]")
    hip_velocity_x_m_per_s: list[float] = Field(description="hip velocity, forward + [m/s]")
    hip_velocity_y_m_per_s: list[float] = Field(description="hip velocity, up + [m/s]")
    com_position_x_m: list[float] = Field(description="whole-body COM forward of the ground pivot [m]")
    com_position_y_m: list[float] = Field(description="whole-body COM height above the ground pivot [m]")
    com_velocity_x_m_per_s: list[float] = Field(description="whole-body COM velocity, forward + [m/s]")
    com_velocity_y_m_per_s: list[float] = Field(description="whole-body COM velocity, up + [m/s]")
    grf_x_N: list[float] = Field(description="fore-aft GRF on the foot, forward + [N]")
    grf_y_N: list[float] = Field(description="vertical GRF on the foot, up + [N]")
    grf_x_bw: list[float] = Field(description="fore-aft GRF [body weights] (1 = body weight), forward +")
    grf_y_bw: list[float] = Field(description="vertical GRF [body weights], up +")
    grf_gravitational_x_N: list[float] = Field(description="gravity's part of the fore-aft GRF (McGrath Eq 16/19) [N]")
    grf_gravitational_y_N: list[float] = Field(description="gravity's part of the vertical GRF [N]")
    grf_centripetal_x_N: list[float] = Field(description="the centripetal (velocity) part of the fore-aft GRF [N]")
    grf_centripetal_y_N: list[float] = Field(description="the centripetal part of the vertical GRF [N]")
    grf_muscular_x_N: list[float] = Field(description="hip moment's part (zeros for the IP)")
    grf_muscular_y_N: list[float] = Field(description="hip moment's part of the vertical GRF (zeros for the IP) [N]")
    hip_moment_N_m: list[float] = Field(description="McGrath's M, flexion positive: extensor at the start")
    hip_moment_N_m_per_kg: list[float] = Field(description="M per kg of body mass, flexion + [N·m/kg]")


class StanceChecks(ResponseModel):
    rnea_pivot_torque_N_m: float = Field(description="max |pivot torque| from RNEA of the simulated motion (≈ 0)")
    rnea_hip_moment_residual_N_m: float = Field(description="max |RNEA hip torque + M| over the step (≈ 0; 0 for the "
                                                            "IP) [N·m]")
    grf_split_residual_N: float = Field(description="max |total GRF − sum of its parts| (≈ 0) [N]")
    grf_newton_vs_rnea_N: float = Field(description="max |GRF from m a_com − m g − GRF from the RNEA root wrench| "
                                                    "(≈ 0) [N]")
    energy_drift_relative: float | None = Field(description="IP only: max |E − E0| / E0")
    arc_end_error_rad: float = Field(description="|θ at the step time + θ0|: how far the arc missed −θ0 [rad]")
    step_time_error_s: float = Field(description="|arc duration − target step time| [s]")


class ResolvedInputs(ResponseModel):
    model: StanceModelName = Field(description="ip or hat")
    subject: dict = Field(description="the subject with its defaults filled in (preset, height_m, mass_kg, …)")
    gait: dict = Field(description="the gait used: preset (or null), cadence_steps_per_min, step_length_m, "
                                   "step_time_s")
    integrator: dict = Field(description="method and dt_s (null for dop853 and energy)")
    samples: int = Field(description="output samples over the step")
    software_version: str = Field(description="the gaitdyn version that computed this")


class StanceSimulation(ResponseModel):
    success: bool = Field(description="true when the arc reached −θ0 in the step time (as scipy's OdeResult)")
    message: str = Field(description="what happened, in words")
    summary: StanceSummary = Field(description="scalars of the step: initial conditions, timing, GRF, hip moment")
    curves: StanceCurves = Field(description="equal-length arrays, one value per output sample")
    checks: StanceChecks = Field(description="consistency checks of the simulated motion (max over samples)")
    normative_comparison: dict | None = Field(None, description="RMS (model − mean)/SD, whole step and quarters")
    inputs: ResolvedInputs = Field(description="the request with its defaults filled in, to reproduce the result")


StanceBatch = BatchOf(StanceSimulationRequest, "StanceSimulationBatch")
