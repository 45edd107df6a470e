"""Liveness and readiness. Readiness runs a real dynamics computation once per process (a missing system
library such as libgomp must make the process unready, not silently broken)."""

from __future__ import annotations

import math

import numpy as np
from fastapi import APIRouter
from fastapi.responses import JSONResponse

from .. import __version__

router = APIRouter(tags=["health"])
_ready: dict[str, object] = {"ok": False, "detail": "no dynamics computation has run yet"}
_compute: dict[str, object] = {"ok": True, "detail": "in-process"}


def set_compute_state(ok: bool, detail: str) -> None:
    _compute.update(ok=ok, detail=detail)


def check_dynamics() -> dict:
    """Load the IP model and check RNEA against McGrath Eq 6 at one state; remember the result."""
    try:
        from ..dynamics import load_model, rnea
        gm = load_model("ip")
        leg, m2 = gm.body.segment("leg"), gm.body.point_masses[0].mass_kg
        m1, d1, l1, i1, g = leg.mass_kg, leg.com_from_low_m, leg.length_m, leg.inertia_com_kg_m2, gm.gravity_m_s2
        th, thdd = 0.2, 1.5
        expected = (m1 * d1 ** 2 + m2 * l1 ** 2 + i1) * thdd - (m1 * d1 + m2 * l1) * g * math.sin(th)
        tau = rnea(gm, np.array([th]), np.array([0.0]), np.array([thdd]))[0]
        ok = abs(tau - expected) <= 1e-9 * abs(expected)
        _ready.update(ok=ok, detail="rnea matches McGrath Eq 6" if ok else f"rnea {tau} != {expected}")
    except Exception as exc:  # noqa: BLE001 - any failure means "not ready", reported without a trace
        _ready.update(ok=False, detail=f"dynamics unavailable: {type(exc).__name__}")
    return dict(_ready)


@router.get("/healthz", operation_id="health-live", summary="Liveness: the process answers")
def healthz() -> dict:
    return {"status": "ok", "version": __version__}


@router.get("/readyz", operation_id="health-ready", summary="Readiness: a real dynamics computation succeeded",
            responses={503: {"description": "dynamics not available"}})
def readyz():
    state = _ready if _ready["ok"] else check_dynamics()
    ok = bool(state["ok"]) and bool(_compute["ok"])
    body = {"status": "ready" if ok else "unready", "detail": state["detail"], "compute": _compute["detail"],
            "version": __version__}
    return JSONResponse(body, status_code=200 if ok else 503)
