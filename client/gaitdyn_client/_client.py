"""``Client`` and ``AsyncClient``: one method per operation, typed results, retries with backoff.

Compute endpoints are pure functions of their input (the service stores nothing), so retrying a POST after a
connection error, 408, 429 or 5xx is safe: the same request gives the same result.
"""

from __future__ import annotations

import asyncio
import time
from typing import Any

import httpx

from . import _base
from ._constants import DEFAULT_BASE_URL, DEFAULT_MAX_RETRIES, DEFAULT_TIMEOUT, SERVER_BATCH_LIMIT

from .params import as_payload
from .types import GRFDecomposition, ModelDetail, ModelSummary, Problem, StanceSimulation, TorqueSpecification

__all__ = ["Client", "AsyncClient", "NOT_GIVEN"]


class _NotGiven:
    """Marks an argument that was not given (``None`` is a value: e.g. ``filter_cutoff_hz=None`` = filter off)."""

    def __repr__(self) -> str:
        return "NOT_GIVEN"

    def __bool__(self) -> bool:
        return False


NOT_GIVEN: Any = _NotGiven()


def _body(**fields: Any) -> dict:
    return {k: (None if v is None else as_payload(v)) for k, v in fields.items() if v is not NOT_GIVEN}


def _results(cls, items: list) -> list:
    """Batch items: a result, or a Problem where the server reported one for that case."""
    return [Problem.model_validate(x) if "status" in x and "title" in x and x.get("status", 200) >= 400
            else cls.model_validate(x) for x in items]


class _Options:
    def __init__(self, base_url, api_key, timeout, max_retries):
        self.base_url = (base_url or DEFAULT_BASE_URL).rstrip("/")
        self.api_key = api_key
        self.timeout_given = timeout is not None          # else an injected http_client keeps its own timeout
        self.timeout = timeout if timeout is not None else DEFAULT_TIMEOUT
        self.max_retries = DEFAULT_MAX_RETRIES if max_retries is None else max_retries


# ------------------------------------------------------------------------------------------------------ sync
class Client:
    """Synchronous client.

    >>> with Client(base_url="http://127.0.0.1:8000") as c:           # doctest: +SKIP
    ...     r = c.stance.simulate(model="hat", subject={"height_m": 1.8, "mass_kg": 80}, gait={"preset": "natural"})
    """

    def __init__(self, *, base_url: str | None = None, api_key: str | None = None,
                 timeout: float | httpx.Timeout | None = None, max_retries: int | None = None,
                 http_client: httpx.Client | None = None):
        self._o = _Options(base_url, api_key, timeout, max_retries)
        self._owns = http_client is None
        self._http = http_client or httpx.Client(timeout=self._o.timeout)
        self.stance = _Stance(self)
        self.grf = _GRF(self)
        self.orthosis = _Orthosis(self)
        self.models = _Models(self)
        self._sleep = time.sleep

    def with_options(self, **overrides: Any) -> "Client":
        """A client with some options changed (``base_url``, ``api_key``, ``timeout``, ``max_retries``), sharing
        this client's connection pool."""
        o = {"base_url": self._o.base_url, "api_key": self._o.api_key, "timeout": self._o.timeout,
             "max_retries": self._o.max_retries, **overrides}
        c = Client(http_client=self._http, **o)
        c._owns = False
        return c

    def presets(self) -> dict:
        """Walking presets and the default angle histories, with their provenance."""
        return self._request("GET", "/v1/presets")

    def close(self) -> None:
        if self._owns:
            self._http.close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def _request(self, method: str, path: str, *, json: Any = None, params: dict | None = None,
                 accept: str = "application/json") -> Any:
        url = self._o.base_url + path
        attempt = 0
        while True:
            try:
                kw = {"timeout": self._o.timeout} if self._o.timeout_given else {}
                r = self._http.request(method, url, json=json, params=params,
                                       headers=_base.headers(self._o.api_key, accept), **kw)
            except httpx.TransportError as exc:
                if attempt >= self._o.max_retries:
                    raise _base.connection_error(exc, getattr(exc, "request", None)) from exc
                self._sleep(_base.retry_delay(attempt, None))
                attempt += 1
                continue
            if _base.should_retry(r) and attempt < self._o.max_retries:
                self._sleep(_base.retry_delay(attempt, r))
                attempt += 1
                continue
            _base.raise_for_status(r)
            return r.json() if accept == "application/json" else r.text


class _Resource:
    def __init__(self, client):
        self._c = client


