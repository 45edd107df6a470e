"""The renovated code reproduces the outputs recorded before it (issue 11): every endpoint and the README's
library calls. Floats are compared to 1e-12 relative, plus 1e-12 of the largest magnitude in the same case as an
absolute floor: a reorganised sum — or another CPU's SIMD path in numpy/Eigen — may change the last bits, and a
small value that is a difference of large terms (an actuator's share of a GRF of hundreds of newtons) carries the
round-off of those terms, not of its own size (measured: 1.6e-12 N on a 1.55 N actuator sample of the biped case,
whose GRF reaches ~800 N, on a machine other than the recording one). Everything else (status codes, keys, strings, CSV
text with its 17-digit floats parsed) exactly."""

from __future__ import annotations

import gzip
import json
import math
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

pytestmark = pytest.mark.slow


def _golden():
    return json.loads(gzip.decompress((HERE / "golden_outputs.json.gz").read_bytes()))


def _magnitude(x) -> float:
    """The largest finite |float| anywhere in a JSON structure."""
    if isinstance(x, bool):
        return 0.0
    if isinstance(x, (int, float)):
        return abs(float(x)) if math.isfinite(x) else 0.0
    if isinstance(x, dict):
        return max((_magnitude(v) for v in x.values()), default=0.0)
    if isinstance(x, list):
        return max((_magnitude(v) for v in x), default=0.0)
    return 0.0


def _close(a, b, path="$", scale=None):
    """Structural equality with float tolerance; returns the first differing path or None. ``scale``: the largest
    magnitude in the case (the absolute floor's reference), computed at the top."""
    if scale is None:
        scale = _magnitude(a)
    if isinstance(a, float) or isinstance(b, float):
        if not isinstance(a, (int, float)) or not isinstance(b, (int, float)):
            return path
        ok = math.isclose(a, b, rel_tol=1e-12, abs_tol=1e-12 * max(1.0, scale))
        return None if ok else f"{path}: {a!r} != {b!r}"
    if isinstance(a, dict) and isinstance(b, dict):
        if a.keys() != b.keys():
            return f"{path}: keys {sorted(set(a) ^ set(b))}"
        for k in a:
            d = _close(a[k], b[k], f"{path}.{k}", scale)
            if d:
                return d
        return None
    if isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            return f"{path}: length {len(a)} != {len(b)}"
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            d = _close(x, y, f"{path}[{i}]", scale)
            if d:
                return d
        return None
    return None if a == b else f"{path}: {a!r} != {b!r}"


def _csv_cells(text):
    rows = []
    for line in text.splitlines():
        cells = []
        for c in line.split(","):
            try:
                cells.append(float(c))
            except ValueError:
                cells.append(c)
        rows.append(cells)
    return rows


#: Counters of the stance step's work, not results: the shooting stops when its residual is below tolerance, and on
#: another CPU the same residual can land on the other side of it (stance_hat_taylor2: 4 integrations and 2511 ABA
#: calls where recorded, 5 and 3084 here, every curve and summary value equal to 1e-12; a better shooting estimate
#: took the IP's natural step from 678 to 542 ABA calls). They are compared apart, in every step summary of a
#: response (a batch's results too): at most one integration more or less.
WORK_COUNTERS = ("aba_calls", "integrations")


def _summaries(body) -> list:
    """The step summaries of a response: its own, and each batch result's."""
    if not isinstance(body, dict):
        return []
    out = [body.get("summary")]
    if isinstance(body.get("results"), list):
        out += [r.get("summary") for r in body["results"] if isinstance(r, dict)]
    return [s for s in out if isinstance(s, dict)]


def _counters(entry) -> dict:
    return {(i, k): summary[k] for i, summary in enumerate(_summaries(entry["body"])) for k in WORK_COUNTERS
            if k in summary}


def _normalise(entry):
    body = entry["body"]
    if isinstance(body, dict):
        body = json.loads(json.dumps(body))
        for k in ("software_version",):
            body.pop(k, None)
        for summary in _summaries(body):
            for k in WORK_COUNTERS:
                summary.pop(k, None)
        for r in body.get("results", []) if isinstance(body.get("results"), list) else []:
            if isinstance(r, dict):
                r.pop("software_version", None)
    elif isinstance(body, str) and entry["content_type"].startswith("text/csv"):
        body = _csv_cells(body)
    return {"status": entry["status"], "content_type": entry["content_type"], "body": body}


def test_http_outputs_unchanged():
    import make_golden
    gold = _golden()
    now = make_golden.record(set(gold["http"]) | {"nolibrary"})
    assert set(now["http"]) == set(gold["http"])
    diffs = {name: _close(_normalise(gold["http"][name]), _normalise(now["http"][name]))
             for name in gold["http"]}
    assert not {k: v for k, v in diffs.items() if v}, diffs
    for name in gold["http"]:
        was, got = _counters(gold["http"][name]), _counters(now["http"][name])
        assert was.keys() == got.keys(), name
        for key, n in was.items():
            if key[1] == "integrations":
                assert abs(got[key] - n) <= 1, (name, was, got)


def test_library_outputs_unchanged():
    import cases
    d = _close(_golden()["library"], json.loads(json.dumps(cases.library_outputs())))
    assert d is None, d
