#!/usr/bin/env python3
"""Time ROSS analyses for side-by-side comparison with rotordyn.

Benchmark helper only: ROSS is NOT a dependency of rotordyn.
Run single-threaded inside the ROSS virtualenv (see bench/README.md):

    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 \\
        python bench/ross/bench_ross.py --out bench/results/ross.json

The thread variables must be set before numpy is imported; this script sets
them to 1 itself if they are unset, but exporting them explicitly (as above)
is the documented way. Each case is run --repeat times (default 3) and the
best (minimum) wall time is reported; model construction/loading is not timed.

ROSS memoises Rotor.run_modal and the frequency-response core per rotor
instance (lru_cache), and run_campbell / run_unbalance_response go through
them, so every timed repetition gets a freshly loaded Rotor (load not timed).
One untimed warm-up call per case comes first (the very first analysis in a
process pays one-off import/initialisation costs); it is reported as
first_call_s.

Cases (models are loaded from tests/data/ross/*.toml, as written by
export_models.py):
    modal_4000rpm      Rotor.run_modal(418.879 rad/s)            (ROSS defaults)
    campbell_50        Rotor.run_campbell(linspace(a, b, 50))     (frequencies=6)
    unbalance_500      Rotor.run_unbalance_response, 500 speeds   (compressor)
"""

import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import platform  # noqa: E402
import time  # noqa: E402
import warnings  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import ross as rs  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
DATA = REPO / "tests" / "data" / "ross"
RPM4000 = 4000.0 * np.pi / 30.0

# (model, speed range for the Campbell diagram in rad/s)
CAMPBELL = {
    "friswell_5_9_1": (0.0, 1000.0),
    # compressor bearings/seals are tabulated over 418.9..1151.9 rad/s
    # (4000..11000 rpm); sweep 0..1200 rad/s around that operating range
    "compressor": (0.0, 1200.0),
}


def load(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        return rs.Rotor.load(DATA / f"{name}.toml")


def timed(model, fn):
    rotor = load(model)  # fresh instance: no memoised results
    t0 = time.perf_counter()
    fn(rotor)
    return time.perf_counter() - t0


def best_of(model, fn, repeat):
    first = timed(model, fn)
    times = [timed(model, fn) for _ in range(repeat)]
    return min(times), times, first


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, required=True, help="JSON output path")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--no-unbalance", action="store_true", help="skip the unbalance case")
    args = ap.parse_args()

    cases = []
    for name, (lo, hi) in CAMPBELL.items():
        speeds = np.linspace(lo, hi, 50)
        cases.append((name, "modal_4000rpm", {"speed_rad_s": RPM4000},
                      lambda r: r.run_modal(RPM4000)))
        cases.append((name, "campbell_50", {"speed_range_rad_s": [lo, hi], "n_speeds": 50, "frequencies": 6},
                      lambda r, s=speeds: r.run_campbell(s)))
    if not args.no_unbalance:
        freq = np.linspace(0.0, 1200.0, 500)
        # 1e-4 kg.m at the middle impeller (disk at node 29), phase 0
        cases.append(("compressor", "unbalance_500",
                      {"node": 29, "unbalance_kg_m": 1e-4, "frequency_rad_s": [0.0, 1200.0], "n_speeds": 500},
                      lambda r, f=freq: r.run_unbalance_response(29, 1e-4, 0.0, frequency=f)))

    rows = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for model, case, params, fn in cases:
            best, times, first = best_of(model, fn, args.repeat)
            rows.append({"model": model, "case": case, "params": params,
                         "best_s": best, "times_s": times, "first_call_s": first})
            print(f"  {model:16s} {case:15s} best {best*1e3:10.2f} ms", flush=True)

    print()
    print(f"ROSS {rs.__version__}, numpy {np.__version__}, python {platform.python_version()}, "
          f"OMP_NUM_THREADS={os.environ['OMP_NUM_THREADS']} OPENBLAS_NUM_THREADS={os.environ['OPENBLAS_NUM_THREADS']}")
    print(f"{'model':16s} {'case':15s} {'best [ms]':>12s} {'warm-up [ms]':>13s}  all runs [ms]")
    for r in rows:
        print(f"{r['model']:16s} {r['case']:15s} {r['best_s']*1e3:12.2f} {r['first_call_s']*1e3:13.1f}  "
              + " ".join(f"{t*1e3:.1f}" for t in r["times_s"]))

    out = {
        "tool": "ross",
        "ross_version": rs.__version__,
        "numpy_version": np.__version__,
        "python_version": platform.python_version(),
        "machine": platform.machine(),
        "cpu_count": os.cpu_count(),
        "threads": {v: os.environ.get(v) for v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")},
        "repeat": args.repeat,
        "statistic": "min wall time over repeats, seconds",
        "results": rows,
    }
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
