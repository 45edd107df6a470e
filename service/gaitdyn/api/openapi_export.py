"""Write the app's OpenAPI document: ``python -m gaitdyn.api.openapi_export openapi.json`` (committed; a test
fails when the app drifts from it)."""

from __future__ import annotations

import json
import sys

from . import create_app


def document() -> str:
    return json.dumps(create_app().openapi(), indent=2, sort_keys=True, ensure_ascii=False) + "\n"


if __name__ == "__main__":
    text = document()
    if len(sys.argv) > 1:
        with open(sys.argv[1], "w", encoding="utf-8") as fh:
            fh.write(text)
    else:
        sys.stdout.write(text)
