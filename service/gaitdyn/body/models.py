"""The gait models (``ip``, ``hat``, ``biped7``, ``biped7_floating``) for the ``winter`` and ``farrell`` presets.

Segment parameters come from *templates*: a mass, a length, a COM fraction (from the proximal end) and a radius-
of-gyration fraction, both of the length. A caller's override replaces mass and/or length first; COM and inertia
are then re-derived from the fractions (inertia = m (ρ L)²) unless they are overridden too.

Models
------
``ip``  McGrath et al. (2015) Fig. 1a: one rigid leg pivoting on the floor, the rest of the body a point mass at
        the hip (no inertia). Leg = Winter's "total leg" (greater trochanter to malleolus: 0.161 M, COM 0.447 and
        ρ 0.326 of that 0.491 H length) extended to the floor: pivot-to-hip l1 = hip height 0.530 H.
``hat`` McGrath et al. Fig. 1b: the same leg + a HAT segment hinged at the hip. As in the paper the two models have
        equal total mass and equal leg properties, so the HAT carries everything but the stance leg
        (m2 = M − m1, i.e. it includes the swing leg), placed at the COM of Winter's HAT row (0.626 of the
        hip-to-shoulder length 0.288 H) with that row's radius of gyration (0.496 of it). This reading reproduces
        McGrath's Table 1(a) IP-vs-HAT differences (see tests/test_stance.py); the HAT inertia enters only the
        GRF split, never the motion (the HAT does not rotate), so it is reported and overridable.
``biped7`` Farrell's Fig. 1 members in his numbering: 1 right foot, 2 right shank, 3 right thigh, 4 trunk,
        5 left thigh, 6 left shank, 7 left foot, as a chain rooted at the bottom (forward instep) of member 1,
        pinned to the floor (his Eq. A-4 sequence). Joints: right_contact, right_ankle, right_knee, right_hip,
        left_hip, left_knee, left_ankle.
``biped7_floating`` the same members rooted at the trunk, legs as two branches, for a planar floating base
        (x, y, trunk angle) added when the model is loaded: whole-body inverse dynamics.

Presets
-------
``winter``  Winter (2009) Table 4.1 fractions × body mass; Fig. 4.1 lengths × height. biped7 uses foot (0.0145 M,
            ankle to metatarsal heads as Table 4.1 defines the segment: 0.2906 × shank = 0.0715 H, the ratio of
            Winter's own Appendix A markers, since Fig. 4.1 gives only the heel-to-toe length; COM 0.5, ρ 0.475),
            shank (0.0465 M, 0.246 H), thigh (0.100 M, 0.245 H), trunk = HAT row (0.678 M, 0.288 H). The ankle height (0.039 H) is not represented: as in Farrell's model the ankle sits on the
            floor when the foot is flat. g = 9.81 m/s².
``farrell`` Farrell's INITC: lengths 0.5, 2, 1.5, 2.5, 1.5, 2, 0.5 ft; weights 3, 5, 12, 140, 12, 5, 3 lb; uniform
            rods (I = m l²/12, COM at mid-length); masses WEIGHT/GRAV with GRAV = 32.2 ft/s², converted exactly
            to SI (the model uses g = 32.2 ft/s² = 9.81456 m/s²). For ``ip``/``hat`` the leg is shank + thigh
            (3.5 ft, pivot at the ankle) with the stance foot's 3 lb lumped at the pivot (it does not move; this
            keeps the total at 180 lb), and the HAT is the remaining 160 lb at the trunk's mid-point with the
            trunk's radius of gyration.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

from ..errors import InvalidBody
from .anthropometry import FOOT_M, G_FARRELL_SI, G_SI, SLUG_KG, winter_length_fraction, winter_segment
from .segments import BodyModel, ClinicalAngle, Link, PointMass, Segment
from .subject import Subject

__all__ = ["MODEL_NAMES", "build_body", "segment_names"]

MODEL_NAMES = ("ip", "hat", "biped7", "biped7_floating")
MODEL_DESCRIPTIONS = {
    "ip": "Inverted pendulum (McGrath et al. 2015, Fig. 1a): one rigid leg pinned to the floor, the rest of the "
          "body a point mass at the hip.",
    "hat": "Leg + head-arms-trunk (McGrath et al. 2015, Fig. 1b): the same leg with a HAT segment hinged at an "
           "actuated hip.",
    "biped7": "Farrell's 7-member sagittal biped (feet, shanks, thighs, trunk) as a chain pinned at the right "
              "foot's forward instep (single support on the right foot).",
    "biped7_floating": "Farrell's 7 members rooted at the trunk with a planar floating base (x, y, trunk angle) "
                       "for whole-body inverse dynamics.",
}
BIPED_SEGMENTS = ("right_foot", "right_shank", "right_thigh", "trunk", "left_thigh", "left_shank", "left_foot")
_ROD = 1.0 / math.sqrt(12.0)
HALF_PI = math.pi / 2


@dataclass(frozen=True)
class _Template:
    name: str
    mass_kg: float
    length_m: float
    com_fraction: float          # of length, from the proximal end
    rog_fraction: float          # radius of gyration about the COM, of length
    proximal: str
    distal: str
    proximal_is_high: bool
    source: str


def segment_names(model: str) -> tuple[str, ...]:
    """Segment names a caller may override for ``model`` (``hat`` is the hip point mass in ``ip``)."""
    return ("leg", "hat") if model in ("ip", "hat") else BIPED_SEGMENTS


# ---------------------------------------------------------------------------------------------------- templates
def _winter_leg(h: float, m: float) -> _Template:
    w = winter_segment("total_leg")
    l_tl = winter_length_fraction("total_leg") * h      # greater trochanter to malleolus, Table 4.1's length
    l1 = winter_length_fraction("hip_height") * h       # pivot on the floor to the hip
    return _Template("leg", w.mass_fraction * m, l1, w.com_from_proximal_fraction * l_tl / l1,
                     w.radius_of_gyration_fraction * l_tl / l1, "hip", "floor pivot", True,
                     "Winter Table 4.1 total leg (COM, ρ of trochanter-to-malleolus length); length = hip height "
                     "(Fig. 4.1)")


def _winter_hat(h: float, mass_kg: float) -> _Template:
    w = winter_segment("HAT_head_arms_trunk")
    return _Template("hat", mass_kg, winter_length_fraction("trunk") * h, w.com_from_proximal_fraction,
                     w.radius_of_gyration_fraction, "hip", "shoulder", False,
                     "mass = body − stance leg (McGrath: equal total mass); COM and ρ of Winter Table 4.1 HAT row")


def _winter_biped(h: float, m: float) -> dict[str, _Template]:
    rows = {"foot": ("foot", "foot", "ankle", "instep (metatarsal heads)"),
            "shank": ("leg_shank", "shank", "knee", "ankle"),
            "thigh": ("thigh", "thigh", "hip", "knee")}
    out = {}
    for side in ("right", "left"):
        for key, (row, length_key, prox, dist) in rows.items():
            w = winter_segment(row)
            out[f"{side}_{key}"] = _Template(f"{side}_{key}", w.mass_fraction * m,
                                             winter_length_fraction(length_key) * h, w.com_from_proximal_fraction,
                                             w.radius_of_gyration_fraction, prox, dist, True,
                                             f"Winter Table 4.1 {row}; length " +
                                             ("0.2906 × shank (Winter Appendix A markers)" if key == "foot"
                                              else "Fig. 4.1"))
    w = winter_segment("HAT_head_arms_trunk")
    out["trunk"] = _Template("trunk", w.mass_fraction * m, winter_length_fraction("trunk") * h,
                             w.com_from_proximal_fraction, w.radius_of_gyration_fraction, "hip", "shoulder", False,
                             "Winter Table 4.1 HAT (head, arms, trunk); length hip-to-shoulder Fig. 4.1")
    return out


#: Farrell INITC: (length ft, weight lb) per member 1..7.
FARRELL_MEMBERS = {"right_foot": (0.5, 3.0), "right_shank": (2.0, 5.0), "right_thigh": (1.5, 12.0),
                   "trunk": (2.5, 140.0), "left_thigh": (1.5, 12.0), "left_shank": (2.0, 5.0),
                   "left_foot": (0.5, 3.0)}


def _farrell_mass(weight_lb: float) -> float:
    return weight_lb / 32.2 * SLUG_KG           # WEIGHT/GRAV slugs, in kg


def _farrell_biped() -> dict[str, _Template]:
    ends = {"foot": ("ankle", "instep"), "shank": ("knee", "ankle"), "thigh": ("hip", "knee")}
    out = {}
    for name, (l_ft, w_lb) in FARRELL_MEMBERS.items():
        prox, dist = ("hip", "shoulder") if name == "trunk" else ends[name.split("_")[1]]
        out[name] = _Template(name, _farrell_mass(w_lb), l_ft * FOOT_M, 0.5, _ROD, prox, dist, name != "trunk",
                              f"Farrell INITC member {BIPED_SEGMENTS.index(name) + 1}: {l_ft} ft, {w_lb} lb, "
                              "uniform rod")
    return out


def _farrell_leg() -> _Template:
    """Shank + thigh as one straight rod assembly from the ankle (pivot) to the hip, stance foot at the pivot."""
    (ls, ws), (lt, wt), (_, wf) = (FARRELL_MEMBERS[k] for k in ("right_shank", "right_thigh", "right_foot"))
    parts = [(wf, 0.0, 0.0), (ws, ls / 2, ws * ls ** 2 / 12), (wt, ls + lt / 2, wt * lt ** 2 / 12)]  # from pivot
    w = sum(p[0] for p in parts)
    c_low = sum(p[0] * p[1] for p in parts) / w
    i_lb_ft2 = sum(p[2] + p[0] * (p[1] - c_low) ** 2 for p in parts)
    length = ls + lt
    return _Template("leg", _farrell_mass(w), length * FOOT_M, (length - c_low) / length,
                     math.sqrt(i_lb_ft2 / w) / length, "hip", "ankle pivot", True,
                     "Farrell INITC members 2+3 as one rigid leg, member 1 (3 lb) lumped at the pivot")


# ------------------------------------------------------------------------------------------------ resolution
def _resolve(t: _Template, ov) -> Segment:
    mass = t.mass_kg if ov is None or ov.mass_kg is None else ov.mass_kg
    length = t.length_m if ov is None or ov.length_m is None else ov.length_m
    com = t.com_fraction * length if ov is None or ov.com_from_proximal_m is None else ov.com_from_proximal_m
    inertia = (mass * (t.rog_fraction * length) ** 2 if ov is None or ov.inertia_com_kg_m2 is None
               else ov.inertia_com_kg_m2)
    if com > length:
        raise InvalidBody(t.name, "com_from_proximal_m", com, "the COM must lie on the segment",
                          f"0 to {length:.4g} m (the segment length)")
    source = t.source + ("" if ov is None else " (overridden: " + ", ".join(
        k for k in ("mass_kg", "length_m", "com_from_proximal_m", "inertia_com_kg_m2")
        if getattr(ov, k) is not None) + ")")
    return Segment(t.name, mass, length, com, inertia, t.proximal, t.distal, t.proximal_is_high, source)


def _links(model: str) -> tuple[Link, ...]:
    if model == "ip":
        return (Link("leg", "stance_pivot", None, "low", "low"),)
    if model == "hat":
        return (Link("leg", "stance_pivot", None, "low", "low"), Link("hat", "hip", "leg", "high", "low"))
    if model == "biped7":
        return (Link("right_foot", "right_contact", None, "low", "low"),
                Link("right_shank", "right_ankle", "right_foot", "high", "low"),
                Link("right_thigh", "right_knee", "right_shank", "high", "low"),
                Link("trunk", "right_hip", "right_thigh", "high", "low"),
                Link("left_thigh", "left_hip", "trunk", "low", "high"),
                Link("left_shank", "left_knee", "left_thigh", "low", "high"),
                Link("left_foot", "left_ankle", "left_shank", "low", "high"))
    return (Link("trunk", None, None, "low", "low"),
            Link("right_thigh", "right_hip", "trunk", "low", "high"),
            Link("right_shank", "right_knee", "right_thigh", "low", "high"),
            Link("right_foot", "right_ankle", "right_shank", "low", "high"),
            Link("left_thigh", "left_hip", "trunk", "low", "high"),
            Link("left_shank", "left_knee", "left_thigh", "low", "high"),
            Link("left_foot", "left_ankle", "left_shank", "low", "high"))


def _clinical(model: str) -> tuple[ClinicalAngle, ...]:
    """Clinical angle of each hinge (see ClinicalAngle). Derivation, with q = β_child − β_parent:
    hip flexion = β_thigh − β_trunk; knee flexion = β_thigh − β_shank (Farrell: β2 = β3 − knee);
    ankle dorsiflexion = β_foot − β_shank − 90° (foot flat with a vertical shank is 0°; the shank leaning
    forward over the foot is dorsiflexion, Winter's sign)."""
    if model == "hat":
        return (ClinicalAngle("hip", "hip_flexion", -1),)
    if model == "biped7":
        return (ClinicalAngle("right_ankle", "right_ankle_dorsiflexion", -1, -HALF_PI),
                ClinicalAngle("right_knee", "right_knee_flexion", +1),
                ClinicalAngle("right_hip", "right_hip_flexion", -1),
                ClinicalAngle("left_hip", "left_hip_flexion", +1),
                ClinicalAngle("left_knee", "left_knee_flexion", -1),
                ClinicalAngle("left_ankle", "left_ankle_dorsiflexion", +1, -HALF_PI))
    if model == "biped7_floating":
        out = []
        for side in ("right", "left"):
            out += [ClinicalAngle(f"{side}_hip", f"{side}_hip_flexion", +1),
                    ClinicalAngle(f"{side}_knee", f"{side}_knee_flexion", -1),
                    ClinicalAngle(f"{side}_ankle", f"{side}_ankle_dorsiflexion", +1, -HALF_PI)]
        return tuple(out)
    return ()


def build_body(model: str, subject: Subject | None = None) -> BodyModel:
    """Resolve ``model`` for ``subject`` (default: the winter reference subject) into a :class:`BodyModel`."""
    return _build_body(model, Subject() if subject is None else subject)


@lru_cache(maxsize=256)
def _build_body(model: str, subject: Subject) -> BodyModel:
    if model not in MODEL_NAMES:
        raise InvalidBody("model", "name", model, "unknown model", ", ".join(MODEL_NAMES))
    allowed = segment_names(model)
    ov = subject.overrides
    for name in ov:
        if name not in allowed:
            raise InvalidBody(name, "segment", name, f"not a segment of the {model} model", ", ".join(allowed))
    farrell = subject.preset == "farrell"
    g = G_FARRELL_SI if farrell else G_SI
    point_masses: list[PointMass] = []

    if model in ("ip", "hat"):
        leg = _resolve(_farrell_leg() if farrell else _winter_leg(subject.height_m, subject.mass_kg), ov.get("leg"))
        total = (sum(_farrell_mass(w) for _, w in FARRELL_MEMBERS.values()) if farrell else subject.mass_kg)
        hat_ov = ov.get("hat")
        hat_mass = total - leg.mass_kg if hat_ov is None or hat_ov.mass_kg is None else hat_ov.mass_kg
        if hat_mass <= 0:
            raise InvalidBody("leg", "mass_kg", leg.mass_kg, "the leg cannot carry the whole body mass",
                              f"less than {total:.4g} kg")
        if model == "ip":
            if hat_ov is not None and any(getattr(hat_ov, k) is not None for k in
                                          ("length_m", "com_from_proximal_m", "inertia_com_kg_m2")):
                raise InvalidBody("hat", "length_m/com_from_proximal_m/inertia_com_kg_m2", "given",
                                  "the IP model carries the rest of the body as a point mass at the hip",
                                  "only mass_kg applies to 'hat' in the ip model")
            segments = (leg,)
            point_masses.append(PointMass("hip_point_mass", "leg", hat_mass, 0.0, "rest of the body (McGrath m2)"))
        else:
            t = (_Template("hat", hat_mass, FARRELL_MEMBERS["trunk"][0] * FOOT_M, 0.5, _ROD, "hip", "shoulder", False,
                           "mass = body − stance leg; COM and ρ of Farrell's trunk (member 4)")
                 if farrell else _winter_hat(subject.height_m, hat_mass))
            hat_ov_no_mass = None if hat_ov is None else type(hat_ov)(None, hat_ov.length_m, hat_ov.com_from_proximal_m,
                                                                      hat_ov.inertia_com_kg_m2)
            segments = (leg, _resolve(t, hat_ov_no_mass))
    else:
        templates = _farrell_biped() if farrell else _winter_biped(subject.height_m, subject.mass_kg)
        segments = tuple(_resolve(templates[n], ov.get(n)) for n in BIPED_SEGMENTS)

    by_name = {s.name: s for s in segments}
    for i, a in enumerate(subject.added_masses):
        target = "leg" if model == "ip" and a.segment == "hat" else a.segment
        if target not in allowed or target not in by_name:
            raise InvalidBody(f"added_masses[{i}]", "segment", a.segment, f"not a segment of the {model} model",
                              ", ".join(by_name))
        if a.segment == "hat" and model == "ip":
            pos = 0.0           # the IP's HAT is the hip point: an added mass on it sits at the hip
        else:
            pos = a.position_from_proximal_m
            if pos > by_name[target].length_m:
                raise InvalidBody(f"added_masses[{i}]", "position_from_proximal_m", pos,
                                  "the point must lie on the segment", f"0 to {by_name[target].length_m:.4g} m")
        point_masses.append(PointMass(f"added_mass_{i}", target, a.mass_kg, pos, a.label))

    return BodyModel(model, subject.preset, segments, _links(model), tuple(point_masses), _clinical(model), g,
                     model == "biped7_floating", MODEL_DESCRIPTIONS[model])
