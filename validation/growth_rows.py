#!/usr/bin/python3
"""Where the velocity of a channel run grows: per snapshot, the cell rows (y) with the largest
fluctuations, and the cell of the largest local CFL number.

    growth_rows.py RUN_DIR [DT] [ROWS]

For each snapshot of RUN_DIR/snapshots (cell-centred velocity, nu_t): the time, the largest
cell CFL number |u| dt/dx + |v| dt/dy + |w| dt/dz with its (i, j, k) and y, and the ROWS rows
(default 4) of the largest max |v|, each with the rms of u' (about the row mean), v and w, the
max |v| and |w|, and the row mean and max of nu_t. DT defaults to the [fluid] dt of the run's
config. What it answers: which row and which component grow first, and the model's nu_t there.
"""
import glob
import sys
import tomllib
from pathlib import Path

import h5py
import numpy as np

run = Path(sys.argv[1])
cfg = tomllib.loads((run / "config.toml").read_text())
dt = float(sys.argv[2]) if len(sys.argv) > 2 else cfg["fluid"]["dt"]
nrows = int(sys.argv[3]) if len(sys.argv) > 3 else 4
nu = cfg["fluid"]["nu"]
for path in sorted(glob.glob(str(run / "snapshots/fluid_*.h5"))):
    with h5py.File(path) as f:
        t = float(f.attrs["time"])
        vel = f["velocity"][...]  # (z, y, x, 3)
        nut = f["nu_t"][...]
        xf, yf, zf = f["x_faces"][...], f["y_faces"][...], f["z_faces"][...]
    dx, dz, dy = xf[1] - xf[0], zf[1] - zf[0], np.diff(yf)
    yc = 0.5 * (yf[1:] + yf[:-1])
    u, v, w = vel[..., 0], vel[..., 1], vel[..., 2]
    cfl = (np.abs(u) / dx + np.abs(v) / dy[None, :, None] + np.abs(w) / dz) * dt
    k, j, i = np.unravel_index(np.argmax(cfl), cfl.shape)
    up = u - u.mean(axis=(0, 2), keepdims=True)
    rms = lambda a: np.sqrt((a**2).mean(axis=(0, 2)))
    vmax = np.abs(v).max(axis=(0, 2))
    print(f"t {t:6.3f}  CFL {cfl.max():.3f} at i {i} j {j} k {k} (y {yc[j] * 1e3:.3f} mm, "
          f"u {u[k, j, i]:.3f} v {v[k, j, i]:.3f} w {w[k, j, i]:.3f} m/s, nu_t/nu {nut[k, j, i] / nu:.3f})")
    for jj in np.argsort(vmax)[::-1][:nrows]:
        print(f"    j {jj:3d} y {yc[jj] * 1e3:6.3f} mm  rms u' {rms(up)[jj]:.4f} v {rms(v)[jj]:.4f} "
              f"w {rms(w)[jj]:.4f}  max |v| {vmax[jj]:.4f} |w| {np.abs(w).max(axis=(0, 2))[jj]:.4f}  "
              f"nu_t/nu mean {nut[:, jj].mean() / nu:.3f} max {nut[:, jj].max() / nu:.3f}")
