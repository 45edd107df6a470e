"""``gaitdyn-client``: joint-angle CSV in, orthosis torque CSV out.

    gaitdyn-client specify --angles patient.csv --height 1.72 --mass 68 --cadence 52 --out torques.csv
    gaitdyn-client specify --angles patient.csv --height 1.72 --mass 68 --cadence 52 --summary

The input CSV has one row per sample over ONE gait cycle, from right heel contact to the next (0–100 %
inclusive), with the columns hip_flexion_deg and knee_flexion_deg (degrees, flexion positive), and optionally
ankle_dorsiflexion_deg and time_s (then --cadence may be left out).
"""

from __future__ import annotations

import argparse
import csv
import io
import sys

from ._client import Client
from ._constants import DEFAULT_BASE_URL
from ._exceptions import GaitdynClientError

SUMMARY_KEYS = ("peak_torque_N_m", "rms_torque_N_m", "peak_speed_rad_per_s", "peak_power_W", "positive_work_J",
                "negative_work_J", "energy_per_step_J")


def _read_angles(path: str) -> dict:
    with (sys.stdin if path == "-" else open(path, newline="", encoding="utf-8")) as fh:
        rows = list(csv.DictReader(fh))
    if not rows:
        raise SystemExit(f"{path}: no rows")
    missing = {"hip_flexion_deg", "knee_flexion_deg"} - set(rows[0])
    if missing:
        raise SystemExit(f"{path}: missing column(s) {', '.join(sorted(missing))} (degrees, flexion positive)")
    kin = {}
    for col in ("hip_flexion_deg", "knee_flexion_deg", "ankle_dorsiflexion_deg", "time_s"):
        if col in rows[0]:
            try:
                kin[col] = [float(r[col]) for r in rows]
            except ValueError as exc:
                raise SystemExit(f"{path}: column {col}: {exc}") from None
    return kin


def _write(table: dict[str, list], out: str | None) -> None:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    names = list(table)
    w.writerow(names)
    for i in range(len(table[names[0]])):
        w.writerow([table[k][i] for k in names])
    if out:
        with open(out, "w", encoding="utf-8") as fh:
            fh.write(buf.getvalue())
    else:
        sys.stdout.write(buf.getvalue())


def main(argv: list[str] | None = None, *, client: Client | None = None) -> int:
    p = argparse.ArgumentParser(prog="gaitdyn-client", description=__doc__,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)
    s = sub.add_parser("specify", help="orthosis servomotor torque specification from a CSV of joint angles")
    s.add_argument("--angles", required=True, help="CSV of angles over one gait cycle ('-' for standard input)")
    s.add_argument("--height", type=float, help="patient's height in metres (e.g. 1.72)")
    s.add_argument("--mass", type=float, help="patient's body mass in kilograms (e.g. 68)")
    s.add_argument("--cadence", type=float, help="gait cycles per minute (one cycle = two steps; 50 ≈ 100 steps/min)")
    s.add_argument("--method", choices=("dynamic", "farrell"), default="dynamic",
                   help="dynamic (default, for sizing) or farrell (the 1990s paper, for comparison)")
    s.add_argument("--gear-ratio", type=float, help="gearbox ratio, to report the motor-side torque and speed")
    s.add_argument("--summary", action="store_true", help="print the specification table instead of the curves")
    s.add_argument("--out", help="output CSV file (default: standard output)")
    s.add_argument("--url", default=DEFAULT_BASE_URL, help=f"service address (default {DEFAULT_BASE_URL})")
    s.add_argument("--api-key", help="API key, if the service requires one")
    args = p.parse_args(argv)

    subject = {k: v for k, v in (("height_m", args.height), ("mass_kg", args.mass)) if v is not None}
    kin = _read_angles(args.angles)
    c = client or Client(base_url=args.url, api_key=args.api_key)
    opts = {"subject": subject} if subject else {}
    if args.cadence is not None:
        opts["cadence_cycles_per_min"] = args.cadence
    if args.gear_ratio:
        opts["motor"] = {"gear_ratio": args.gear_ratio}
    try:
        spec = c.orthosis.specify_torque(kinematics=kin, method=args.method, **opts)
    except GaitdynClientError as exc:
        print(f"gaitdyn-client: {exc}", file=sys.stderr)
        return 2
    finally:
        if client is None:
            c.close()
    if args.summary:
        joints = list(spec.joints)
        table = {"joint": joints}
        for k in SUMMARY_KEYS:
            table[k] = [getattr(spec.joints[j], k) for j in joints]
        if args.gear_ratio:
            table["motor_peak_torque_N_m"] = [spec.joints[j].motor["peak_motor_torque_N_m"] if spec.joints[j].motor
                                              else "" for j in joints]
        _write(table, args.out)
    else:
        table = {"gait_cycle_percent": spec.gait_cycle_percent}
        for j, v in spec.joints.items():
            table[f"{j}_torque_N_m"] = v.torque_N_m
            table[f"{j}_angular_velocity_rad_per_s"] = v.angular_velocity_rad_per_s
            table[f"{j}_power_W"] = v.power_W
        _write(table, args.out)
    for w in spec.warnings:
        print(f"warning: {w}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
