"""Stance step simulation of the IP and HAT models (McGrath et al. 2015) and its comparison with data."""

from .presets import PRESET_NAMES, Gait, resolve_gait, walking_presets
from .simulate import StepChecks, StepResult, StepSummary, simulate_step

__all__ = ["PRESET_NAMES", "Gait", "resolve_gait", "walking_presets", "StepChecks", "StepResult", "StepSummary",
           "simulate_step"]
