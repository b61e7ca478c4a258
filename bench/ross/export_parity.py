#!/usr/bin/env python3
"""ROSS-parity reference rotors from ROSS 2.3.0's own test suite (issue 15).

Validation helper only: ROSS is NOT a dependency of rotordyn. Run inside the ROSS
virtualenv (see bench/README.md):

    python bench/ross/export_parity.py [--outdir tests/data/ross]

Writes, each saved with Rotor.save, and parity_reference.json with ROSS's results:
    conical_rigid.toml   4 conical elements on 1e20 N/m supports (test_rotor_conical_frequencies)
    axial_force.toml     Friswell 5.9.1-like rotor, every element under 100 kN (test_axial_force)
    torque.toml          the same rotor, every element under 100 kN·m (test_torque)
    table_2x.toml        a bearing with a speed table (ROSS 2.x keys: frequency = rotor speed)
"""

import argparse
import json
from pathlib import Path

import numpy as np
import ross as rs
from ross.units import Q_

REPO = Path(__file__).resolve().parents[2]
STEEL = rs.Material("steel", E=211e9, G_s=81.2e9, rho=7810)


def conical():
    n, total, odl, odr = 4, 0.5, 0.1, 0.01
    dd = (odl - odr) / n
    shaft = [
        rs.ShaftElement(n=i, idl=0.0, odl=odl - i * dd, idr=0.0, odr=odl - (i + 1) * dd,
                        material=STEEL, L=total / n)
        for i in range(n)
    ]
    bearings = [rs.BearingElement(n=0, kxx=1e20, kyy=1e20, cxx=0),
                rs.BearingElement(n=n, kxx=1e20, kyy=1e20, cxx=0)]
    return rs.Rotor(shaft_elements=shaft, bearing_elements=bearings)


def loaded(**load):
    shaft = [rs.ShaftElement(L=0.25, idl=0, odl=0.05, material=STEEL, **load) for _ in range(6)]
    disks = [
        rs.DiskElement.from_geometry(n=2, material=STEEL, width=0.07, i_d=0.05, o_d=0.28),
        rs.DiskElement.from_geometry(n=4, material=STEEL, width=0.07, i_d=0.05, o_d=0.35),
    ]
    bearings = [rs.BearingElement(n=0, kxx=1e6, cxx=0), rs.BearingElement(n=6, kxx=1e6, cxx=0)]
    return rs.Rotor(shaft_elements=shaft, disk_elements=disks, bearing_elements=bearings)


def table():
    shaft = [rs.ShaftElement(L=0.25, idl=0, odl=0.05, material=STEEL) for _ in range(6)]
    disks = [rs.DiskElement.from_geometry(n=3, material=STEEL, width=0.07, i_d=0.05, o_d=0.3)]
    w = [314.0, 400.0, 500.0, 600.0]
    b0 = rs.BearingElement(n=0, kxx=[2.0e6, 1.5e6, 1.2e6, 1.0e6], kyy=[2.5e6, 2.0e6, 1.6e6, 1.4e6],
                           cxx=[500.0, 450.0, 400.0, 380.0], frequency=w)
    b1 = rs.BearingElement(n=6, kxx=1e6, cxx=0)
    return rs.Rotor(shaft_elements=shaft, disk_elements=disks, bearing_elements=[b0, b1])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--outdir", default=str(REPO / "tests" / "data" / "ross"))
    out = Path(ap.parse_args().outdir)
    ref = {"ross_version": rs.__version__}
    c = conical()
    c.save(out / "conical_rigid.toml")
    m = c.run_modal(speed=0)
    ref["conical_rigid"] = {"speed_rad_s": 0.0, "wn": list(np.asarray(m.wn)[:6])}
    w = Q_(4000, "RPM").to("rad/s").m
    for name, load in [("axial_force", {"axial_force": 100e3}), ("torque", {"torque": 100e3}),
                       ("unloaded", {})]:
        r = loaded(**load)
        if name != "unloaded":
            r.save(out / f"{name}.toml")
        m = r.run_modal(w)
        ref[name] = {"speed_rad_s": w, "wd": list(np.asarray(m.wd)[:6]),
                     "wn": list(np.asarray(m.wn)[:6])}
    t = table()
    t.save(out / "table_2x.toml")
    m = t.run_modal(400.0)
    ref["table_2x"] = {"speed_rad_s": 400.0, "wn": list(np.asarray(m.wn)[:6])}
    (out / "parity_reference.json").write_text(json.dumps(ref, indent=1) + "\n")


if __name__ == "__main__":
    main()
