"""Body models: Winter anthropometry, Farrell's members, subject scaling, overrides, added masses, URDF."""

from .anthropometry import REFERENCE_HEIGHT_M, REFERENCE_MASS_KG, winter_length_fraction, winter_segment
from .models import BIPED_SEGMENTS, MODEL_DESCRIPTIONS, MODEL_NAMES, build_body, segment_names
from .segments import BodyModel, ClinicalAngle, Link, PointMass, Segment
from .subject import LIMITS, PRESETS, AddedMass, SegmentOverride, Subject
from .urdf import body_to_urdf

__all__ = [
    "REFERENCE_HEIGHT_M", "REFERENCE_MASS_KG", "winter_length_fraction", "winter_segment",
    "BIPED_SEGMENTS", "MODEL_DESCRIPTIONS", "MODEL_NAMES", "build_body", "segment_names",
    "BodyModel", "ClinicalAngle", "Link", "PointMass", "Segment",
    "LIMITS", "PRESETS", "AddedMass", "SegmentOverride", "Subject", "body_to_urdf",
]
