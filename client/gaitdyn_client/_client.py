"""``Client``: one method per operation, typed results, retries with backoff (see ``_retry``).

:class:`~gaitdyn_client.AsyncClient` (``_async_client``) is its twin: the same resources and methods with the same
signatures and documentation, awaitable. Everything but sending and sleeping is shared (``_base``, ``_batch``,
``_retry``), so the two cannot drift apart; a test compares their signatures.
"""

from __future__ import annotations

import itertools
import time
from typing import TYPE_CHECKING, Any

import httpx

from . import _batch
from ._base import (
    GRF_DECOMPOSE,
    MODELS_GET,
    MODELS_LIST,
    NOT_GIVEN,
    ORTHOSIS_SPECIFY,
    ORTHOSIS_SPECIFY_SVG,
    PRESETS,
    STANCE_SIMULATE,
    STANCE_SIMULATE_SVG,
    TRIALS_ID,
    TRIALS_ID_CSV,
    TRIALS_ID_STO,
    Operation,
    Options,
    body,
    finish,
    query,
    trial_body,
)
from ._constants import SERVER_BATCH_LIMIT
from ._exceptions import APIStatusError
from .vocabulary import DoubleSupportRule, OrthosisMethod, StanceModel, SubjectPreset

if TYPE_CHECKING:
    from .params import (
        EventsLike,
        FileLike,
        GaitLike,
        IntegratorLike,
        KinematicsLike,
        MotorLike,
        SubjectLike,
        TrialOptionsLike,
    )
    from .types import (
        GRFDecomposition,
        ModelDetail,
        ModelSummary,
        Problem,
        StanceSimulation,
        TorqueSpecification,
        TrialInverseDynamics,
    )

__all__ = ["Client", "NOT_GIVEN"]


class Client:
    """Synchronous client. Keyword-only options; ``http_client`` injects an ``httpx.Client`` (e.g. FastAPI's
    ``TestClient``), which keeps its own timeout unless ``timeout`` is given.

    >>> with Client(base_url="http://127.0.0.1:8000") as c:           # doctest: +SKIP
    ...     r = c.stance.simulate(model="hat", subject={"height_m": 1.8, "mass_kg": 80}, gait={"preset": "natural"})
    """

    def __init__(self, *, base_url: str | None = None, api_key: str | None = None,
                 timeout: float | httpx.Timeout | None = None, max_retries: int | None = None,
                 http_client: httpx.Client | None = None):
        o = Options.make(base_url, api_key, timeout, max_retries)
        self._setup(http_client or httpx.Client(timeout=o.pool_timeout), http_client is None, o)

    def _setup(self, http: httpx.Client, owns: bool, options: Options) -> None:
        self._http, self._owns, self._o = http, owns, options
        self._sleep = time.sleep
        self.stance = Stance(self)
        self.grf = GRF(self)
        self.orthosis = Orthosis(self)
        self.models = Models(self)
        self.trials = Trials(self)

    def with_options(self, *, base_url: str | None = NOT_GIVEN, api_key: str | None = NOT_GIVEN,
                     timeout: float | httpx.Timeout | None = NOT_GIVEN, max_retries: int = NOT_GIVEN) -> Client:
        """A client with some options changed, sharing this client's connection pool (closing it leaves the pool
        open)."""
        c = object.__new__(type(self))
        c._setup(self._http, False, self._o.replace(base_url, api_key, timeout, max_retries))
        return c

    def presets(self) -> dict:
        """Walking presets and the default angle histories, with their provenance."""
        return self._send(PRESETS)

    def close(self) -> None:
        if self._owns:
            self._http.close()

    def __enter__(self) -> Client:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _send(self, op: Operation, *, json: Any = None, params: dict | None = None, form: dict | None = None,
              **path: str) -> Any:
        request = self._o.request(op, json=json, params=params, form=form, **path)
        for attempt in itertools.count():
            try:
                outcome: httpx.Response | httpx.TransportError = self._http.request(**request)
            except httpx.TransportError as exc:
                outcome = exc
            delay = self._o.retry.delay(attempt, outcome)
            if delay is None:
                return finish(op, outcome, self._o.base_url)
            self._sleep(delay)

    def _batch(self, op: Operation, cases: list, chunk_size: int, progress: bool) -> list:
        """Chunks one after another, results in order (AsyncClient sends them concurrently)."""
        parts = _batch.chunks(cases, chunk_size)
        bar = _batch.progress(len(cases), progress)
        out: list = []
        try:
            for offset, payload in parts:
                n = len(payload["cases"])
                try:
                    data = self._send(op.as_batch(), json=payload)
                except APIStatusError as exc:
                    _batch.relocate_error(exc, offset, n)
                    raise
                out += _batch.read_results(op.result, data, offset)
                bar.update(n)
        finally:
            bar.close()
        return out


