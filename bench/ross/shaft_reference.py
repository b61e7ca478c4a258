#!/usr/bin/env python3
"""Shaft-element reference data from ROSS (shear coefficients, element matrices).

Validation helper only: ROSS is NOT a dependency of rotordyn.
Run inside the ROSS virtualenv (see bench/README.md, "Setting up ROSS"):

    python bench/ross/shaft_reference.py [--dir tests/data/ross]

Writes three files to --dir:

shear_coefficients.json
    For every combination of shear method ("cowper", "hutchinson"), inner/outer
    diameter ratio idl/odl and Poisson ratio nu, a ross.ShaftElement is built
    (cylindrical, L, odl fixed; material from E and G_s = E / (2 (1 + nu)))
    and its public attributes are recorded:
        kappa  ShaftElement.kappa  shear coefficient
        phi    ShaftElement.phi    shear factor 12 E Ie / (G_s kappa A L^2)
    together with the inputs (L, idl, odl, E, G_s, rho, material Poisson as
    derived by ross.Material) and the section properties A, Ie used in phi.

conical_element.json
    ShaftElement "Shaft Element 2" of features.toml (hollow, tapered), as
    re-loaded with Rotor.load: geometry, material, flags, kappa, phi and the
    element matrices M(), K(), G(), C() (12 x 12).

uniform_element.json
    The same for a solid cylindrical Timoshenko element
    L=0.25, D=0.05, E=211e9, G_s=81.2e9, rho=7810 (Cowper shear).

Element matrices are in ROSS's 6-DOF-per-node ordering, given in "dof_order"
(ShaftElement.dof_mapping()): x_0, y_0, z_0, alpha_0, beta_0, theta_0, x_1,
..., theta_1 (alpha = rotation about x, beta = rotation about y, theta =
torsion about the axial z axis). Matrices are row-major lists of rows. Units:
SI (m, kg, N/m, N.s/m); G() is the gyroscopic matrix per unit speed (kg.m^2),
so the element's gyroscopic contribution is speed * G().
"""

import argparse
import json
import warnings
from pathlib import Path

import numpy as np
import ross as rs

REPO = Path(__file__).resolve().parents[2]
DEFAULT_DIR = REPO / "tests" / "data" / "ross"

METHODS = ["cowper", "hutchinson"]
RATIOS = [0.0, 0.3, 0.6, 0.9]  # idl / odl
POISSON = [0.25, 0.3, 0.33]
E = 211e9
RHO = 7810.0
L_SHEAR = 0.25
ODL_SHEAR = 0.05


def _f(x):
    return float(x)


def _mat(a):
    return [[float(v) for v in row] for row in np.asarray(a, dtype=float)]


def shear_table():
    rows = []
    for method in METHODS:
        for nu in POISSON:
            G_s = E / (2.0 * (1.0 + nu))
            mat = rs.Material(name=f"nu_{nu}", rho=RHO, E=E, G_s=G_s)
            for ratio in RATIOS:
                idl = ratio * ODL_SHEAR
                el = rs.ShaftElement(L=L_SHEAR, idl=idl, odl=ODL_SHEAR, material=mat,
                                     shear_effects=True, rotary_inertia=True,
                                     gyroscopic=True, shear_method_calc=method)
                rows.append({
                    "method": method,
                    "nu": nu,
                    "poisson": _f(mat.Poisson),
                    "ratio": ratio,
                    "L": _f(el.L), "idl": _f(el.idl), "odl": _f(el.odl),
                    "E": _f(mat.E), "G_s": _f(mat.G_s), "rho": _f(mat.rho),
                    "A": _f(el.A), "Ie": _f(el.Ie),
                    "kappa": _f(el.kappa),
                    "phi": _f(el.phi),
                })
    return {
        "ross_version": rs.__version__,
        "description": "ross.ShaftElement(L, idl, odl, material=Material(E, G_s, rho), "
                       "shear_method_calc=method).kappa and .phi; cylindrical elements",
        "attributes": {"kappa": "ShaftElement.kappa", "phi": "ShaftElement.phi",
                       "poisson": "Material.Poisson = E / (2 G_s) - 1"},
        "phi_definition": "12 E Ie / (G_s kappa A L^2)",
        "methods": METHODS, "ratios": RATIOS, "nu": POISSON,
        "entries": rows,
    }


def element_record(el, source):
    dof = el.dof_mapping()
    order = [k for k, _ in sorted(dof.items(), key=lambda kv: kv[1])]
    mat = el.material
    return {
        "ross_version": rs.__version__,
        "source": source,
        "tag": el.tag,
        "n": None if el.n is None else int(el.n),
        "L": _f(el.L), "idl": _f(el.idl), "odl": _f(el.odl), "idr": _f(el.idr), "odr": _f(el.odr),
        "material": {"name": mat.name, "E": _f(mat.E), "G_s": _f(mat.G_s),
                     "rho": _f(mat.rho), "poisson": _f(mat.Poisson)},
        "shear_effects": bool(el.shear_effects),
        "rotary_inertia": bool(el.rotary_inertia),
        "gyroscopic": bool(el.gyroscopic),
        "shear_method_calc": el.shear_method_calc,
        "alpha": _f(el.alpha), "beta": _f(el.beta),
        "axial_force": _f(el.axial_force), "torque": _f(el.torque),
        "kappa": _f(el.kappa) if hasattr(el, "kappa") else None,
        "phi": _f(el.phi),
        "A": _f(el.A), "Ie": _f(el.Ie), "A_l": _f(el.A_l), "A_r": _f(el.A_r),
        "Ie_l": _f(el.Ie_l), "Ie_r": _f(el.Ie_r),
        "m": _f(el.m), "beam_cg": _f(el.beam_cg),
        "number_dof_per_node": 6,
        "dof_order": order,
        "matrix_layout": "row-major list of rows, indices follow dof_order",
        "M": _mat(el.M()),
        "K": _mat(el.K()),
        "G": _mat(el.G()),
        "C": _mat(el.C()),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--dir", type=Path, default=DEFAULT_DIR)
    args = ap.parse_args()

    dst = args.dir / "shear_coefficients.json"
    tab = shear_table()
    dst.write_text(json.dumps(tab, indent=1) + "\n")
    print(f"wrote {dst} ({len(tab['entries'])} entries)")

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        rotor = rs.Rotor.load(args.dir / "features.toml")
    conical = [e for e in rotor.shaft_elements if e.tag == "Shaft Element 2"]
    assert len(conical) == 1, [e.tag for e in rotor.shaft_elements]
    rec = element_record(conical[0], "features.toml, Shaft Element 2 (Rotor.load)")
    dst = args.dir / "conical_element.json"
    dst.write_text(json.dumps(rec, indent=1) + "\n")
    print(f"wrote {dst} (kappa={rec['kappa']:.12g}, phi={rec['phi']:.12g})")

    steel = rs.Material(name="Steel", rho=7810.0, E=211e9, G_s=81.2e9)
    uni = rs.ShaftElement(L=0.25, idl=0.0, odl=0.05, material=steel, shear_effects=True,
                          rotary_inertia=True, gyroscopic=True, shear_method_calc="cowper")
    rec = element_record(uni, "ShaftElement(L=0.25, idl=0, odl=0.05, Material(rho=7810, E=211e9, G_s=81.2e9))")
    dst = args.dir / "uniform_element.json"
    dst.write_text(json.dumps(rec, indent=1) + "\n")
    print(f"wrote {dst} (kappa={rec['kappa']:.12g}, phi={rec['phi']:.12g})")


if __name__ == "__main__":
    main()
