#!/usr/bin/env python3
"""Builds the NESC check-case reference files of tests/data/nesc/ from the published data.

Source: NASA/TM-2015-218675 (NESC-RP-12-00770) check cases, data of github.com/nasa/simupy-flight
folder NESC_data/ (commit 70754e6916afc206e8c0abb386d1a9c98bf8f561), as collected under
../shared/validation/nesc/ (sim_05 cut to 10 Hz). The reference is the median of sims 04, 05
and 06 (present in every case; they agree to ~1e-3 ft), sampled at t = 0, 0.1, ..., 30 s (sim 05
interpolated linearly: its times are float32). Only the columns the tests compare are kept.

Usage: python3 scripts/nesc_reference.py ../shared/validation/nesc tests/data/nesc
"""
import csv
import os
import shutil
import sys

CASES = {
    "01": "Atmos_01_DroppedSphere",
    "02": "Atmos_02_TumblingBrickNoDamping",
    "03": "Atmos_03_TumblingBrickDamping",
    "06": "Atmos_06_DroppedSphereEllipsoidalNoWind",
    "09": "Atmos_09_EastwardCannonball",
}
COLUMNS = [
    "altitudeMsl_ft", "latitude_deg", "longitude_deg",
    "feVelocity_ft_s_X", "feVelocity_ft_s_Y", "feVelocity_ft_s_Z",
    "eulerAngle_deg_Yaw", "eulerAngle_deg_Pitch", "eulerAngle_deg_Roll",
    "bodyAngularRateWrtEi_deg_s_Roll", "bodyAngularRateWrtEi_deg_s_Pitch", "bodyAngularRateWrtEi_deg_s_Yaw",
    "speedOfSound_ft_s", "airDensity_slug_ft3", "ambientPressure_lbf_ft2", "ambientTemperature_dgR",
    "mach", "dynamicPressure_lbf_ft2", "trueAirspeed_nmi_h",
]
ANGLES = {"eulerAngle_deg_Yaw", "eulerAngle_deg_Pitch", "eulerAngle_deg_Roll"}


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    idx = {}
    for i, h in enumerate(header):
        idx.setdefault(h, i)  # sim_05 repeats a column name at the end: keep the first
    data = [[float(v) if v else float("nan") for v in r] for r in rows[1:] if r]
    return idx, data


def at(idx, data, col, t):
    ti = idx["time"]
    ci = idx.get(col)
    if ci is None:
        return None
    for a, b in zip(data, data[1:]):
        if a[ti] <= t + 1e-6 and b[ti] >= t - 1e-6:
            if abs(a[ti] - t) < 1e-6:
                return a[ci]
            if abs(b[ti] - t) < 1e-6:
                return b[ci]
            f = (t - a[ti]) / (b[ti] - a[ti])
            return a[ci] + f * (b[ci] - a[ci])
    return None


def median3(vals, angle):
    vals = [v for v in vals if v is not None]
    if not vals:
        return None
    if angle:
        # Unwrap around the first value before taking the median.
        base = vals[0]
        vals = [base + ((v - base + 180.0) % 360.0) - 180.0 for v in vals]
    vals.sort()
    return vals[len(vals) // 2] if len(vals) % 2 else 0.5 * (vals[len(vals) // 2 - 1] + vals[len(vals) // 2])


def main(src, dst):
    os.makedirs(dst, exist_ok=True)
    for case, folder in CASES.items():
        sims = []
        for s in ("04", "05_10Hz", "06"):
            sims.append(read(os.path.join(src, folder, f"Atmos_{case}_sim_{s}.csv")))
        out = os.path.join(dst, f"atmos_{case}_reference.csv")
        with open(out, "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(["time"] + COLUMNS)
            for k in range(301):
                t = round(0.1 * k, 10)
                row = [f"{t:.1f}"]
                for c in COLUMNS:
                    m = median3([at(i, d, c, t) for i, d in sims], c in ANGLES)
                    row.append("" if m is None else repr(m))
                w.writerow(row)
        print("wrote", out)
    shutil.copy(os.path.join(src, "suggested_tolerances.csv"), os.path.join(dst, "suggested_tolerances.csv"))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