class _Resource:
    def __init__(self, client):
        self._c = client


class Stance(_Resource):
    def simulate(self, *, model: StanceModel = "hat", subject: SubjectLike = NOT_GIVEN,
                 gait: GaitLike = NOT_GIVEN, integrator: IntegratorLike = NOT_GIVEN, samples: int = NOT_GIVEN,
                 compare_to_normative: bool = NOT_GIVEN, normative: dict = NOT_GIVEN,
                 extra_body: dict | None = None) -> StanceSimulation:
        """One stance step of the ``ip`` or ``hat`` model (McGrath et al. 2015).

        ``subject``: height_m [m], mass_kg [kg] (default 1.80 m, 80 kg) or a preset with overrides; ``gait``:
        ``{"preset": "slow"|"natural"|"fast"}`` or cadence_steps_per_min [steps/min] + step_length_m [m];
        ``integrator``: ``{"method": "taylor2"|"rk4"|"dop853"|"energy", "dt_s": ...}``; ``samples`` over the step
        (5–55 % of the gait cycle); ``compare_to_normative``: RMS differences against normative data;
        ``normative``: a band of your own for :meth:`simulate_svg` (``source``, ``gait_cycle_percent`` and any of
        ``grf_vertical_percent_bw``, ``grf_fore_aft_percent_bw``, ``hip_moment_N_m_per_kg`` as ``{"mean", "sd"}``).
        ``extra_body``: fields a newer server accepts that this client does not name."""
        return self._c._send(STANCE_SIMULATE, json=body(
            extra_body, model=model, subject=subject, gait=gait, integrator=integrator, samples=samples,
            compare_to_normative=compare_to_normative, normative=normative))

    def simulate_svg(self, *, model: StanceModel = "hat", subject: SubjectLike = NOT_GIVEN,
                     gait: GaitLike = NOT_GIVEN, integrator: IntegratorLike = NOT_GIVEN, samples: int = NOT_GIVEN,
                     compare_to_normative: bool = NOT_GIVEN, normative: dict = NOT_GIVEN, width: int = NOT_GIVEN,
                     extra_body: dict | None = None) -> str:
        """The figure of :meth:`simulate` (same arguments) as SVG text: GRF and its parts, hip moment; your
        ``normative`` band where given, else Schwartz 2008's children's bands for subjects under 1.5 m (no adult band
        could be shipped); ``width``: the width [px] the
        figure is laid out for (320–2000, default 860)."""
        return self._c._send(STANCE_SIMULATE_SVG, params=query(width=width), json=body(
            extra_body, model=model, subject=subject, gait=gait, integrator=integrator, samples=samples,
            compare_to_normative=compare_to_normative, normative=normative))

    def simulate_batch(self, cases: list[dict], *, chunk_size: int = SERVER_BATCH_LIMIT,
                       progress: bool = False) -> list[StanceSimulation | Problem]:
        """Many :meth:`simulate` requests (dicts), split into batches of ``chunk_size``; results in order, a
        failing case as a :class:`~gaitdyn_client.Problem` in its place whose ``field`` counts from the start of
        ``cases`` (``cases.30.gait.step_length_m``). ``progress``: a bar on stderr."""
        return self._c._batch(STANCE_SIMULATE, cases, chunk_size, progress)


