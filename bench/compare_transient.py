#!/usr/bin/env python3
"""Transient benchmarks, both sides in one run, printed as a Markdown table.

    python3 bench/compare_transient.py [--venv /work/venv-ross] [--repeat 3] [--revs 10]

1. Rub on rotor_example_with_damping (204 DOF), 10 000 steps of 1e-4 s:
   ROSS `run_rubbing` (bench/ross/bench_rubbing.py, Newmark, direct and num_modes=12) against
   `cargo run --release -p rotordyn --example bench_transient` (HHT-α with α = 0 = Newmark
   average acceleration, fixed step; the same with lagged rub forces, ROSS's own scheme;
   Craig-Bampton 12 modes; adaptive HHT-α).
2. Lumped BRSB model with two SFDs and blade-tip rub: scipy solve_ivp RK45 and Radau
   (bench/scipy/bench_brsb.py) against rotordyn DOPRI5, HHT-α and SDIRK (L-stable ESDIRK of
   order 4; `--sdirk-rtols`) (`--example export_brsb`, which also exports the model), same
   tolerances, error at the end time against rotordyn DOPRI5 at rtol 1e-11; the
   equal-accuracy rows take the fastest rotordyn run at least as accurate as scipy's.
Python sides run single-threaded BLAS; everything runs one after the other.
"""

import argparse
import json
import os
import platform
import subprocess
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
ENV1 = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1")


def cargo_example(name, *args):
    return subprocess.check_output(["cargo", "run", "--release", "-q", "-p", "rotordyn", "--example", name,
                                    "--", *args], cwd=REPO)