class _Stance(_Resource):
    def simulate(self, *, model: str = "hat", subject: Any = NOT_GIVEN, gait: Any = NOT_GIVEN,
                 integrator: Any = NOT_GIVEN, samples: int = NOT_GIVEN,
                 compare_to_normative: bool = NOT_GIVEN) -> StanceSimulation:
        """One stance step of the ``ip`` or ``hat`` model (McGrath et al. 2015). ``subject``: dict or
        :class:`~gaitdyn_client.params.Subject` (height_m [m], mass_kg [kg]); ``gait``: ``{"preset": ...}`` or
        cadence_steps_per_min [steps/min] + step_length_m [m]; ``samples`` over the step (5–55 % of the cycle)."""
        body = _body(model=model, subject=subject, gait=gait, integrator=integrator, samples=samples,
                     compare_to_normative=compare_to_normative)
        return StanceSimulation.model_validate(self._c._request("POST", "/v1/stance/simulations", json=body))

    def simulate_svg(self, **kwargs: Any) -> str:
        """The figure of :meth:`simulate` as SVG text."""
        body = _body(**kwargs)
        return self._c._request("POST", "/v1/stance/simulations", json=body, params={"format": "svg"},
                                accept="image/svg+xml")

    def simulate_batch(self, cases: list[dict]) -> list[StanceSimulation | Problem]:
        out = []
        for i in range(0, len(cases), SERVER_BATCH_LIMIT):
            r = self._c._request("POST", "/v1/stance/simulations",
                                 json={"cases": as_payload(cases[i:i + SERVER_BATCH_LIMIT])})
            out += _results(StanceSimulation, r["results"])
        return out


class _GRF(_Resource):
    def decompose(self, *, trajectory: dict, model: Any = "hat", subject: Any = NOT_GIVEN) -> GRFDecomposition:
        """Split the GRF of a trajectory (``time_s`` [s], ``q_rad`` rows in the model's joint order, optional
        ``v_rad_per_s``, ``a_rad_per_s2``, ``tau_N_m``) into gravity, velocity and each joint's part.
        ``model``: "ip", "hat", "biped7" or ``{"urdf": "<robot …>"}``."""
        body = _body(model=model, subject=subject, trajectory=trajectory)
        return GRFDecomposition.model_validate(self._c._request("POST", "/v1/grf/decompositions", json=body))


class _Orthosis(_Resource):
    def specify_torque(self, *, subject: Any = NOT_GIVEN, kinematics: Any = NOT_GIVEN,
                       cadence_cycles_per_min: float = NOT_GIVEN, method: str = NOT_GIVEN,
                       double_support: str = NOT_GIVEN, motor: Any = NOT_GIVEN, **options: Any) -> TorqueSpecification:
        """Servomotor specification for each hip and knee over one gait cycle: torque [N·m] (flexion +), speed
        [rad/s], power [W], peaks, RMS, works [J]. Defaults: Winter's Appendix A stride, dynamic method. Other
        options (trunk_tilt_deg, friction_coefficient, measured_grf, ground_slope_deg, samples, springs,
        sensitivity, farrell, …) are passed as given."""
        body = _body(subject=subject, kinematics=kinematics, cadence_cycles_per_min=cadence_cycles_per_min,
                     method=method, double_support=double_support, motor=motor, **options)
        return TorqueSpecification.model_validate(
            self._c._request("POST", "/v1/orthosis/torque-specifications", json=body))

    def specify_torque_batch(self, cases: list[dict], *, chunk_size: int = SERVER_BATCH_LIMIT,
                             progress: bool = False) -> list[TorqueSpecification | Problem]:
        """Many cases, split into server-sized batches sent one after another (AsyncClient sends them
        concurrently); results in order, a failing case as a Problem in its place."""
        chunks = [cases[i:i + chunk_size] for i in range(0, len(cases), chunk_size)]
        bar = _progress(len(cases), progress)
        out: list = []
        for ch in chunks:
            r = self._c._request("POST", "/v1/orthosis/torque-specifications", json={"cases": as_payload(ch)})
            out += _results(TorqueSpecification, r["results"])
            bar.update(len(ch))
        bar.close()
        return out


class _Models(_Resource):
    def list(self) -> list[ModelSummary]:
        return [ModelSummary.model_validate(m) for m in self._c._request("GET", "/v1/models")]

    def get(self, model: str, *, preset: str | None = None, height_m: float | None = None,
            mass_kg: float | None = None) -> ModelDetail:
        params = {k: v for k, v in (("preset", preset), ("height_m", height_m), ("mass_kg", mass_kg)) if v is not None}
        return ModelDetail.model_validate(self._c._request("GET", f"/v1/models/{model}", params=params))


class _NoBar:
    def update(self, n):
        pass

    def close(self):
        pass


def _progress(total: int, enabled: bool):
    if not enabled:
        return _NoBar()
    try:
        from tqdm import tqdm
    except ImportError:                     # the 'progress' extra is optional
        return _NoBar()
    return tqdm(total=total, unit="case")


