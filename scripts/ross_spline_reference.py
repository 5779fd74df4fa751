#!/usr/bin/env python3
"""Reference values of ROSS's interpolation of speed-dependent bearing coefficients.

ROSS 2.3.0 (``BearingElement._process_coefficient``) fits a coefficient tabulated at four or
more frequencies with ``scipy.interpolate.UnivariateSpline(frequency, coefficient)``: a cubic
smoothing spline (FITPACK ``curfit``) at the default smoothing ``s = m`` (the number of points)
and unit weights, extrapolated with its end polynomials. This script evaluates that spline
for a few tables and writes tests/fixtures/ross/univariate_spline.json, the oracle of
``tests/model/ross_bearing_table.rs`` (rotorfault's own port of the FITPACK algorithm).

    /tmp/rossvenv/bin/python scripts/ross_spline_reference.py   # scipy from ROSS's venv
"""

import json
import pathlib

import numpy as np
import scipy
from scipy.interpolate import UnivariateSpline

OUT = pathlib.Path(__file__).resolve().parent.parent / "tests" / "fixtures" / "ross"

# compressor_example's "Seal 1" (ROSS's tests/data), frequency in rad/s.
SEAL_W = [209.43951023931953, 418.87902047863906, 628.3185307179587, 837.7580409572781,
          1047.1975511965977, 1256.6370614359173]
TABLES = {
    "seal1_kxx": (SEAL_W, [145300000.0, 145440000.0, 145650000.0, 145880000.0, 146080000.0,
                           146210000.0]),
    "seal1_kxy": (SEAL_W, [1462300.0, 2937800.0, 4443500.0, 6003500.0, 7649100.0, 9417700.0]),
    "seal1_cxx": (SEAL_W, [74107.0, 73866.0, 73474.0, 72946.0, 72298.0, 71545.0]),
    "seal1_cxy": (SEAL_W, [-344.22, -693.67, -1053.7, -1429.8, -1827.8, -2253.2]),
    # Small values with scatter of order one: the smoothing is strong here.
    "noisy_small": ([0.0, 50.0, 120.0, 200.0, 260.0, 330.0, 400.0, 480.0],
                    [3.0, 4.2, 2.9, 5.5, 4.1, 6.3, 5.0, 7.4]),
    "four_points": ([100.0, 300.0, 500.0, 900.0], [12.0, 15.5, 14.0, 19.0]),
    "five_points": ([10.0, 20.0, 45.0, 60.0, 100.0], [1.0e6, 1.3e6, 1.2e6, 2.0e6, 2.2e6]),
    # A cubic: the least-squares polynomial already meets s (FITPACK stops with no knot).
    "cubic": ([0.0, 1.0, 2.0, 3.0, 4.0, 5.0], [1.0, 2.0, 9.0, 28.0, 65.0, 126.0]),
    "uneven_ten": (list(np.round(np.cumsum([0.0, 40, 45, 90, 30, 120, 60, 75, 150, 55]), 6)),
                   [2.0e3 * (1 + 0.3 * np.sin(0.01 * w)) for w in
                    np.cumsum([0.0, 40, 45, 90, 30, 120, 60, 75, 150, 55])]),
}


def main():
    out = {"scipy_version": scipy.__version__,
           "call": "scipy.interpolate.UnivariateSpline(x, y)  (k=3, s=len(x), ext=0)",
           "tables": {}}
    for name, (x, y) in TABLES.items():
        x = np.asarray(x, float)
        y = np.asarray(y, float)
        spl = UnivariateSpline(x, y)
        span = x[-1] - x[0]
        at = np.concatenate([np.linspace(x[0] - 0.3 * span, x[-1] + 0.3 * span, 23), x])
        out["tables"][name] = {
            "x": [float(v) for v in x],
            "y": [float(v) for v in y],
            "knots": [float(v) for v in spl.get_knots()],
            "residual": float(spl.get_residual()),
            "at": [float(v) for v in at],
            "value": [float(v) for v in spl(at)],
        }
    path = OUT / "univariate_spline.json"
    path.write_text(json.dumps(out, indent=1) + "\n")
    print("wrote", path)
    for name, t in out["tables"].items():
        print(name, "knots", len(t["knots"]), "residual", t["residual"])


if __name__ == "__main__":
    main()