class GRF(_Resource):
    def decompose(self, *, trajectory: dict, model: str | dict = "hat", subject: SubjectLike = NOT_GIVEN,
                  extra_body: dict | None = None) -> GRFDecomposition:
        """Split the GRF of a trajectory into gravity, velocity and each joint's part, summing to the total.

        ``trajectory``: ``time_s`` [s], ``q_rad`` (one row per sample in the model's joint order, see
        ``models.get``), optional ``v_rad_per_s``, ``a_rad_per_s2``, ``tau_N_m``; ``model``: "ip", "hat",
        "biped7" or ``{"urdf": "<robot …>"}`` (a planar model rooted at its stance contact)."""
        return self._c._send(GRF_DECOMPOSE, json=body(extra_body, model=model, subject=subject,
                                                      trajectory=trajectory))

    def decompose_batch(self, cases: list[dict], *, chunk_size: int = SERVER_BATCH_LIMIT,
                        progress: bool = False) -> list[GRFDecomposition | Problem]:
        """Many :meth:`decompose` requests (dicts), split into batches of ``chunk_size``; results in order, a
        failing case as a :class:`~gaitdyn_client.Problem` in its place whose ``field`` counts from the start of
        ``cases``. ``progress``: a bar on stderr."""
        return self._c._batch(GRF_DECOMPOSE, cases, chunk_size, progress)


