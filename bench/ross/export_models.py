#!/usr/bin/env python3
"""Build reference rotor models with ROSS and save them as ROSS TOML files.

Validation/benchmark helper only: ROSS is NOT a dependency of rotordyn.
Run inside the ROSS virtualenv (see bench/README.md, "Setting up ROSS"):

    python bench/ross/export_models.py [--outdir tests/data/ross]

Writes:
    friswell_5_9_1.toml            Friswell et al. (2010) example 5.9.1
    compressor.toml                rs.compressor_example()
    rotor_example.toml             rs.rotor_example()
    rotor_example_with_damping.toml rs.rotor_example_with_damping() (if present)
    features.toml                  small rotor exercising many element kinds
"""

import argparse
import warnings
from pathlib import Path

import numpy as np
import ross as rs

REPO = Path(__file__).resolve().parents[2]
DEFAULT_OUT = REPO / "tests" / "data" / "ross"


def friswell_5_9_1():
    """Friswell, Penny, Garvey & Lees (2010), Dynamics of Rotating Machines, ex. 5.9.1.

    Solid steel shaft, 1.5 m long, 50 mm diameter, six 0.25 m Timoshenko
    elements; rigid disks at nodes 2 and 4; isotropic undamped bearings at
    the ends.
    """
    steel = rs.Material(name="Steel_Friswell", rho=7810.0, E=211e9, G_s=81.2e9)
    shaft = [
        rs.ShaftElement(
            L=0.25,
            idl=0.0,
            odl=0.05,
            material=steel,
            shear_effects=True,
            rotary_inertia=True,
            gyroscopic=True,
        )
        for _ in range(6)
    ]
    disks = [
        rs.DiskElement.from_geometry(n=2, material=steel, width=0.07, i_d=0.05, o_d=0.28),
        rs.DiskElement.from_geometry(n=4, material=steel, width=0.07, i_d=0.05, o_d=0.35),
    ]
    bearings = [
        rs.BearingElement(n=0, kxx=1e6, kyy=1e6, cxx=0.0, cyy=0.0),
        rs.BearingElement(n=6, kxx=1e6, kyy=1e6, cxx=0.0, cyy=0.0),
    ]
    return rs.Rotor(shaft, disks, bearings)


def features():
    """Small rotor exercising element features the rotordyn reader must handle.

    - hollow cylindrical shaft elements
    - one conical (tapered) element with idl/odl != idr/odr
    - an element using the Hutchinson shear coefficient and proportional damping
    - a rigid disk (from geometry) and one given by m/Id/Ip
    - a BearingElement with frequency-dependent, anisotropic, cross-coupled
      coefficients tabulated at 3 frequencies
    - a SealElement (constant coefficients, cross-coupled stiffness)
    - a bearing linking a shaft node to an extra (support) node, which carries a
      PointMass and is grounded through a second bearing
    """
    steel = rs.Material(name="Steel", rho=7810.0, E=211e9, G_s=81.2e9)
    alu = rs.Material(name="Aluminium", rho=2700.0, E=70e9, Poisson=0.33)

    shaft = [
        # 0: solid
        rs.ShaftElement(L=0.20, idl=0.0, odl=0.06, material=steel),
        # 1: hollow
        rs.ShaftElement(L=0.20, idl=0.03, odl=0.08, material=steel),
        # 2: conical hollow -> taper outer and inner
        rs.ShaftElement(L=0.25, idl=0.03, odl=0.08, idr=0.02, odr=0.05, material=steel),
        # 3: solid, other material, Hutchinson shear, proportional damping
        rs.ShaftElement(
            L=0.20,
            idl=0.0,
            odl=0.05,
            material=alu,
            shear_method_calc="hutchinson",
            alpha=1.5,
            beta=2e-5,
        ),
        # 4: Euler-Bernoulli (no shear, no rotary inertia)
        rs.ShaftElement(
            L=0.15,
            idl=0.0,
            odl=0.05,
            material=steel,
            shear_effects=False,
            rotary_inertia=False,
        ),
    ]
    disks = [
        rs.DiskElement.from_geometry(n=1, material=steel, width=0.05, i_d=0.08, o_d=0.30),
        rs.DiskElement(n=4, m=8.0, Id=0.02, Ip=0.035, tag="Impeller"),
    ]
    freq = [0.0, 500.0, 1000.0]  # rad/s
    brg0 = rs.BearingElement(
        n=0,
        kxx=[1.0e7, 1.5e7, 2.0e7],
        kyy=[1.2e7, 1.8e7, 2.6e7],
        kxy=[0.0, 2.0e6, 5.0e6],
        kyx=[0.0, -3.0e6, -7.0e6],
        cxx=[1.0e3, 1.5e3, 1.8e3],
        cyy=[1.2e3, 1.6e3, 2.1e3],
        frequency=freq,
        tag="Bearing0",
    )
    # linked bearing: shaft node 5 -> support node 6 (first node after the shaft)
    brg1 = rs.BearingElement(n=5, n_link=6, kxx=5e7, kyy=5e7, cxx=500.0, tag="Bearing1")
    support = rs.BearingElement(n=6, kxx=1e8, kyy=1e8, cxx=2e3, tag="Support", scale_factor=0.5)
    seal = rs.SealElement(
        n=3, kxx=2e5, kyy=2e5, kxy=8e4, kyx=-8e4, cxx=50.0, cyy=50.0, tag="Seal0"
    )
    pm = rs.PointMass(n=6, m=15.0, tag="SupportMass")
    return rs.Rotor(shaft, disks, [brg0, brg1, support, seal], [pm])


def save(rotor, path):
    path = Path(path)
    if path.exists():
        path.unlink()  # Rotor.save merges into an existing file
    rotor.save(path)
    print(f"wrote {path} ({path.stat().st_size} bytes, ndof={rotor.ndof})")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--outdir", type=Path, default=DEFAULT_OUT)
    args = ap.parse_args()
    args.outdir.mkdir(parents=True, exist_ok=True)
    print(f"ROSS {rs.__version__}")

    with warnings.catch_warnings():
        # compressor_example() is loaded from a file made by an older ROSS
        warnings.simplefilter("ignore", UserWarning)
        models = {
            "friswell_5_9_1": friswell_5_9_1(),
            "compressor": rs.compressor_example(),
            "rotor_example": rs.rotor_example(),
            "features": features(),
        }
        if hasattr(rs, "rotor_example_with_damping"):
            models["rotor_example_with_damping"] = rs.rotor_example_with_damping()
        else:
            print("rs.rotor_example_with_damping() not available in this ROSS; skipped")

    for name, rotor in models.items():
        save(rotor, args.outdir / f"{name}.toml")


if __name__ == "__main__":
    main()
