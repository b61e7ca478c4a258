#!/usr/bin/env python3
"""scipy solve_ivp (RK45, Radau) on the seed paper's lumped blade-rotor-bearing model with
two squeeze-film dampers and blade-tip rub, against rotordyn (DOPRI5, HHT-α) on the same
model, the same tolerances and the same error measure.

    cargo run --release -p rotordyn --example export_brsb -- --out /tmp/brsb.json
    python bench/scipy/bench_brsb.py --model /tmp/brsb.json --out /tmp/scipy_brsb.json

The model is rebuilt from the exported constant pieces by brsb_model.py (a port of
rotordyn's periodic matrices, forcing, SFD and blade-rub forces); the port is first checked
against M, C, K, f and element forces the exporter evaluated. Error = max over displacements
|q_i(T) - q_ref_i(T)| at the end time T, against rotordyn's DOPRI5 at rtol 1e-11 (optionally
also checked by scipy DOP853, --dop853). Tolerances: rtol, atol = 1e-3 rtol on displacements
and rtol on velocities, on both sides. Best of --repeat runs (single-threaded BLAS).
"""

import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import scipy  # noqa: E402
from scipy.integrate import solve_ivp  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from brsb_model import Brsb  # noqa: E402


def check_port(b, d):
    """Largest relative difference of the port against the exporter's values."""
    ci = d["check_instant"]
    worst = 0.0
    mats = b.matrices(ci["angle"], ci["speed"], ci["accel"])
    for a, nm in zip(mats, "MCK"):
        ref = np.array(ci[nm])
        worst = max(worst, np.abs(a - ref).max() / np.abs(ref).max())
    ref = np.array(ci["f"])
    worst = max(worst, np.abs(b.forcing(ci["angle"], ci["speed"], ci["accel"]) - ref).max() / np.abs(ref).max())
    for cs in d["check_states"]:
        q, v = np.array(cs["q"]), np.array(cs["v"])
        for fo in cs["forces"]:
            dofs, ref = fo["dofs"], np.array(fo["f"])
            if fo["kind"] == "sfd":
                got = b.sfd_force(q[dofs], v[dofs])
            else:
                i = fo["blade"]
                got = b.blade_rub_force(cs["angle"], cs["speed"], d["blade_rub"]["hub_angles"][i], q[dofs], v[dofs])
            scale = max(np.abs(ref).max(), 1e-300)
            worst = max(worst, np.abs(np.array(got) - ref).max() / scale if np.abs(ref).max() > 0 else np.abs(got).max())
    return worst


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--model", type=Path, required=True)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--rtols", default="1e-6")
    ap.add_argument("--methods", default="RK45,Radau")
    ap.add_argument("--extra", default="", help="more METHOD:RTOL runs, comma separated, e.g. Radau:1e-4")
    ap.add_argument("--dop853", action="store_true", help="also check the reference with DOP853 at rtol 1e-10")
    args = ap.parse_args()
    d = json.loads(args.model.read_text())
    b = Brsb(d)
    port_err = check_port(b, d)
    if port_err > 1e-12:  # same formulas in the same order: only round-off may differ
        raise SystemExit(f"port differs from rotordyn by {port_err:.3e} (relative)")
    n, w, T = d["n"], d["speed_rad_s"], d["duration_s"]
    qref = np.array(d["rotordyn"]["reference"]["q_end"])
    z0 = np.zeros(2 * n)
    fun = lambda t, z: b.rhs(t, z, w)  # noqa: E731

    def err(q):
        return float(np.abs(np.asarray(q) - qref).max())

    rows = []
    if args.dop853:
        t0 = time.perf_counter()
        s = solve_ivp(fun, (0.0, T), z0, method="DOP853", rtol=1e-10,
                      atol=np.r_[np.full(n, 1e-13), np.full(n, 1e-10)])
        rows.append({"tool": "scipy", "method": "DOP853", "rtol": 1e-10, "best_s": time.perf_counter() - t0,
                     "nfev": int(s.nfev), "error_m": err(s.y[:n, -1]), "status": int(s.status)})
        print(rows[-1], flush=True)
    runs = [(m, float(r)) for r in args.rtols.split(",") for m in args.methods.split(",")]
    runs += [(x.split(":")[0], float(x.split(":")[1])) for x in args.extra.split(",") if x]
    for method, rtol in runs:
        atol = np.r_[np.full(n, 1e-3 * rtol), np.full(n, rtol)]
        times, s = [], None
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            s = solve_ivp(fun, (0.0, T), z0, method=method, rtol=rtol, atol=atol)
            times.append(time.perf_counter() - t0)
        rows.append({"tool": "scipy", "method": method, "rtol": rtol, "best_s": min(times),
                     "nfev": int(s.nfev), "njev": int(getattr(s, "njev", 0) or 0),
                     "steps": int(len(s.t) - 1), "error_m": err(s.y[:n, -1]),
                     "status": int(s.status)})
        print(rows[-1], flush=True)
    for r in d["rotordyn"]["runs"]:
        rows.append({"tool": "rotordyn", "method": r["method"], "rtol": r["rtol"], "best_s": r["best_s"],
                     "steps": r["steps"], "error_m": err(r["q_end"])})
    out = {"n": n, "speed_rad_s": w, "revs": d["revs"], "duration_s": T, "port_max_rel_diff": port_err,
           "reference": {"method": "rotordyn DOPRI5 rtol 1e-11", "time_s": d["rotordyn"]["reference"]["best_s"],
                         "max_abs_q_end_m": float(np.abs(qref).max())},
           "scipy_version": scipy.__version__, "numpy_version": np.__version__, "results": rows}
    args.out.write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
