#!/usr/bin/env python3
"""The dive matrix of docs/controller.md, "The dive matrix": every dive for ARBFNN-BSMC and PID, at
noise scale 1 and 5, for three seeds, with `hil-rig dive` (lake world). Prints one Markdown row
per run and a summary line; exits 1 if any ARBFNN-BSMC run fails Section II.E.

  python3 tests/bench/rig/dive_matrix.py [--rig build/rig/hil-rig] [--jobs 2] [--seeds 1 2 3]
      [--noise 1 5] [--controllers arbfnn-bsmc pid] [--params FILE]
"""
import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import tempfile

# from, to, speed (m/min), heel0, trim0 (deg)
DIVES = [
    (10, 40, 1.5, 0, 0),   # lake dive 1 (Table 6)
    (20, 50, 2.0, 0, 0),   # lake dive 2 (Table 7)
    (1, 60, 2.5, 0, 0),
    (30, 100, 2.0, 0, 0),
    (20, 50, 3.5, 0, 0),
    (60, 10, 2.0, 0, 0),
    (20, 50, 0.5, 0, 0),    # the slowest speed layer 1 accepts (planner.min_speed_m_per_min)
    (10, 40, 1.5, 3, -2),
    (10, 40, 1.5, -3, 2),
    (10, 40, 1.5, 3, 2),
    (10, 40, 1.5, -3, -2),
]


def run(rig, dive, controller, noise, seed, tmp, params):
    f, t, v, a0, b0 = dive
    out = os.path.join(tmp, f"{f}-{t}-{v}-{a0}-{b0}-{controller}-{noise}-{seed}.json")
    cmd = [rig, "dive", "--from", str(f), "--to", str(t), "--speed", str(v), "--alpha0", str(a0),
           "--beta0", str(b0), "--controller", controller, "--noise-scale", str(noise),
           "--seed", str(seed), "--json", out] + (["--params", params] if params else [])
    done = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, check=False)
    if not os.path.exists(out):
        sys.exit(f"hil-rig dive refused {' '.join(cmd[2:])}: {done.stderr.strip()}")
    with open(out) as fh:
        return dive, controller, noise, seed, json.load(fh)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rig", default="build/rig/hil-rig")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--noise", type=float, nargs="+", default=[1, 5])
    ap.add_argument("--controllers", nargs="+", default=["arbfnn-bsmc", "pid"])
    ap.add_argument("--params", default=None, help="parameter file passed to every dive (default: the built-in)")
    args = ap.parse_args()
    jobs = [(d, c, n, s) for d in DIVES for c in args.controllers for n in args.noise for s in args.seeds]
    rows, fails = [], 0
    with tempfile.TemporaryDirectory() as tmp, concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        futures = [pool.submit(run, args.rig, d, c, n, s, tmp, args.params) for d, c, n, s in jobs]
        for i, fu in enumerate(futures):
            rows.append(fu.result())
            print(f"\r{i + 1}/{len(jobs)} dives", end="", file=sys.stderr, flush=True)
    print(file=sys.stderr)
    print("| dive | start attitude | controller | noise | seed | final depth error (m) | cruise speed error avg / max (%) "
          "| max abs heel / trim (deg) | final heel / trim (deg) | max tension (kN) | II.E |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for (f, t, v, a0, b0), c, n, s, j in rows:
        req = j["requirements"]
        ok = req["depth"] and req["speed"] and req["attitude"]
        if not ok and c == "arbfnn-bsmc":
            fails += 1
        print(f"| {f}->{t} m at {v} | {a0}, {b0} | {c} | {n:g} | {s} | {j['final_depth_error_m']:.3f} | "
              f"{j['velocity_error_pct']['avg']:.2f} / {j['velocity_error_pct']['max']:.2f} | "
              f"{j['alpha_deg']['max']:.3f} / {j['beta_deg']['max']:.3f} | "
              f"{j['final_alpha_deg']:.3f} / {j['final_beta_deg']:.3f} | {j['max_tension_kn']:.1f} | "
              f"{'pass' if ok else 'FAIL'} |")
    total = sum(1 for r in rows if r[1] == "arbfnn-bsmc")
    print(f"\nARBFNN-BSMC: {total - fails}/{total} pass; PID: "
          f"{sum(1 for r in rows if r[1] == 'pid' and all(r[4]['requirements'].values()))}/"
          f"{sum(1 for r in rows if r[1] == 'pid')} pass")
    return 1 if fails else 0


if __name__ == "__main__":
    sys.exit(main())