class Orthosis(_Resource):
    def specify_torque(self, *, subject: SubjectLike = NOT_GIVEN, kinematics: KinematicsLike = NOT_GIVEN,
                       cadence_cycles_per_min: float = NOT_GIVEN, trunk_tilt_deg: float = NOT_GIVEN,
                       method: OrthosisMethod = NOT_GIVEN,
                       double_support: DoubleSupportRule = NOT_GIVEN,
                       double_support_percent: float = NOT_GIVEN, friction_coefficient: float = NOT_GIVEN,
                       measured_grf: dict = NOT_GIVEN, ground_slope_deg: float = NOT_GIVEN,
                       filter_cutoff_hz: float | None = NOT_GIVEN, samples: int = NOT_GIVEN,
                       motor: MotorLike = NOT_GIVEN, springs: bool = NOT_GIVEN, sensitivity: bool = NOT_GIVEN,
                       farrell: dict = NOT_GIVEN, friction_in_farrell_split: bool = NOT_GIVEN,
                       events: EventsLike = NOT_GIVEN, kinematics_csv: str = NOT_GIVEN,
                       normative: dict = NOT_GIVEN, extra_body: dict | None = None) -> TorqueSpecification:
        """Servomotor specification for each hip and knee over one gait cycle (Farrell's 7-member biped).

        Per joint: torque [N·m] (flexion +), angular velocity [rad/s], power [W]; peak and RMS torque, peak speed
        and power, positive and negative work per stride [J], energy per step [J]. Defaults: Winter's Appendix A
        stride on the reference subject, ``method="dynamic"`` (whole-body inverse dynamics; ``"farrell"``
        reproduces the paper). ``kinematics``: hip_flexion_deg, knee_flexion_deg [deg] over one cycle from right
        heel contact, optional ankle, left-side and trunk angles and ``time_s``; ``cadence_cycles_per_min``
        (1 cycle = 2 steps) is needed when there is no ``time_s``; ``trunk_tilt_deg`` constant, backward lean +;
        ``filter_cutoff_hz=None`` switches the 6 Hz low-pass off; ``motor``: gear_ratio, efficiency and limits,
        to report the motor side; ``springs``: the best parallel spring; ``sensitivity``: peaks at cadence and
        segment masses ±10 %; ``kinematics.hip_x_m``/``hip_y_m``: the measured hip path [m]; ``events``: each
        side's foot off / strike [% of the cycle] (default symmetric, ``double_support_percent`` after each
        strike); ``kinematics_csv``: instead of ``kinematics``, an angles CSV file's text as is (the server reads
        spreadsheet exports and names the line and column of a bad cell); ``normative``: a band to draw on the
        figure (:meth:`specify_torque_svg`). Omitted arguments take the server's defaults."""
        return self._c._send(ORTHOSIS_SPECIFY, json=body(
            extra_body, subject=subject, kinematics=kinematics, cadence_cycles_per_min=cadence_cycles_per_min,
            trunk_tilt_deg=trunk_tilt_deg, method=method, double_support=double_support,
            double_support_percent=double_support_percent, friction_coefficient=friction_coefficient,
            measured_grf=measured_grf, ground_slope_deg=ground_slope_deg, filter_cutoff_hz=filter_cutoff_hz,
            samples=samples, motor=motor, springs=springs, sensitivity=sensitivity, farrell=farrell,
            friction_in_farrell_split=friction_in_farrell_split, events=events, kinematics_csv=kinematics_csv,
            normative=normative))

    def specify_torque_svg(self, *, subject: SubjectLike = NOT_GIVEN, kinematics: KinematicsLike = NOT_GIVEN,
                           cadence_cycles_per_min: float = NOT_GIVEN, trunk_tilt_deg: float = NOT_GIVEN,
                           method: OrthosisMethod = NOT_GIVEN,
                           double_support: DoubleSupportRule = NOT_GIVEN,
                           double_support_percent: float = NOT_GIVEN, friction_coefficient: float = NOT_GIVEN,
                           measured_grf: dict = NOT_GIVEN, ground_slope_deg: float = NOT_GIVEN,
                           filter_cutoff_hz: float | None = NOT_GIVEN, samples: int = NOT_GIVEN,
                           motor: MotorLike = NOT_GIVEN, springs: bool = NOT_GIVEN, sensitivity: bool = NOT_GIVEN,
                           farrell: dict = NOT_GIVEN, friction_in_farrell_split: bool = NOT_GIVEN,
                           events: EventsLike = NOT_GIVEN, kinematics_csv: str = NOT_GIVEN,
                           normative: dict = NOT_GIVEN, width: int = NOT_GIVEN,
                           extra_body: dict | None = None) -> str:
        """The figure of :meth:`specify_torque` (same arguments) as SVG text: the six joints' torques and the
        powers over the cycle with foot contacts, double support and events; the posted ``normative`` band (else
        Schwartz 2008's children's hip band for subjects under 1.5 m, else a note that no adult band exists);
        ``width``: the width [px] the figure is laid out for (320–2000, default 860)."""
        return self._c._send(ORTHOSIS_SPECIFY_SVG, params=query(width=width), json=body(
            extra_body, subject=subject, kinematics=kinematics, cadence_cycles_per_min=cadence_cycles_per_min,
            trunk_tilt_deg=trunk_tilt_deg, method=method, double_support=double_support,
            double_support_percent=double_support_percent, friction_coefficient=friction_coefficient,
            measured_grf=measured_grf, ground_slope_deg=ground_slope_deg, filter_cutoff_hz=filter_cutoff_hz,
            samples=samples, motor=motor, springs=springs, sensitivity=sensitivity, farrell=farrell,
            friction_in_farrell_split=friction_in_farrell_split, events=events, kinematics_csv=kinematics_csv,
            normative=normative))

    def specify_torque_batch(self, cases: list[dict], *, chunk_size: int = SERVER_BATCH_LIMIT,
                             progress: bool = False) -> list[TorqueSpecification | Problem]:
        """Many :meth:`specify_torque` requests (dicts), split into batches of ``chunk_size`` (``Client``: one
        after another; ``AsyncClient``: concurrently, bounded by ``max_concurrency``); results in order, a
        failing case as a :class:`~gaitdyn_client.Problem` in its place whose ``field`` counts from the start of
        ``cases`` (``cases.30.cadence_cycles_per_min``). A batch refused as a whole raises, naming its cases.
        ``progress``: a bar (tqdm, with the ``[progress]`` extra) or a counter on stderr."""
        return self._c._batch(ORTHOSIS_SPECIFY, cases, chunk_size, progress)


class Models(_Resource):
    def list(self) -> list[ModelSummary]:
        """The models the service offers: name, description, segments and joints."""
        return self._c._send(MODELS_LIST)

    def get(self, model: str, *, preset: SubjectPreset | None = None, height_m: float | None = None,
            mass_kg: float | None = None) -> ModelDetail:
        """One model for a subject: segment parameters, joint order, clinical angles and its URDF."""
        return self._c._send(MODELS_GET, params=query(preset=preset, height_m=height_m, mass_kg=mass_kg),
                             model=model)


