"""``GET /v1/presets``: walking presets and the default angle histories, with their provenance."""

from __future__ import annotations

from fastapi import APIRouter

from ..orthosis import winter_stride
from ..orthosis.kinematics import WINTER_MASS_KG, WINTER_STRIDE_TIME_S
from ..stance import walking_presets

router = APIRouter(prefix="/v1", tags=["presets"])


@router.get("/presets", operation_id="presets-list", summary="Walking presets and default angle histories")
def presets() -> dict:
    k = winter_stride()
    return {
        "walking": walking_presets(),
        "subjects": {"winter": "Winter (2009) Table 4.1 / Fig. 4.1 scaled to height and mass (reference 1.80 m, "
                               "80 kg)", "farrell": "Farrell's INITC members (180 lb), uniform rods"},
        "default_kinematics": {
            "source": k.source, "cycle_time_s": WINTER_STRIDE_TIME_S, "cadence_cycles_per_min": 60 / WINTER_STRIDE_TIME_S,
            "subject_mass_kg": WINTER_MASS_KG, "hip_flexion_deg": list(k.hip_flexion_deg),
            "knee_flexion_deg": list(k.knee_flexion_deg), "ankle_dorsiflexion_deg": list(k.ankle_dorsiflexion_deg),
            "trunk_tilt_deg": k.trunk_tilt_deg, "time_s": list(k.time_s)},
    }
