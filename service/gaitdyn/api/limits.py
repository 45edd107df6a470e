"""Request limits and the batch wrapper: ``{"cases": [...]}`` next to a single case on the same path."""

from __future__ import annotations

from contextvars import ContextVar
from dataclasses import dataclass
from typing import Annotated, Any

from pydantic import Discriminator, Field, Tag, TypeAdapter, create_model

from ..grf.decomposition import SERVICE_MAX_SAMPLES as _GRF_MAX_SAMPLES
from ..stance.integrators import ADAPTIVE_METHODS
from ..stance.simulate import SERVICE_SAMPLES_RANGE as _STANCE_SAMPLES
from .common import RequestModel, ResponseModel

__all__ = ["BatchOf", "MAX_CASES", "MAX_SAMPLES_PER_CASE", "enforce_limits", "estimated_cost_s", "request_cost_s",
           "COST_PER", "COST_SAFETY"]

#: Cases per batch; with the per-case sample limits this bounds the CPU time of any schema-valid request.
MAX_CASES = 50
#: The largest per-case sample bound of the schemas (stance output samples, GRF trajectory rows; the orthosis
#: bounds are lower): the ceiling of the operator's ``max_samples_per_case`` setting.
MAX_SAMPLES_PER_CASE = max(_STANCE_SAMPLES[1], _GRF_MAX_SAMPLES)


def _kind(v: Any) -> str:
    return "batch" if isinstance(v, dict) and "cases" in v else "single"


@dataclass(frozen=True)
class _Batch:
    item: type
    request: type
    response: type
    body: Any                     # the endpoint's body annotation: single | batch, told apart by "cases"
    adapter: TypeAdapter

    def validate_case(self, case: Any):
        return self.adapter.validate_python(case)


def BatchOf(item: type, name: str) -> _Batch:
    """Each case is validated on its own, so one bad case becomes one problem in ``results`` and loses nothing."""
    req = create_model(name + "Request", __base__=RequestModel,
                       cases=(list[dict[str, Any]],
                              Field(min_length=1, max_length=MAX_CASES,
                                    description=f"1 to {MAX_CASES} cases (each a {item.__name__}), computed in order",
                                    json_schema_extra={"items": {"$ref": f"#/components/schemas/{item.__name__}"}})))
    resp = create_model(name, __base__=ResponseModel,
                        results=(list[dict[str, Any]], Field(description="one result or one problem per case, "
                                                                         "in order")))
    body = Annotated[Annotated[item, Tag("single")] | Annotated[req, Tag("batch")], Discriminator(_kind)]
    _BATCHES[req] = batch = _Batch(item, req, resp, body, TypeAdapter(item))
    return batch


_BATCHES: dict[type, _Batch] = {}


#: Seconds of computation per unit of work, measured on the 2-vCPU VM of bench/RESULTS.md (warm worker, quiet
#: machine) and multiplied by :data:`COST_SAFETY` for a loaded one: a per-request estimate, not a timing.
COST_PER = {
    "stance_base_s": 0.01, "stance_sample_s": 4e-5, "stance_fixed_step_s": 1e-4,   # rk4/taylor2: per time step
    "grf_base_s": 0.005, "grf_row_s": 3e-5,
    "orthosis_base_s": 0.005, "orthosis_sample_s": 7e-5, "orthosis_min_torque_factor": 7.0,
    "orthosis_sensitivity_factor": 3.0, "orthosis_farrell_s": 0.05,
}
COST_SAFETY = 3.0
_COST: ContextVar[float] = ContextVar("gaitdyn_request_cost_s", default=0.0)


def _stance_cost(case) -> float:
    c = COST_PER
    cost = c["stance_base_s"] + c["stance_sample_s"] * case.samples
    integrator = getattr(case, "integrator", None)
    if integrator is not None and integrator.method not in ADAPTIVE_METHODS:   # fixed steps: cost ∝ 1/dt
        cadence = getattr(case.gait, "cadence_steps_per_min", None) or 60.0     # presets: at most a 1 s step
        dt = integrator.dt_s or 1e-3
        cost += c["stance_fixed_step_s"] * (60.0 / cadence) / dt
    return cost


def _grf_cost(case) -> float:
    return COST_PER["grf_base_s"] + COST_PER["grf_row_s"] * len(case.trajectory.time_s)


def _orthosis_cost(case) -> float:
    c = COST_PER
    if getattr(case, "method", "dynamic") == "farrell":
        cost = c["orthosis_farrell_s"]
    else:
        cost = c["orthosis_base_s"] + c["orthosis_sample_s"] * (getattr(case, "samples", None) or 101)
        if getattr(case, "double_support", None) == "min_torque":
            cost *= c["orthosis_min_torque_factor"]
    if getattr(case, "sensitivity", False):
        cost *= c["orthosis_sensitivity_factor"]
    return cost


