"""Winter's anthropometric tables, shipped with the package (see ``data/SOURCES.md``).

Winter (2009) Table 4.1 gives, per segment, the mass as a fraction of body mass, the COM position from the
proximal end and the radius of gyration about the COM, both as fractions of segment length L (so the sagittal
moment of inertia about the COM is I = m (ρ L)²). Fig. 4.1 gives landmark heights as fractions of standing
height H; segment lengths are their differences.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

__all__ = ["WinterRow", "winter_segment", "winter_length_fraction", "REFERENCE_HEIGHT_M", "REFERENCE_MASS_KG",
           "G_SI", "G_FARRELL_SI", "FOOT_M", "LBF_N", "SLUG_KG", "FOOT_TO_SHANK_RATIO",
           "HEEL_FRACTION_OF_FOOT", "TOE_FRACTION_OF_FOOT"]

#: McGrath et al.'s reference subject (Method: "a person of 1.80 m height and 80 kg mass").
REFERENCE_HEIGHT_M = 1.80
REFERENCE_MASS_KG = 80.0
#: Standard gravity [m/s²], used everywhere in SI models.
G_SI = 9.81
#: Exact unit conversions for Farrell's US-customary inputs (foot, pound-force, slug = lbf·s²/ft).
FOOT_M = 0.3048
LBF_N = 4.4482216152605
SLUG_KG = LBF_N / FOOT_M
#: Farrell's INITC: GRAV = 32.2 ft/s²; member masses are WEIGHT/GRAV slugs. Kept exactly, in SI.
G_FARRELL_SI = 32.2 * FOOT_M


#: Ankle (lateral malleolus) to fifth-metatarsal distance over knee (femoral epicondyle) to ankle distance, mean of
#: Winter's Appendix A markers (Table A.1, 106 frames: 0.1212 m / 0.4171 m). Fig. 4.1 gives only the heel-to-toe
#: foot length (0.152 H); Table 4.1's foot segment runs from the malleolus to the metatarsal heads, and a rigid
#: heel-to-toe lever from the ankle exaggerates push-off and slaving, so the foot member uses this ratio.
FOOT_TO_SHANK_RATIO = 0.2906
#: The foot's support on the floor along the ankle→metatarsal axis, as fractions of that length from the ankle:
#: the heel marker projects 0.1539 behind the ankle and the toe marker 1.3954 ahead (Winter Appendix A, mean).
HEEL_FRACTION_OF_FOOT = 0.1539
TOE_FRACTION_OF_FOOT = 1.3954


@dataclass(frozen=True)
class WinterRow:
    """One row of Winter Table 4.1 (fractions are dimensionless)."""

    segment: str
    mass_fraction: float
    com_from_proximal_fraction: float
    radius_of_gyration_fraction: float
    proximal_landmark: str
    distal_landmark: str


@lru_cache(maxsize=1)
def _segments() -> dict[str, WinterRow]:
    text = resources.files("gaitdyn.body").joinpath("data/winter_segments.csv").read_text(encoding="utf-8")
    rows = {}
    for r in csv.DictReader(text.splitlines()):
        rows[r["segment"]] = WinterRow(
            segment=r["segment"],
            mass_fraction=float(r["mass_fraction_of_body_mass"]),
            com_from_proximal_fraction=float(r["com_from_proximal_fraction_of_segment_length"]),
            radius_of_gyration_fraction=float(r["radius_of_gyration_about_com_fraction_of_segment_length"]),
            proximal_landmark=r["proximal_landmark"],
            distal_landmark=r["distal_landmark"],
        )
    return rows


@lru_cache(maxsize=1)
def _lengths() -> dict[str, float]:
    text = resources.files("gaitdyn.body").joinpath("data/winter_lengths.csv").read_text(encoding="utf-8")
    return {r["landmark_or_dimension"]: float(r["fraction_of_body_height_H"]) for r in csv.DictReader(text.splitlines())}


def winter_segment(name: str) -> WinterRow:
    """Table 4.1 row by Winter's segment name (``foot``, ``leg_shank``, ``thigh``, ``total_leg``, ``HAT_head_arms_trunk``)."""
    return _segments()[name]


def winter_length_fraction(name: str) -> float:
    """Segment length as a fraction of standing height H, from Fig. 4.1 landmark heights.

    ``thigh`` = hip − knee, ``shank`` = knee − ankle, ``trunk`` = shoulder − hip (greater trochanter to
    glenohumeral joint, the length Table 4.1's HAT row refers to), ``total_leg`` = hip − ankle (greater
    trochanter to malleolus, Table 4.1's total-leg length), ``hip_height`` = hip above the floor,
    ``ankle_height``, ``foot_length`` = Fig. 4.1's heel-to-toe length, ``foot`` = the foot member, ankle to
    metatarsal heads (``FOOT_TO_SHANK_RATIO`` × shank, from Winter's Appendix A markers).
    """
    h = _lengths()
    hip, knee, ankle = h["hip_joint_greater_trochanter"], h["knee"], h["ankle"]
    derived = {
        "thigh": hip - knee,
        "shank": knee - ankle,
        "trunk": h["shoulder_glenohumeral_joint"] - hip,
        "total_leg": hip - ankle,
        "hip_height": hip,
        "ankle_height": ankle,
        "foot_length": h["foot_length"],
        "foot": FOOT_TO_SHANK_RATIO * (knee - ankle),
    }
    return derived[name]
