"""The value lists the client's signatures name, spelled once (the service's OpenAPI document is the contract;
``tests/client/test_vocabulary.py`` checks each list against the service's own). Type hints only: the client sends
what it is given, and the server answers a value it does not know with a 422 naming the field, so an older client
can still use a newer server's values."""

from __future__ import annotations

from typing import Literal

__all__ = ["StanceModel", "SubjectPreset", "WalkingPreset", "IntegratorMethod", "OrthosisMethod",
           "DoubleSupportRule", "GrfFilter", "GrfSource"]

StanceModel = Literal["ip", "hat"]
SubjectPreset = Literal["winter", "farrell"]
WalkingPreset = Literal["slow", "natural", "fast"]
IntegratorMethod = Literal["taylor2", "rk4", "dop853", "energy"]
OrthosisMethod = Literal["dynamic", "farrell"]
DoubleSupportRule = Literal["smooth_transition", "min_torque", "measured"]
#: trials: low-pass the plates' GRF at the kinematics' cut-off ("matched") or keep them raw
GrfFilter = Literal["matched", "none"]
#: trials: where the GRF come from
GrfSource = Literal["auto", "measured", "predicted"]
