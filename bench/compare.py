#!/usr/bin/env python3
"""Run rotordyn and ROSS on the same model files in one go and print the ratio table.

    python3 bench/compare.py [--venv /work/venv-ross] [--repeat 3]

rotordyn: `cargo run --release -p rotordyn --example bench_side` (best of --repeat);
ROSS: bench/ross/bench_ross.py in its virtualenv, single-threaded BLAS (best of --repeat).
Prints a Markdown table for docs/benchmarks.md.
"""

import argparse
import json
import os
import platform
import subprocess
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--venv", default="/work/venv-ross")
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()

    ours = json.loads(subprocess.check_output(
        ["cargo", "run", "--release", "-q", "-p", "rotordyn", "--example", "bench_side", "--",
         "--repeat", str(args.repeat)], cwd=REPO))
    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1")
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "ross.json"
        subprocess.check_call([f"{args.venv}/bin/python", str(REPO / "bench/ross/bench_ross.py"),
                               "--out", str(out), "--repeat", str(args.repeat)],
                              cwd=REPO, env=env, stdout=subprocess.DEVNULL)
        ross = json.loads(out.read_text())

    def ross_time(model, case):
        for c in ross["results"]:
            if c["model"].startswith(model) and c["case"] == case:
                return c["best_s"]
        raise KeyError((model, case))

    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores; "
          f"ROSS {ross.get('ross_version', '?')}")
    print()
    print("| model | DOF | case | ROSS | rotordyn | ROSS / rotordyn |")
    print("|---|---|---|---|---|---|")
    for o in ours:
        m = o["model"]
        rows = [("modal at 4000 rpm", "modal_4000rpm", o["modal_4000rpm_s"]),
                ("Campbell, 50 speeds (with refined critical speeds)", "campbell_50", o["campbell_50_s"]),
                ("Campbell, 50 speeds (grid only, as ROSS)", "campbell_50", o["campbell_50_no_refine_s"])]
        if o.get("unbalance_500_s") is not None:
            rows.append(("unbalance response, 500 speeds", "unbalance_500", o["unbalance_500_s"]))
        for label, case, t in rows:
            r = ross_time(m, case)
            print(f"| {m} | {o['dofs']} | {label} | {r * 1e3:.1f} ms | {t * 1e3:.1f} ms | {r / t:.0f}× |")


if __name__ == "__main__":
    main()