class Trials(_Resource):
    def inverse_dynamics(self, *, c3d: FileLike = NOT_GIVEN, visual3d: FileLike = NOT_GIVEN,
                         model: FileLike = NOT_GIVEN, coordinates: FileLike = NOT_GIVEN,
                         grf: FileLike = NOT_GIVEN, external_loads: FileLike = NOT_GIVEN, trial: dict = NOT_GIVEN,
                         subject: SubjectLike = NOT_GIVEN, options: TrialOptionsLike = NOT_GIVEN
                         ) -> TrialInverseDynamics:
        """Whole-trial sagittal inverse dynamics of a gait-lab trial: joint moments per frame, events, strides and
        mean ± SD curves per joint.

        One of: ``c3d`` (a Vicon/Qualisys C3D: PiG/CGM outputs, force plates, events); or ``visual3d`` (a Visual3D
        ASCII export, tab-separated with 1-5 header rows: joint centres ``RHJC``… or the segments'
        ``ProxEndPos``/``DistEndPos``, the plates' ``FORCE`` [N], ``COFP`` [m] and ``FREEMOMENT`` [N·m], optional
        ``EVENT_LABEL`` times [s]; it has no body mass, so ``subject={"mass_kg": ...}`` is required, and with
        ``ITEM`` frame numbers as its first column ``options.frame_rate_hz`` [Hz] too); or the OpenSim files
        ``model`` (.osim), ``coordinates`` (IK .mot/.sto), ``grf`` (.mot/.sto) and ``external_loads`` (.xml); or
        ``trial`` (the JSON arrays form: ``time_s``, ``joint_centres`` per side, ``grf`` per foot, ``events``).
        A file is a path, its bytes or a binary file object. ``subject``: e.g. ``{"mass_kg": 47.5}`` [kg]
        (overrides the file's body mass; required with ``trial`` and ``visual3d``); ``options``:
        ``filter_cutoff_hz`` [Hz] (default 6; 0 or None = no filter), ``grf_filter`` ("matched"|"none"),
        ``frame_rate_hz`` [Hz] (a Visual3D export numbered by frame). Moments are the generalised force of
        flexion / dorsiflexion [N·m] and per kg [N·m/kg]; ``time_s`` is the file's own time base [s]."""
        return self._c._send(TRIALS_ID, **trial_body(c3d, visual3d, model, coordinates, grf, external_loads,
                                                     trial, subject, options))

    def inverse_dynamics_sto(self, *, c3d: FileLike = NOT_GIVEN, visual3d: FileLike = NOT_GIVEN,
                             model: FileLike = NOT_GIVEN, coordinates: FileLike = NOT_GIVEN,
                             grf: FileLike = NOT_GIVEN, external_loads: FileLike = NOT_GIVEN, trial: dict = NOT_GIVEN,
                             subject: SubjectLike = NOT_GIVEN, options: TrialOptionsLike = NOT_GIVEN) -> str:
        """The moments of :meth:`inverse_dynamics` (same arguments) as the service's OpenSim Storage (.sto) text,
        which opens in OpenSim: an OpenSim trial's generalised forces under OpenSim's column names, else
        ``<joint>_moment`` columns [N·m]; ``nan`` where unknown. Write it with ``Path(...).write_text(text)``."""
        return self._c._send(TRIALS_ID_STO, **trial_body(c3d, visual3d, model, coordinates, grf, external_loads,
                                                         trial, subject, options))

    def inverse_dynamics_csv(self, *, c3d: FileLike = NOT_GIVEN, visual3d: FileLike = NOT_GIVEN,
                             model: FileLike = NOT_GIVEN, coordinates: FileLike = NOT_GIVEN,
                             grf: FileLike = NOT_GIVEN, external_loads: FileLike = NOT_GIVEN, trial: dict = NOT_GIVEN,
                             subject: SubjectLike = NOT_GIVEN, options: TrialOptionsLike = NOT_GIVEN) -> str:
        """The per-frame result of :meth:`inverse_dynamics` (same arguments) as the service's CSV text: ``time_s``,
        ``<joint>_moment_N_m``, ``<joint>_moment_N_m_per_kg`` (empty where unknown), then an OpenSim trial's
        generalised forces: the columns of ``TrialInverseDynamics.to_pandas()``."""
        return self._c._send(TRIALS_ID_CSV, **trial_body(c3d, visual3d, model, coordinates, grf, external_loads,
                                                         trial, subject, options))
