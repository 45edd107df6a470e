"""The gaitdyn error tree. Every error carries data, not only a message.

    GaitdynError                    base of everything the core raises on purpose
    ├── InvalidBody                 a non-physical or unknown body parameter (segment, field, value, allowed)
    ├── InvalidModel                a URDF or model description we cannot accept (element, reason)
    ├── InvalidInput                a wrong array size or non-finite value passed to the dynamics core
    ├── InfeasibleGait              a walking set-up the model cannot perform (parameter, value, feasible range)
    └── NumericalFailure            a finite input gave a non-finite result (degenerate inertia, singular M)

The service maps each class to an RFC 9457 problem (422) naming the same fields; nothing here imports fastapi.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["GaitdynError", "InvalidBody", "InvalidModel", "InvalidInput", "InfeasibleGait", "NumericalFailure"]


class GaitdynError(Exception):
    """Base class of the errors gaitdyn raises deliberately."""

    def __reduce__(self):
        """Pickle by fields (the errors cross process boundaries in the service's compute pool)."""
        from dataclasses import fields, is_dataclass
        if is_dataclass(self):
            return (type(self), tuple(getattr(self, f.name) for f in fields(self)))
        return super().__reduce__()

    def to_dict(self) -> dict:
        return {"type": type(self).__name__, "detail": str(self)}


@dataclass
class InvalidBody(GaitdynError):
    """A body parameter is unknown or outside its physical range.

    ``segment`` is the segment name (or ``"subject"`` for height/mass), ``field`` the parameter, ``value`` what was
    given, ``allowed`` a human-readable accepted range, ``reason`` why it was refused.
    """

    segment: str
    field: str
    value: object
    reason: str
    allowed: str = ""

    def __str__(self) -> str:
        where = f"{self.segment}.{self.field}"
        rng = f"; allowed: {self.allowed}" if self.allowed else ""
        return f"{where} = {self.value!r}: {self.reason}{rng}"

    def to_dict(self) -> dict:
        return {"type": "InvalidBody", "segment": self.segment, "field": self.field, "value": self.value,
                "reason": self.reason, "allowed": self.allowed, "detail": str(self)}


@dataclass
class InvalidModel(GaitdynError):
    """A model description (usually a caller's URDF) cannot be accepted: ``element`` names the URDF element."""

    element: str
    reason: str

    def __str__(self) -> str:
        return f"{self.element}: {self.reason}"

    def to_dict(self) -> dict:
        return {"type": "InvalidModel", "element": self.element, "reason": self.reason, "detail": str(self)}


@dataclass
class InvalidInput(GaitdynError):
    """An argument of a dynamics call has the wrong shape or is not finite."""

    argument: str
    reason: str

    def __str__(self) -> str:
        return f"{self.argument}: {self.reason}"

    def to_dict(self) -> dict:
        return {"type": "InvalidInput", "argument": self.argument, "reason": self.reason, "detail": str(self)}


@dataclass
class NumericalFailure(GaitdynError):
    """A computation on finite input produced a non-finite result; ``operation`` names the Pinocchio call."""

    operation: str
    reason: str

    def __str__(self) -> str:
        return f"{self.operation}: {self.reason}"

    def to_dict(self) -> dict:
        return {"type": "NumericalFailure", "operation": self.operation, "reason": self.reason, "detail": str(self)}


@dataclass
class InfeasibleGait(GaitdynError):
    """The model cannot walk as asked: ``parameter`` (e.g. ``step_length_m``) with ``value`` is outside
    ``feasible_range`` (a human-readable range, with units), for ``reason``."""

    parameter: str
    value: object
    reason: str
    feasible_range: str = ""

    def __str__(self) -> str:
        rng = f"; feasible: {self.feasible_range}" if self.feasible_range else ""
        return f"{self.parameter} = {self.value!r}: {self.reason}{rng}"

    def to_dict(self) -> dict:
        return {"type": "InfeasibleGait", "parameter": self.parameter, "value": self.value, "reason": self.reason,
                "feasible_range": self.feasible_range, "detail": str(self)}
