#!/usr/bin/env python3
"""Compute ROSS modal reference results for the models saved by export_models.py.

Validation helper only: ROSS is NOT a dependency of rotordyn.
Run inside the ROSS virtualenv (see bench/README.md, "Setting up ROSS"):

    python bench/ross/reference.py [--dir tests/data/ross] [--modes 12]

For every <name>.toml in --dir (except *_modal.json outputs) the rotor is
re-loaded with Rotor.load (so the reference is computed from exactly the
committed file) and Rotor.run_modal is run at 0 and 4000 rpm. The result is
written to <dir>/<name>_modal.json:

    {
      "ross_version": "...",
      "model": "<name>.toml",
      "ndof": N, "number_dof_per_node": 6,
      "dof_order_per_node": ["x", "y", "z", "alpha", "beta", "theta"],
      "dof_names": ["x_0", "y_0", ...],        # global DOF order
      "nodes": [...], "nodes_pos": [...],      # node numbers and axial positions (m)
      "speeds_rad_s": [...],
      "settings": {...},
      "results": [
        {"speed_rad_s": s,
         "wn": [...], "wd": [...], "log_dec": [...], "damping_ratio": [...],
         "whirl": ["Forward" | "Backward" | "Mixed" | null, ...],
         "lateral": {same keys, restricted to the first modes whose whirl is
                     not null, i.e. dropping ROSS's axial/torsional modes}}
      ]
    }

Units: rad/s for speeds and frequencies; log_dec and damping_ratio are
dimensionless. Modes are in ROSS's order (ascending damped frequency wd).
"""

import argparse
import json
import warnings
from pathlib import Path

import numpy as np
import ross as rs

REPO = Path(__file__).resolve().parents[2]
DEFAULT_DIR = REPO / "tests" / "data" / "ross"
SPEEDS = [0.0, 4000.0 * np.pi / 30.0]  # 0 and 4000 rpm (418.879 rad/s)


def _clean(a):
    out = []
    for v in np.asarray(a, dtype=float).tolist():
        out.append(None if not np.isfinite(v) else float(v))
    return out


def dof_names(rotor):
    mapping = {}
    for elm in rotor.elements:
        gi = getattr(elm, "dof_global_index", None)
        if gi:
            for k, v in gi.items():
                mapping[int(v)] = k
    return [mapping.get(i, f"?_{i}") for i in range(rotor.ndof)]


def modal_record(rotor, speed, n_modes, n_lateral):
    # ROSS default solver (sparse=True): ARPACK shift-invert about sigma=1 for
    # the 2*num_modes eigenvalues of smallest |lambda| (falls back to a dense
    # solve on ARPACK failure); ROSS drops |lambda| <= 0.1 (rigid-body modes)
    # and sorts by wd; num_modes // 2 modes are returned.  A dense solve
    # (sparse=False) would also return heavily overdamped modes (|lambda| ~ 1e5,
    # wd ~ 10 rad/s) for stiffness-proportionally damped shafts, which then sort
    # first, so the default is kept.
    modal = rotor.run_modal(speed, num_modes=2 * max(n_modes, 2 * n_lateral))
    whirl = [None if w is None or (isinstance(w, float) and np.isnan(w)) else str(w)
             for w in modal.whirl_direction()]
    whirl = [None if w in ("None", "nan") else w for w in whirl]
    rec = {
        "speed_rad_s": float(speed),
        "wn": _clean(modal.wn[:n_modes]),
        "wd": _clean(modal.wd[:n_modes]),
        "log_dec": _clean(modal.log_dec[:n_modes]),
        "damping_ratio": _clean(modal.damping_ratio[:n_modes]),
        "whirl": whirl[:n_modes],
    }
    lat = [i for i, w in enumerate(whirl) if w is not None][:n_lateral]
    rec["lateral"] = {
        "mode_index": lat,
        "wn": _clean(modal.wn[lat]),
        "wd": _clean(modal.wd[lat]),
        "log_dec": _clean(modal.log_dec[lat]),
        "damping_ratio": _clean(modal.damping_ratio[lat]),
        "whirl": [whirl[i] for i in lat],
    }
    return rec


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dir", type=Path, default=DEFAULT_DIR)
    ap.add_argument("--modes", type=int, default=12, help="modes recorded per speed")
    ap.add_argument("models", nargs="*", help="model names (default: all *.toml in --dir)")
    args = ap.parse_args()

    names = args.models or sorted(p.stem for p in args.dir.glob("*.toml"))
    for name in names:
        path = args.dir / f"{name}.toml"
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)
            rotor = rs.Rotor.load(path)
        out = {
            "ross_version": rs.__version__,
            "model": path.name,
            "ndof": int(rotor.ndof),
            "number_dof_per_node": int(rotor.number_dof),
            "dof_order_per_node": ["x", "y", "z", "alpha", "beta", "theta"],
            "dof_names": dof_names(rotor),
            "nodes": [int(n) for n in rotor.nodes],
            "nodes_pos": _clean(rotor.nodes_pos),
            "speeds_rad_s": [float(s) for s in SPEEDS],
            "settings": {
                "method": "Rotor.run_modal(speed, num_modes=4*modes) (default sparse=True)",
                "mode_order": "ascending wd (ROSS ordering)",
                "whirl": "ModalResults.whirl_direction(); null = non-lateral (axial/torsional) mode; for repeated (degenerate) pairs, e.g. isotropic rotors at 0 rpm, the label is arbitrary",
            },
            "results": [],
        }
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            for s in SPEEDS:
                out["results"].append(modal_record(rotor, s, args.modes, args.modes))
        dst = args.dir / f"{name}_modal.json"
        dst.write_text(json.dumps(out, indent=1) + "\n")
        print(f"== {name}: ndof={rotor.ndof} -> {dst.name}")
        for r in out["results"]:
            lat = r["lateral"]
            print(f"  speed {r['speed_rad_s']:8.3f} rad/s  lateral wd:",
                  " ".join(f"{w:.2f}{(h or '-')[0]}" for w, h in zip(lat["wd"][:8], lat["whirl"][:8])))


if __name__ == "__main__":
    main()
