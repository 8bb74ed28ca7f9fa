#!/usr/bin/python3
"""Where and how the velocity of a channel run grows, snapshot by snapshot.

    growth_rows.py RUN_DIR [DT]

For each snapshot of RUN_DIR/snapshots (cell-centred velocity, nu_t), one line:
- the largest cell CFL number |u| dt/dx + |v| dt/dy + |w| dt/dz for the step DT (default: the
  [fluid] dt of the run's config), its cell row j and height y, the velocity there and the
  largest wall-normal term |v| dt/dy of any cell with its y;
- the row of the largest rms of u' (about the row mean: the streaks) with its y, and the
  row-mean nu_t/nu there;
- the largest rms of v of any row and the largest |v|.
What it answers: which row and which component grow first, whether the CFL number comes from
the fastest flow or from the wall-normal velocity in fine rows, and the model's nu_t there.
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
nu = cfg["fluid"]["nu"]
print(f"# {run}: CFL numbers for dt = {dt:g} s; y in mm, velocities in m/s")
for path in sorted(glob.glob(str(run / "snapshots/fluid_*.h5"))):
    with h5py.File(path) as f:
        t = float(f.attrs["time"])
        vel = f["velocity"][...]  # (z, y, x, 3)
        nut = f["nu_t"][...]
        xf, yf, zf = f["x_faces"][...], f["y_faces"][...], f["z_faces"][...]
    dx, dz, dy = xf[1] - xf[0], zf[1] - zf[0], np.diff(yf)[None, :, None]
    yc = 0.5 * (yf[1:] + yf[:-1]) * 1e3
    u, v, w = vel[..., 0], vel[..., 1], vel[..., 2]
    cy = np.abs(v) / dy * dt
    cfl = np.abs(u) / dx * dt + cy + np.abs(w) / dz * dt
    k, j, i = np.unravel_index(np.argmax(cfl), cfl.shape)
    jy = np.unravel_index(np.argmax(cy), cy.shape)[1]
    up = u - u.mean(axis=(0, 2), keepdims=True)
    ru = np.sqrt((up**2).mean(axis=(0, 2)))
    ju = int(np.argmax(ru))
    rv = np.sqrt((v**2).mean(axis=(0, 2)))
    print(f"t {t:6.3f}  CFL {cfl.max():.2f} row {j} y {yc[j]:.2f} (u {u[k, j, i]:.3f} v {v[k, j, i]:+.3f} "
          f"w {w[k, j, i]:+.3f}); |v|dt/dy {cy.max():.2f} y {yc[jy]:.2f} | rms u' {ru[ju]:.4f} y {yc[ju]:.2f} "
          f"nu_t/nu {nut[:, ju].mean() / nu:.3f} | rms v {rv.max():.4f} max |v| {np.abs(v).max():.3f}")
