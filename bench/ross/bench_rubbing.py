#!/usr/bin/env python3
"""Time ROSS `Rotor.run_rubbing` on rotor_example_with_damping() (204 DOF).

Benchmark helper only: ROSS is NOT a dependency of rotordyn. Run in the ROSS
virtualenv with single-threaded BLAS (see bench/README.md):

    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 \\
        python bench/ross/bench_rubbing.py --out /tmp/ross_rubbing.json [--repeat 3]

Case (ROSS's own docstring example of run_rubbing, 1 s instead of 0.5 s):
rub on shaft element n=12 (acts on node 12 x, y), distance 7.95e-5 m,
contact stiffness 1.1e6 N/m, contact damping 40 N s/m, friction 0.3, no torque;
unbalance 5e-4 kg m at the first disk node, phase -pi/2; 1200 rpm;
t = arange(0, 1.0, 1e-4) (10 000 steps), Newmark (gamma 1/2, beta 1/4), direct
method; optionally also `model_reduction={"num_modes": 12}`.
The rotor is loaded from tests/data/ross/rotor_example_with_damping.toml
(written by export_models.py with Rotor.save). Best (minimum) wall time of
--repeat runs; load time not counted. Writes node-12 x, y every --decimate
steps for a qualitative comparison.
"""

import os

for _v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_v, "1")

import argparse  # noqa: E402
import contextlib  # noqa: E402
import io  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402
import warnings  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
import ross as rs  # noqa: E402
from ross.units import Q_  # noqa: E402

REPO = Path(__file__).resolve().parents[2]
MODEL = REPO / "tests" / "data" / "ross" / "rotor_example_with_damping.toml"
RUB = dict(n=12, distance=7.95e-5, contact_stiffness=1.1e6, contact_damping=40.0,
           friction_coeff=0.3, torque=False)
UNB = 5e-4
PHASE = -np.pi / 2
RPM = 1200.0
DT = 1e-4
T_END = 1.0
PROBE = 12


def load():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        if MODEL.exists():
            return rs.Rotor.load(MODEL)
        rotor = rs.rotor_example_with_damping()
        rotor.save(MODEL)
        return rotor


def run(rotor, reduction):
    t = np.arange(0.0, T_END, DT)
    kw = {"model_reduction": {"num_modes": 12}} if reduction else {}
    n1 = rotor.disk_elements[0].n
    with warnings.catch_warnings(), contextlib.redirect_stdout(io.StringIO()):
        warnings.simplefilter("ignore")
        t0 = time.perf_counter()
        res = rotor.run_rubbing(node=[n1], unbalance_magnitude=[UNB], unbalance_phase=[PHASE],
                                speed=Q_(RPM, "RPM"), t=t, **RUB, **kw)
        dt = time.perf_counter() - t0
    return dt, res, n1


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--decimate", type=int, default=10)
    ap.add_argument("--no-reduction", action="store_true", help="skip the num_modes=12 variant")
    args = ap.parse_args()

    cases = []
    for reduction in ([False] if args.no_reduction else [False, True]):
        times, res, n1 = [], None, None
        for _ in range(args.repeat):
            rotor = load()
            try:
                dt, res, n1 = run(rotor, reduction)
            except Exception as e:  # the reduced variant may not run in this ROSS version
                times = None
                err = f"{type(e).__name__}: {e}"
                break
            times.append(dt)
        case = {"case": "rubbing_10000_steps" + ("_reduced12" if reduction else ""),
                "model_reduction": {"num_modes": 12} if reduction else None}
        if times is None:
            case["error"] = err
        else:
            yout = np.asarray(res.yout)
            nd = rotor.number_dof
            x = yout[:, nd * PROBE]
            y = yout[:, nd * PROBE + 1]
            r = np.hypot(x, y)
            last = slice(len(r) - int(0.25 / DT), None)  # last 0.25 s (5 revolutions)
            case.update(best_s=min(times), times_s=times, ndof=int(rotor.ndof), unbalance_node=int(n1),
                        probe_node=PROBE, peak_radius_m=float(r.max()),
                        peak_radius_last_5rev_m=float(r[last].max()),
                        min_radius_last_5rev_m=float(r[last].min()),
                        final_xy_m=[float(x[-1]), float(y[-1])],
                        t_s=res.t[::args.decimate].tolist(),
                        x_m=x[::args.decimate].tolist(), y_m=y[::args.decimate].tolist())
        cases.append(case)
        print(f"{case['case']:32s} " + (f"best {case['best_s']:.3f} s  peak r {case['peak_radius_m']:.3e} m"
                                        if "best_s" in case else case["error"]), flush=True)

    out = {"tool": "ross", "ross_version": rs.__version__, "model": MODEL.name, "rub": RUB,
           "unbalance_kg_m": UNB, "unbalance_phase_rad": PHASE, "speed_rpm": RPM, "dt_s": DT,
           "t_end_s": T_END, "steps": int(round(T_END / DT)), "repeat": args.repeat,
           "threads": {v: os.environ.get(v) for v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS")},
           "results": cases}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(out) + "\n")


if __name__ == "__main__":
    main()
