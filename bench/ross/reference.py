#!/usr/bin/env python3
"""Compute ROSS modal reference results for the models saved by export_models.py.

Validation helper only: ROSS is NOT a dependency of rotordyn.
Run inside the ROSS virtualenv (see bench/README.md, "Setting up ROSS"):

    python bench/ross/reference.py [--dir tests/data/ross] [--modes 12]

For every <name>.toml in --dir (except *_modal.json outputs) the rotor is
re-loaded with Rotor.load (so the reference is computed from exactly the
committed file) and Rotor.run_modal is run at 0 and 4000 rpm (418.879 rad/s);
the compressor additionally at 800 and 1100 rad/s (inside its bearing/seal
tables). The result is written to <dir>/<name>_modal.json:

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
                     not null, i.e. dropping ROSS's axial/torsional modes},
         "bearings": [                         # one per BearingElement/SealElement,
           {"tag", "type", "n", "n_link",      # in rotor.bearing_elements order
            "interpolation",                   # "constant" | "UnivariateSpline" |
                                               # "interp1d(kind=1|2)"
            "kxx", "kxy", "kyx", "kyy",        # coefficients ROSS evaluates at
            "cxx", "cxy", "cyx", "cyy",        # frequency = speed_rad_s, i.e. the
            "mxx", "mxy", "myx", "myy",        # ones entering this modal solve
            "kzz", "czz", "mzz"}, ...]}
      ]
    }

Bearing/seal coefficients are taken from BearingElement.K(f), .C(f) and .M(f)
(upper-left x/y/z block; these call the element's kxx_interpolated, ...
callables). ROSS interpolates a coefficient table with
scipy.interpolate.UnivariateSpline (cubic smoothing spline, default
smoothing, extrapolating outside the table) when it has >= 4 points, with
interp1d(kind=N-1, fill_value="extrapolate") for 2 or 3 points, and uses a
constant otherwise. rotordyn interpolates linearly, so comparisons of natural
frequencies should feed rotordyn these evaluated values. Rotor.run_modal
evaluates the bearings at frequency = speed. Stiffness N/m, damping N.s/m,
mass kg.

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
# extra speeds per model (rad/s); the compressor's bearing/seal tables span
# 418.9..1151.9 rad/s, so 800 and 1100 rad/s sample their interior
EXTRA_SPEEDS = {"compressor": [800.0, 1100.0]}
BEARING_KEYS = {
    # key: (matrix, row, col) in the element's K/C/M (x, y, z) block
    "kxx": ("K", 0, 0), "kxy": ("K", 0, 1), "kyx": ("K", 1, 0), "kyy": ("K", 1, 1),
    "cxx": ("C", 0, 0), "cxy": ("C", 0, 1), "cyx": ("C", 1, 0), "cyy": ("C", 1, 1),
    "mxx": ("M", 0, 0), "mxy": ("M", 0, 1), "myx": ("M", 1, 0), "myy": ("M", 1, 1),
    "kzz": ("K", 2, 2), "czz": ("C", 2, 2), "mzz": ("M", 2, 2),
}


def speeds_for(name):
    return sorted(SPEEDS + EXTRA_SPEEDS.get(name, []))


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


def _interpolation(elm):
    f = elm.kxx_interpolated
    n = 1 if elm.frequency is None else np.size(elm.frequency)
    if n <= 1 or len(elm.kxx) <= 1:
        return "constant"
    if type(f).__name__ == "UnivariateSpline":
        return "UnivariateSpline"
    return f"{type(f).__name__}(kind={n - 1})"


def bearing_records(rotor, speed):
    """Coefficients of every bearing/seal as ROSS evaluates them at `speed`."""
    out = []
    for elm in rotor.bearing_elements:
        mats = {"K": np.asarray(elm.K(speed), dtype=float),
                "C": np.asarray(elm.C(speed), dtype=float),
                "M": np.asarray(elm.M(speed), dtype=float)}
        rec = {
            "tag": elm.tag,
            "type": type(elm).__name__,
            "n": int(elm.n),
            "n_link": None if elm.n_link is None else int(elm.n_link),
            "interpolation": _interpolation(elm),
        }
        for key, (m, i, j) in BEARING_KEYS.items():
            v = float(mats[m][i, j])
            # consistency with the public interpolated attribute
            alt = float(np.asarray(getattr(elm, f"{key}_interpolated")(speed)))
            assert v == alt or abs(v - alt) <= 1e-12 * max(1.0, abs(v)), (elm.tag, key, v, alt)
            rec[key] = v
        out.append(rec)
    return out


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
    rec["bearings"] = bearing_records(rotor, speed)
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
            "speeds_rad_s": [float(s) for s in speeds_for(name)],
            "settings": {
                "method": "Rotor.run_modal(speed, num_modes=4*modes) (default sparse=True)",
                "mode_order": "ascending wd (ROSS ordering)",
                "bearings": "BearingElement.K/C/M(frequency=speed) (x/y/z block); ROSS interpolation: UnivariateSpline for >= 4 table points, interp1d(kind=N-1) for 2-3, constant otherwise; units N/m, N.s/m, kg",
                "whirl": "ModalResults.whirl_direction(); null = non-lateral (axial/torsional) mode; for repeated (degenerate) pairs, e.g. isotropic rotors at 0 rpm, the label is arbitrary",
            },
            "results": [],
        }
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            for s in speeds_for(name):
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