# ----------------------------------------------------------------------------------------------------- async
class AsyncClient:
    """Asynchronous twin of :class:`Client` with the same methods (awaitable)."""

    def __init__(self, *, base_url: str | None = None, api_key: str | None = None,
                 timeout: float | httpx.Timeout | None = None, max_retries: int | None = None,
                 http_client: httpx.AsyncClient | None = None, max_concurrency: int = 4):
        self._o = _Options(base_url, api_key, timeout, max_retries)
        self._owns = http_client is None
        self._http = http_client or httpx.AsyncClient(timeout=self._o.timeout)
        self._sem = asyncio.Semaphore(max_concurrency)
        self.stance = _AStance(self)
        self.grf = _AGRF(self)
        self.orthosis = _AOrthosis(self)
        self.models = _AModels(self)
        self._sleep = asyncio.sleep

    def with_options(self, **overrides: Any) -> "AsyncClient":
        o = {"base_url": self._o.base_url, "api_key": self._o.api_key, "timeout": self._o.timeout,
             "max_retries": self._o.max_retries, **overrides}
        c = AsyncClient(http_client=self._http, **o)
        c._owns = False
        return c

    async def presets(self) -> dict:
        return await self._request("GET", "/v1/presets")

    async def close(self) -> None:
        if self._owns:
            await self._http.aclose()

    async def __aenter__(self) -> "AsyncClient":
        return self

    async def __aexit__(self, *exc) -> None:
        await self.close()

    async def _request(self, method: str, path: str, *, json: Any = None, params: dict | None = None,
                       accept: str = "application/json") -> Any:
        url = self._o.base_url + path
        attempt = 0
        async with self._sem:
            while True:
                try:
                    kw = {"timeout": self._o.timeout} if self._o.timeout_given else {}
                    r = await self._http.request(method, url, json=json, params=params,
                                                 headers=_base.headers(self._o.api_key, accept), **kw)
                except httpx.TransportError as exc:
                    if attempt >= self._o.max_retries:
                        raise _base.connection_error(exc, getattr(exc, "request", None)) from exc
                    await self._sleep(_base.retry_delay(attempt, None))
                    attempt += 1
                    continue
                if _base.should_retry(r) and attempt < self._o.max_retries:
                    await self._sleep(_base.retry_delay(attempt, r))
                    attempt += 1
                    continue
                _base.raise_for_status(r)
                return r.json() if accept == "application/json" else r.text


class _AStance(_Resource):
    async def simulate(self, **kwargs: Any) -> StanceSimulation:
        kwargs.setdefault("model", "hat")
        return StanceSimulation.model_validate(
            await self._c._request("POST", "/v1/stance/simulations", json=_body(**kwargs)))

    async def simulate_batch(self, cases: list[dict]) -> list[StanceSimulation | Problem]:
        chunks = [cases[i:i + SERVER_BATCH_LIMIT] for i in range(0, len(cases), SERVER_BATCH_LIMIT)]
        rs = await asyncio.gather(*(self._c._request("POST", "/v1/stance/simulations",
                                                     json={"cases": as_payload(ch)}) for ch in chunks))
        return [x for r in rs for x in _results(StanceSimulation, r["results"])]


class _AGRF(_Resource):
    async def decompose(self, *, trajectory: dict, model: Any = "hat", subject: Any = NOT_GIVEN) -> GRFDecomposition:
        return GRFDecomposition.model_validate(await self._c._request(
            "POST", "/v1/grf/decompositions", json=_body(model=model, subject=subject, trajectory=trajectory)))


class _AOrthosis(_Resource):
    async def specify_torque(self, **kwargs: Any) -> TorqueSpecification:
        return TorqueSpecification.model_validate(
            await self._c._request("POST", "/v1/orthosis/torque-specifications", json=_body(**kwargs)))

    async def specify_torque_batch(self, cases: list[dict], *, chunk_size: int = SERVER_BATCH_LIMIT,
                                   progress: bool = False) -> list[TorqueSpecification | Problem]:
        """Server-sized batches sent concurrently (bounded by ``max_concurrency``), results in order."""
        chunks = [cases[i:i + chunk_size] for i in range(0, len(cases), chunk_size)]
        bar = _progress(len(cases), progress)

        async def one(ch):
            r = await self._c._request("POST", "/v1/orthosis/torque-specifications", json={"cases": as_payload(ch)})
            bar.update(len(ch))
            return _results(TorqueSpecification, r["results"])
        rs = await asyncio.gather(*(one(ch) for ch in chunks))
        bar.close()
        return [x for r in rs for x in r]


class _AModels(_Resource):
    async def list(self) -> list[ModelSummary]:
        return [ModelSummary.model_validate(m) for m in await self._c._request("GET", "/v1/models")]

    async def get(self, model: str, **params: Any) -> ModelDetail:
        params = {k: v for k, v in params.items() if v is not None}
        return ModelDetail.model_validate(await self._c._request("GET", f"/v1/models/{model}", params=params))



