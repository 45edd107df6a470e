"""gaitdyn benchmarks, measured side by side in one run and printed as ratios (never timed tests).

    python bench/run.py                 # core floors + service (starts its own uvicorn on loopback)
    python bench/run.py --core-only     # skip the service part

Core floor: per-sample cost of each capability vs the raw Pinocchio calls it needs, on the same model and states.
Service: closed-loop throughput and latency per endpoint next to a trivial endpoint of the same app (/healthz),
then open-loop latency at a fixed rate of half the measured ceiling; RSS per worker at start and after. The load
generator runs on the same 2-core machine as the server (loopback only, bounded durations).
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import platform
import socket
import statistics
import subprocess
import sys
import time

import numpy as np
import pinocchio as pin


def best(fn, repeat=7, number=1):
    ts = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        ts.append((time.perf_counter() - t0) / number)
    return min(ts)


def core() -> dict:
    from gaitdyn.body import Subject
    from gaitdyn.dynamics import load_model
    from gaitdyn.grf import decompose_grf
    from gaitdyn.orthosis import specify_torque
    from gaitdyn.stance import simulate_step
    out = {}
    # stance: one HAT dop853 step with its shooting, 101 samples, vs the raw ABA calls it makes
    r = simulate_step("hat")
    t_step = best(lambda: simulate_step("hat"), repeat=9)
    gm = load_model("hat")
    d = gm.data()
    qs = [np.array([th, -th]) for th in r.theta]
    vs = [np.array([w, -w]) for w in r.theta_dot]
    tau = np.zeros(2)
    t_aba = best(lambda: [pin.aba(gm.model, d, q, v, tau) for q, v in zip(qs, vs)], repeat=9) / len(qs)
    out["stance_hat_step_ms"] = t_step * 1e3
    out["stance_aba_calls"] = r.summary.aba_calls
    out["stance_floor_ms"] = r.summary.aba_calls * t_aba * 1e3
    out["stance_ratio_vs_aba_floor"] = t_step / (r.summary.aba_calls * t_aba)
    # GRF decomposition of the same step (q, v, a given) vs raw RNEA per sample
    q = np.stack(qs)
    v = np.stack(vs)
    a = np.stack([r.theta_ddot, -r.theta_ddot], 1)
    t_dec = best(lambda: decompose_grf(gm, r.t, q, v, a), repeat=9) / len(q)
    t_rnea = best(lambda: [pin.rnea(gm.model, d, qi, vi, ai) for qi, vi, ai in zip(q, v, a)], repeat=9) / len(q)
    out["grf_decomposition_us_per_sample"] = t_dec * 1e6
    out["grf_ratio_vs_rnea"] = t_dec / t_rnea
    # orthosis dynamic / farrell (101 and 100 samples) vs raw RNEA on biped7_floating
    specify_torque(springs=False)
    t_dyn = best(lambda: specify_torque(springs=False), repeat=9)
    gf = load_model("biped7_floating")
    df = gf.data()
    qf = [pin.randomConfiguration(gf.model, -0.5 * np.ones(gf.nq), 0.5 * np.ones(gf.nq)) for _ in range(101)]
    vf = [np.random.default_rng(1).uniform(-1, 1, gf.nv) for _ in range(101)]
    t_rf = best(lambda: [pin.rnea(gf.model, df, qi, vi, vi) for qi, vi in zip(qf, vf)], repeat=9) / 101
    out["orthosis_dynamic_cycle_ms"] = t_dyn * 1e3
    out["orthosis_dynamic_ratio_vs_rnea"] = t_dyn / 101 / t_rf
    import csv
    rows = list(csv.DictReader(open(os.path.join(os.path.dirname(__file__), "..", "..", "shared", "data",
                                                 "schwartz2008_normative_children_five_speeds",
                                                 "schwartz2008_sagittal_wide.csv"))))
    from gaitdyn.orthosis import ClinicalKinematics
    kin = ClinicalKinematics(tuple(float(x["hip_flexion_deg_free_mean"]) for x in rows),
                             tuple(float(x["knee_flexion_deg_free_mean"]) for x in rows))
    fs = Subject(preset="farrell")
    specify_torque(fs, kin, cadence_cycles_per_min=50, method="farrell", springs=False)
    t_far = best(lambda: specify_torque(fs, kin, cadence_cycles_per_min=50, method="farrell", springs=False), repeat=7)
    out["orthosis_farrell_cycle_ms"] = t_far * 1e3
    out["orthosis_farrell_ratio_vs_rnea"] = t_far / 100 / t_rf
    # batch throughput: 1,000 cycles, Winter's stride, subjects of 50 masses
    subjects = [Subject(height_m=1.75, mass_kg=60.0 + k) for k in range(50)]
    t0 = time.perf_counter()
    for i in range(1000):
        specify_torque(subjects[i % 50], springs=False)
    out["orthosis_batch_1000_cycles_s"] = time.perf_counter() - t0
    out["rnea_biped7_us"] = t_rf * 1e6
    out["aba_hat_us"] = t_aba * 1e6
    return out


async def _closed(url, method, body, seconds, concurrency):
    import httpx
    lat, ok, bad = [], 0, 0
    deadline = time.perf_counter() + seconds
    async with httpx.AsyncClient(timeout=60, limits=httpx.Limits(max_connections=concurrency)) as c:
        async def worker():
            nonlocal ok, bad
            while time.perf_counter() < deadline:
                t0 = time.perf_counter()
                r = await (c.post(url, json=body) if method == "POST" else c.get(url))
                lat.append(time.perf_counter() - t0)
                ok, bad = (ok + 1, bad) if r.status_code == 200 else (ok, bad + 1)
        await asyncio.gather(*(worker() for _ in range(concurrency)))
    return {"rps": ok / seconds, "errors": bad, "p50_ms": 1e3 * statistics.median(lat),
            "p99_ms": 1e3 * float(np.percentile(lat, 99))}


async def _open(url, method, body, seconds, rate):
    import httpx
    lat, bad = [], 0
    async with httpx.AsyncClient(timeout=60, limits=httpx.Limits(max_connections=200)) as c:
        async def one(t_sched):
            nonlocal bad
            r = await (c.post(url, json=body) if method == "POST" else c.get(url))
            lat.append(time.perf_counter() - t_sched)
            bad += r.status_code != 200
        tasks, t0 = [], time.perf_counter()
        n = int(seconds * rate)
        for k in range(n):
            t_sched = t0 + k / rate
            await asyncio.sleep(max(0.0, t_sched - time.perf_counter()))
            tasks.append(asyncio.create_task(one(t_sched)))
        await asyncio.gather(*tasks)
    return {"rate": rate, "errors": bad, "p50_ms": 1e3 * statistics.median(lat),
            "p99_ms": 1e3 * float(np.percentile(lat, 99))}


def _rss_mb(pid) -> float:
    with open(f"/proc/{pid}/status") as fh:
        for line in fh:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return float("nan")


def _tree(pid) -> list[int]:
    out = subprocess.run(["ps", "-o", "pid=", "--ppid", str(pid)], capture_output=True, text=True).stdout.split()
    kids = [int(p) for p in out]
    return kids + [g for k in kids for g in _tree(k)]


def service(workers: int, seconds: float) -> dict:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    env = dict(os.environ, GAITDYN_WORKERS=str(workers))
    proc = subprocess.Popen([sys.executable, "-m", "gaitdyn.cli", "serve", "--port", str(port), "--workers",
                             str(workers)], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    base = f"http://127.0.0.1:{port}"
    import urllib.request
    for _ in range(300):
        try:
            if urllib.request.urlopen(base + "/readyz", timeout=1).status == 200:
                break
        except OSError:
            time.sleep(0.1)
    time.sleep(3)                                       # all workers up
    pids = _tree(proc.pid)
    rss0 = {p: _rss_mb(p) for p in pids}
    cases = {
        "healthz (trivial)": ("GET", "/healthz", None),
        "stance hat natural": ("POST", "/v1/stance/simulations", {"model": "hat"}),
        "grf decomposition (ip, 4 samples)": ("POST", "/v1/grf/decompositions",
                                              {"model": "ip", "trajectory": {"time_s": [0, 0.1, 0.2, 0.3],
                                                                             "q_rad": [[0.3], [0.2], [0.1], [0.0]]}}),
        "orthosis dynamic (101)": ("POST", "/v1/orthosis/torque-specifications", {"springs": False}),
    }
    res = {}
    for name, (m, path, body) in cases.items():
        closed = asyncio.run(_closed(base + path, m, body, seconds, concurrency=8))
        opened = asyncio.run(_open(base + path, m, body, seconds, rate=max(1.0, 0.5 * closed["rps"])))
        res[name] = {"closed": closed, "open_at_half_ceiling": opened}
    rss1 = {p: _rss_mb(p) for p in pids}
    proc.terminate()
    proc.wait(timeout=30)
    trivial = res["healthz (trivial)"]["closed"]["rps"]
    for name, r in res.items():
        r["throughput_vs_trivial"] = r["closed"]["rps"] / trivial
    return {"workers": workers, "seconds_per_phase": seconds, "endpoints": res,
            "rss_mb_start": rss0, "rss_mb_end": rss1}


def machine() -> dict:
    try:
        import threadpoolctl
        blas = [i.get("internal_api") for i in threadpoolctl.threadpool_info()]
    except ImportError:
        blas = None
    return {"python": platform.python_version(), "platform": platform.platform(), "cpus": os.cpu_count(),
            "cpu": next((ln.split(":", 1)[1].strip() for ln in open("/proc/cpuinfo") if ln.startswith("model name")),
                        "?"),
            "pinocchio": pin.__version__, "numpy": np.__version__,
            "blas": blas, "OPENBLAS_CORETYPE": os.environ.get("OPENBLAS_CORETYPE")}


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--core-only", action="store_true")
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--json", help="also write the raw results to this file")
    a = ap.parse_args()
    out = {"machine": machine(), "core": core()}
    if not a.core_only:
        out["service"] = service(a.workers, a.seconds)
    print(json.dumps(out, indent=2, default=float))
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(out, fh, indent=2, default=float)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