def ms(t):
    return f"{t * 1e3:.0f} ms" if t < 10 else f"{t:.1f} s"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--venv", default="/work/venv-ross")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--revs", default="10")
    ap.add_argument("--rtols", default="1e-6")
    ap.add_argument("--scipy-rtols", default="1e-6")
    ap.add_argument("--hht-rtols", default="1e-8,1e-10")
    ap.add_argument("--sdirk-rtols", default="1e-9,2e-9,1e-8,2e-8,1e-7")
    ap.add_argument("--scipy-extra", default="Radau:1e-4")
    ap.add_argument("--skip-ross", action="store_true")
    ap.add_argument("--skip-brsb", action="store_true")
    args = ap.parse_args()
    py = f"{args.venv}/bin/python"
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        if not args.skip_ross:
            ours = json.loads(cargo_example("bench_transient", "--repeat", str(args.repeat)))
            subprocess.check_call([py, str(REPO / "bench/ross/bench_rubbing.py"), "--out", str(tmp / "ross.json"),
                                   "--repeat", str(args.repeat)], cwd=REPO, env=ENV1,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            ross = json.loads((tmp / "ross.json").read_text())
            rr = {c["case"]: c for c in ross["results"]}
            oc = {c["case"]: c for c in ours["results"]}
            full, red = rr["rubbing_10000_steps"], rr.get("rubbing_10000_steps_reduced12", {})
            amp = lambda c: f"peak r {c['peak_radius_m'] * 1e6:.1f} µm"  # noqa: E731
            # Ours: largest distance of node 12 from a tight reference over the run (see
            # bench_transient.rs); ROSS's rub law differs, so only its amplitude is given.
            err = lambda c: (f", error {c['error_m'] * 1e6:.2g} µm" if "error_m" in c else "")  # noqa: E731
            ref = ours.get("reference", {})
            if ref:
                print(f"ROSS rub reference: {ref['method']} rtol {ref['rtol']:g}, {ref['steps']} steps, "
                      f"{ms(ref['time_s'])}; against rtol/10: {ref['error_vs_rtol_over_10_m']:.1e} m")
            for key, label in (("newmark_fixed_10000", "rub, 10 000 Newmark steps (direct)"),):
                o = oc[key]
                newton = (f" (Newton stopping {o['newton_error_m']:.0e} m)" if "newton_error_m" in o else "")
                rows.append(("rotor_example_with_damping", 204, label, ms(full["best_s"]), ms(o["best_s"]),
                             full["best_s"] / o["best_s"], f"ROSS {amp(full)}; ours {amp(o)}{err(o)}{newton}"))
            if "newmark_lagged_10000" in oc:
                # The same algorithm as ROSS: Newmark with the rub force of the previous step.
                o = oc["newmark_lagged_10000"]
                rows.append(("rotor_example_with_damping", 204,
                             "rub, 10 000 Newmark steps, lagged rub force on both sides (the same algorithm)",
                             ms(full["best_s"]), ms(o["best_s"]), full["best_s"] / o["best_s"],
                             f"ROSS {amp(full)}; ours {amp(o)}{err(o)}"))
            for key, o in oc.items():
                if key.startswith("newmark_fixed_10000_cb") and "best_s" in red:
                    rows.append(("rotor_example_with_damping", f"204 → {o['dofs']}",
                                 "rub, 10 000 Newmark steps (ROSS 12 modes / ours Craig–Bampton 12 modes)",
                                 ms(red["best_s"]), ms(o["best_s"]), red["best_s"] / o["best_s"],
                                 f"ROSS {amp(red)}; ours {amp(o)}{err(o)}"))
                if key.startswith("hht_adaptive"):
                    rows.append(("rotor_example_with_damping", 204,
                                 f"rub, ROSS fixed Newmark vs ours adaptive HHT-α ({key.split('rtol')[1]}, "
                                 f"{o['steps']} steps)", ms(full["best_s"]), ms(o["best_s"]),
                                 full["best_s"] / o["best_s"], f"ours {amp(o)}{err(o)}"))
        if not args.skip_brsb:
            model = tmp / "brsb.json"
            cargo_example("export_brsb", "--out", str(model), "--revs", args.revs, "--repeat", str(args.repeat),
                          "--rtols", args.rtols, "--hht-rtols", args.hht_rtols,
                          "--sdirk-rtols", args.sdirk_rtols)
            subprocess.check_call([py, str(REPO / "bench/scipy/bench_brsb.py"), "--model", str(model),
                                   "--out", str(tmp / "scipy.json"), "--rtols", args.scipy_rtols, "--extra", args.scipy_extra],
                                  cwd=REPO, env=ENV1, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            sc = json.loads((tmp / "scipy.json").read_text())
            ours = [r for r in sc["results"] if r["tool"] == "rotordyn"]
            for s in (r for r in sc["results"] if r["tool"] == "scipy"):
                same = [o for o in ours if o["rtol"] == s["rtol"]]
                # Equal accuracy: the fastest rotordyn run at least as accurate as this one.
                acc = sorted((o for o in ours if o["error_m"] <= s["error_m"]), key=lambda o: o["best_s"])
                for o in same + [dict(a, equal=True) for a in acc[:1]]:
                    tag = (f"equal accuracy: scipy {s['method']} rtol {s['rtol']:g} vs {o['method']} rtol {o['rtol']:g}"
                           if o.get("equal") else f"rtol {s['rtol']:g}: scipy {s['method']} vs {o['method']}")
                    rows.append((f"BRSB lumped + 2 SFD + blade rub, {sc['revs']:g} revs", sc["n"],
                                 tag,
                                 ms(s["best_s"]), ms(o["best_s"]), s["best_s"] / o["best_s"],
                                 f"{s['error_m']:.1e} m / {o['error_m']:.1e} m"))
            ref = sc["reference"]
            print(f"BRSB reference: {ref['method']} ({ms(ref['time_s'])}), max |q(T)| = "
                  f"{ref['max_abs_q_end_m']:.3e} m; port of the model checked to {sc['port_max_rel_diff']:.1e}")
            for o in ours:
                print(f"  rotordyn {o['method']} rtol {o['rtol']:g}: {ms(o['best_s'])}, error {o['error_m']:.2e} m")
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores")
    print()
    print("| model | DOF | case | peer | rotordyn | peer / rotordyn | error (peer / rotordyn) |")
    print("|---|---|---|---|---|---|---|")
    for m, n, case, p, o, ratio, e in rows:
        print(f"| {m} | {n} | {case} | {p} | {o} | {ratio:.0f}× | {e} |")


if __name__ == "__main__":
    main()