_COSTS = {"StanceSimulationRequest": _stance_cost, "GRFDecompositionRequest": _grf_cost,
          "TorqueSpecificationRequest": _orthosis_cost}


def estimated_cost_s(case) -> float:
    """Seconds of computation one validated case is expected to take at most (the table above × the safety)."""
    fn = _COSTS.get(type(case).__name__)
    return COST_SAFETY * (fn(case) if fn is not None else 0.05)


def request_cost_s() -> float:
    """The estimate :func:`enforce_limits` made for the current request (read by the compute pool's admission)."""
    return _COST.get()


def _bounds(meta) -> tuple:
    """(ge, le) found in pydantic metadata, a FieldInfo or an ``Annotated``/``Optional`` annotation, recursively."""
    import typing
    lo = getattr(meta, "ge", None)
    hi = getattr(meta, "le", None)
    children = list(getattr(meta, "metadata", None) or ()) + list(getattr(meta, "__metadata__", ()) or ()) + \
        [a for a in typing.get_args(meta) if a is not type(None)]
    for child in children:
        if child is meta or isinstance(child, (int, float, str)):
            continue
        clo, chi = _bounds(child)
        lo = clo if lo is None else lo
        hi = chi if hi is None else hi
    return lo, hi


def _range_of(model: type, name: str) -> tuple[float, float] | None:
    """A field's (ge, le) from its schema: derived quantities are held to the direct field's range."""
    info = getattr(model, "model_fields", {}).get(name)
    if info is None:
        return None
    lo, hi = _bounds(info)
    if lo is None or hi is None:
        lo2, hi2 = _bounds(info.annotation)
        lo, hi = lo if lo is not None else lo2, hi if hi is not None else hi2
    return None if lo is None or hi is None else (float(lo), float(hi))


def _derived_limits(case, prefix: str) -> None:
    """Quantities the request implies, held to the ranges of the fields that give them directly: the cadence a
    ``kinematics.time_s`` span implies (a 20 µs cycle is 3,000,000 cycles/min)."""
    from ..errors import InvalidInput
    kin = getattr(case, "kinematics", None)
    ts = getattr(kin, "time_s", None)
    rng = _range_of(type(case), "cadence_cycles_per_min")
    if ts and rng is not None and len(ts) >= 2 and ts[-1] > ts[0]:
        cadence = 60.0 / (ts[-1] - ts[0])
        if not rng[0] <= cadence <= rng[1]:
            raise InvalidInput(prefix + "kinematics.time_s",
                               f"spans {ts[-1] - ts[0]:.6g} s, a cadence of {cadence:.6g} cycles/min; one gait cycle "
                               f"must give {rng[0]:g}–{rng[1]:g} cycles/min ({60 / rng[1]:g}–{60 / rng[0]:g} s)")


def enforce_limits(settings, body, samples_of) -> None:
    """The operator's limits (settings), which may be tighter than the schema's, on the request and on every case
    of a batch (a 422 naming the setting and the case); derived quantities in range; and the request's estimated
    computation against the budget (refused up front, 422 naming ``cases`` or the costly field, when it cannot
    fit). The estimate is kept for the compute pool's admission (:func:`request_cost_s`)."""
    from ..errors import InvalidInput
    cases = getattr(body, "cases", None)
    if cases is not None and len(cases) > settings.max_cases_per_batch:
        raise InvalidInput("cases", f"at most {settings.max_cases_per_batch} cases per batch on this server "
                                    "(setting GAITDYN_MAX_CASES_PER_BATCH)")
    if cases is None:
        items = [("", body)]
    else:
        batch = _BATCHES.get(type(body))
        items = []
        for i, raw in enumerate(cases):
            try:
                items.append((f"cases.{i}.", batch.validate_case(raw)))
            except Exception:     # noqa: BLE001 - an invalid case is reported in its place by run_batch
                continue
    total = 0.0
    for prefix, item in items:
        n = samples_of(item)
        if n is not None and n > settings.max_samples_per_case:
            raise InvalidInput(prefix + "samples", f"at most {settings.max_samples_per_case} samples per case on "
                                                   "this server (setting GAITDYN_MAX_SAMPLES_PER_CASE)")
        _derived_limits(item, prefix)
        total += estimated_cost_s(item)
    budget = getattr(settings, "compute_seconds", None)
    if budget is not None and total > budget:
        raise InvalidInput("cases" if cases is not None else "samples",
                           f"this request is estimated at {total:.3g} s of computation, more than the {budget:g} s "
                           "budget per request (setting GAITDYN_COMPUTE_SECONDS): send fewer cases or samples per "
                           "request, or split the batch")
    _COST.set(total)
