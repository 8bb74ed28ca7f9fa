#!/usr/bin/python3
"""Where the near-bed flow and the grain flux peak relative to the crest, in the moving frame.

    validation/bed_phase.py TABLE.csv [ANALYSIS_DIR]

With ANALYSIS_DIR (the output of `sandflow analyze bedforms`) it first writes TABLE.csv from
ANALYSIS_DIR/moving_frame.csv: per column X of the frame that moves with the bedform, the bed
eta (where the frame's solid fraction falls through 0.1, the paper's threshold), the grain flux
summed over the column, and the fluid velocity u_f at 0.5, 1 and 2 d_p above eta. Then it prints,
for the box's first mode (wavelength L_x), each quantity's amplitude and its phase lead over the
bed: a positive lead of phi degrees puts the maximum phi / 360 L_x upstream of the crest.

Exner's equation (1 - n) d eta / dt = -d q / dx makes the mode grow when the flux peaks upstream
of the crest (lead > 0) and decay when it peaks downstream; the part of the flux in phase with
the bed moves it at c = q_k / ((1 - n) eta_k).
"""
import csv
import math
import sys

import numpy as np

D_P = 0.5e-3
HEIGHTS = (0.5, 1.0, 2.0)


def write_table(analysis, out):
    with open(f"{analysis}/moving_frame_meta.csv") as f:
        meta = next(csv.DictReader(f))
    nx, ny = int(meta["nx"]), int(meta["ny"])
    with open(f"{analysis}/moving_frame.csv") as f:
        rows = list(csv.DictReader(f))
    grid = lambda key: np.array([float(r[key]) for r in rows]).reshape(nx, ny)
    x, eps, uf, flux = grid("X")[:, 0], grid("eps_s"), grid("u_f"), grid("flux_x")
    yc = 0.5 * (grid("y_lo") + grid("y_hi"))
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["X_over_d", "eta_over_d", "column_flux_m2_per_s"] + [f"u_f_at_eta_plus_{h:g}d" for h in HEIGHTS])
        for i in range(nx):
            j = ny - 2
            while j > 0 and eps[i, j] < 0.1:
                j -= 1
            eta = yc[i, j] + (0.1 - eps[i, j]) / (eps[i, j + 1] - eps[i, j]) * (yc[i, j + 1] - yc[i, j])
            dy = yc[i, 1] - yc[i, 0]
            u = [np.interp(eta + h * D_P, yc[i], uf[i]) for h in HEIGHTS]
            w.writerow([f"{x[i] / D_P:.3f}", f"{eta / D_P:.4f}", f"{flux[i].sum() * dy:.6g}"] + [f"{v:.6g}" for v in u])


def main(table, analysis=None):
    if analysis:
        write_table(analysis, table)
    with open(table) as f:
        rows = list(csv.DictReader(f))
    col = lambda key: np.array([float(r[key]) for r in rows])
    x = col("X_over_d")
    length = len(x) * (x[1] - x[0])
    wave = np.exp(-2j * math.pi * x / length) * 2 / len(x)
    eta_k = np.sum(col("eta_over_d") * wave)
    print(f"first mode (L = {length:.0f} d_p): bed amplitude {abs(eta_k):.3f} d_p")
    for key in rows[0]:
        if key in ("X_over_d", "eta_over_d"):
            continue
        v = col(key)
        f_k = np.sum(v * wave)
        lead = math.degrees(np.angle(f_k / eta_k))
        print(f"  {key:26s} mean {v.mean():.4g}  amplitude {abs(f_k):.4g} ({abs(f_k) / v.mean():.3f} of the mean)"
              f"  lead over the bed {lead:+.1f} deg = {lead / 360 * length:+.1f} d_p")


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    main(*sys.argv[1:])
