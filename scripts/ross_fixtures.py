#!/usr/bin/env python3
"""Regenerate the ROSS fixtures of tests/model/ross_import.rs and docs/validation.md.

Needs a real ROSS from PyPI, pinned (the fixtures are committed, so CI does not need ROSS):

    python3 -m venv /tmp/rossvenv
    /tmp/rossvenv/bin/pip install ross-rotordynamics==2.3.0 plotly==5.24.1
    /tmp/rossvenv/bin/python scripts/ross_fixtures.py [NAME ...]

(plotly 6+ removed a trace type ROSS 2.3.0's theme still names, so plotly is pinned too.)

For each rotor it writes tests/fixtures/ross/NAME.toml (ROSS's own ``Rotor.save()``) and
NAME.json: ROSS's damped natural frequencies ``wd`` (Hz) and log decrements of the lowest
modes at several speeds (r/min), from ``Rotor.run_modal(speed)``, lateral modes only (ROSS
classifies each mode as lateral, axial or torsional; rotorfault models the lateral DOF).
"""

import json
import pathlib
import sys

import numpy as np
import ross as rs

ROSS_VERSION = "2.3.0"
OUT = pathlib.Path(__file__).resolve().parent.parent / "tests" / "fixtures" / "ross"
SPEEDS_RPM = [0.0, 1000.0, 3000.0, 6000.0, 10000.0]
N_MODES = 6


def hollow_cross_coupled():
    """A second rotor built with ROSS's API: hollow and solid sections, two materials,
    Euler-Bernoulli and Timoshenko elements, a disk off-centre and cross-coupled, damped,
    anisotropic bearings."""
    steel = rs.Material(name="Steel", rho=7810, E=211e9, G_s=81.2e9)
    alu = rs.Material(name="Alu", rho=2700, E=70e9, G_s=26e9)
    shaft = []
    for i in range(8):
        hollow = i in (2, 3, 4)
        shaft.append(
            rs.ShaftElement(
                L=0.12,
                idl=0.02 if hollow else 0.0,
                odl=0.06 if hollow else 0.045,
                material=alu if i == 6 else steel,
                n=i,
                shear_effects=i != 7,
                rotary_inertia=True,
                gyroscopic=True,
            )
        )
    disks = [
        rs.DiskElement(n=3, m=18.0, Id=0.09, Ip=0.17),
        rs.DiskElement(n=6, m=6.0, Id=0.02, Ip=0.035),
    ]
    bearings = [
        rs.BearingElement(n=0, kxx=2e7, kyy=1.2e7, kxy=3e6, kyx=-3e6, cxx=800.0, cyy=600.0),
        rs.BearingElement(n=8, kxx=1.5e7, kyy=1e7, kxy=1e6, kyx=-2e6, cxx=500.0, cyy=500.0,
                          cxy=50.0, cyx=-50.0),
    ]
    return rs.Rotor(shaft, disks, bearings)


def speed_dependent():
    """ROSS's rotor_example shaft and disks on fluid-film-like bearings whose coefficients are
    tabulated over frequency (ROSS interpolates them with a spline; seven points)."""
    base = rs.rotor_example()
    w = np.linspace(0.0, 1200.0, 7)  # rad/s
    s = w / 1200.0
    bearings = [
        rs.BearingElement(
            n=n,
            frequency=w,
            kxx=1.0e6 * (1.0 + 1.5 * s + 0.4 * s**2) * f,
            kyy=0.8e6 * (1.0 + 2.0 * s) * f,
            kxy=2.0e5 * s * f,
            kyx=-3.0e5 * s * f,
            cxx=2.0e3 * (1.0 - 0.4 * s) * f,
            cyy=2.5e3 * (1.0 - 0.3 * s) * f,
        )
        for n, f in [(0, 1.0), (6, 1.2)]
    ]
    return rs.Rotor(base.shaft_elements, base.disk_elements, bearings)


def modal_table(rotor):
    speeds = []
    for rpm in SPEEDS_RPM:
        m = rotor.run_modal(speed=rpm * np.pi / 30.0, num_modes=2 * N_MODES + 8)
        wd = np.asarray(m.wd) / (2 * np.pi)
        ld = np.asarray(m.log_dec)
        # ROSS 2.x elements have 6 DOF per node; rotorfault's 4 lateral DOF have no axial or
        # torsional modes, so those (ROSS's own classification) are left out.
        lateral = np.array([sh.mode_type == "Lateral" for sh in m.shapes])
        keep = (wd > 1e-6) & lateral
        speeds.append(
            {
                "speed_rpm": rpm,
                "frequency_hz": [float(x) for x in wd[keep][:N_MODES]],
                "log_decrement": [float(x) for x in ld[keep][:N_MODES]],
            }
        )
    return speeds


def main():
    if rs.__version__ != ROSS_VERSION:
        sys.exit(f"ROSS {ROSS_VERSION} expected, found {rs.__version__}")
    OUT.mkdir(parents=True, exist_ok=True)
    rotors = {
        "rotor_example": rs.rotor_example(),
        "hollow_cross_coupled": hollow_cross_coupled(),
        "speed_dependent": speed_dependent(),
        # Layered spans (a steel core and a 1-psi sleeve on the same element number) and
        # seals tabulated over frequency.
        "compressor_example": rs.compressor_example(),
    }
    only = sys.argv[1:]  # regenerate only these rotors (all without arguments)
    for name, rotor in rotors.items():
        if only and name not in only:
            continue
        path = OUT / f"{name}.toml"
        rotor.save(path)
        again = rs.Rotor.load(path)  # what a user's file gives back
        data = {
            "ross_version": rs.__version__,
            "rotor": name,
            "source": "ross.Rotor.run_modal(speed): wd/(2 pi) and log_dec of the lowest lateral modes",
            "speeds": modal_table(again),
        }
        (OUT / f"{name}.json").write_text(json.dumps(data, indent=2) + "\n")
        print(f"wrote {path} and {name}.json")


if __name__ == "__main__":
    main()
