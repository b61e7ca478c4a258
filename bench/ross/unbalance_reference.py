#!/usr/bin/env python3
"""Compute ROSS unbalance-response reference results for rotordyn's tests.

Validation helper only: ROSS is NOT a dependency of rotordyn.
Run inside the ROSS virtualenv (see bench/README.md, "Setting up ROSS"):

    python bench/ross/unbalance_reference.py [--dir tests/data/ross]

Cases (models re-loaded with Rotor.load from the committed files):
    friswell_5_9_1   1e-4 kg.m at node 2, phase 0, 50 speeds linspace(0, 1000) rad/s
                     (constant bearings) -> friswell_unbalance.json
    compressor       1e-4 kg.m at node 29, phase 0, 100 speeds linspace(0, 1200) rad/s
                     -> compressor_unbalance.json, with the bearing/seal coefficients
                     ROSS evaluated at each speed (BearingElement.K/C/M(speed)), so that
                     the comparison does not depend on ROSS's spline interpolation.

Each file holds, for every recorded node, the complex amplitudes X, Y of the lateral
displacements (ROSS's forced_resp rows x_node, y_node; response q = Re(X e^{i w t})), in m:

    {"ross_version", "model", "unbalance": {"node", "magnitude_kg_m", "phase_rad"},
     "speeds_rad_s": [...],
     "nodes": [{"node": n, "x_re": [...], "x_im": [...], "y_re": [...], "y_im": [...]}],
     "coefficient_order": ["kxx", ..., "myy"],              # compressor only
     "bearings": {tag: [[kxx, ..., myy] per speed]}        # compressor only
    }
"""

import argparse
import json
import sys
import warnings
from pathlib import Path

import numpy as np
import ross as rs

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from reference import bearing_records  # noqa: E402

REPO = HERE.parents[1]
DEFAULT_DIR = REPO / "tests" / "data" / "ross"

COEFFS = ["kxx", "kxy", "kyx", "kyy", "cxx", "cxy", "cyx", "cyy", "mxx", "mxy", "myx", "myy"]

CASES = [
    # (model, output, node, magnitude, speeds, recorded nodes (None = all shaft nodes), bearings)
    ("friswell_5_9_1", "friswell_unbalance.json", 2, 1e-4, np.linspace(0.0, 1000.0, 50), None, False),
    ("compressor", "compressor_unbalance.json", 29, 1e-4, np.linspace(0.0, 1200.0, 100), [29], True),
]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dir", type=Path, default=DEFAULT_DIR)
    args = ap.parse_args()
    for name, out_name, node, mag, speeds, nodes, with_bearings in CASES:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            rotor = rs.Rotor.load(args.dir / f"{name}.toml")
            res = rotor.run_unbalance_response(node, mag, 0.0, frequency=speeds)
        resp = np.asarray(res.forced_resp)
        nd = rotor.number_dof
        if nodes is None:
            nodes = [int(n) for n in rotor.nodes]
        rec = []
        for n in nodes:
            x, y = resp[nd * n], resp[nd * n + 1]
            rec.append({"node": n,
                        "x_re": x.real.tolist(), "x_im": x.imag.tolist(),
                        "y_re": y.real.tolist(), "y_im": y.imag.tolist()})
        out = {
            "ross_version": rs.__version__,
            "model": f"{name}.toml",
            "method": "Rotor.run_unbalance_response(node, magnitude, 0.0, frequency=speeds); "
                      "rows x_n = 6n, y_n = 6n+1 of forced_resp",
            "unbalance": {"node": node, "magnitude_kg_m": mag, "phase_rad": 0.0},
            "speeds_rad_s": [float(s) for s in speeds],
            "nodes": rec,
        }
        if with_bearings:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                recs = [bearing_records(rotor, float(s)) for s in speeds]
            # compact: per bearing tag, per speed [kxx, kxy, kyx, kyy, cxx, ..., myy],
            # 12 significant digits (1e-12 relative, far below the comparison tolerance)
            out["coefficient_order"] = COEFFS
            out["bearings"] = {
                r["tag"]: [[float(f"{rec[i][k]:.12g}") for k in COEFFS] for rec in recs]
                for i, r in enumerate(recs[0])
            }
        path = args.dir / out_name
        path.write_text(json.dumps(out) + "\n")
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
