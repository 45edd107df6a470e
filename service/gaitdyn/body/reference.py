"""The reference URDFs committed under ``urdf/``: every model for the winter reference subject (1.80 m, 80 kg)
and for the farrell preset. ``python -m gaitdyn.body.reference urdf/`` rewrites them; a test fails on drift."""

from __future__ import annotations

import sys
from pathlib import Path

from .models import MODEL_NAMES, build_body
from .subject import Subject
from .urdf import body_to_urdf

__all__ = ["reference_urdfs"]


def reference_urdfs() -> dict[str, str]:
    """``{file name: URDF text}`` for every (model, preset) reference combination."""
    return {f"{m}_{p}.urdf": body_to_urdf(build_body(m, Subject(preset=p))) for m in MODEL_NAMES
            for p in ("winter", "farrell")}


def main(argv: list[str]) -> int:
    out = Path(argv[0] if argv else "urdf")
    out.mkdir(parents=True, exist_ok=True)
    for name, text in reference_urdfs().items():
        (out / name).write_text(text, encoding="utf-8")
        print(out / name)
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
