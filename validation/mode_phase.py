#!/usr/bin/python3
"""Where the near-bed flow and the grain flux peak relative to each crest of a seeded bed, mode by
mode, from a run's snapshots (the per-wavelength counterpart of validation/bed_phase.py).

    validation/mode_phase.py RUN_DIR OUT.csv T0 T1 [MODES]

T0, T1: absolute times [s] of the snapshots used; MODES: comma-separated mode numbers k
(wavelength L_x / k; default 1,2,3,4,5,6). For each snapshot in [T0, T1]:
- the bed eta(x): the eps_s = 0.1 level searched from the top of each (x, z) column of the fluid
  snapshot, interpolated linearly, averaged over z (as bed_surface.csv has it);
- the z-averaged streamwise fluid velocity at 0.5, 1 and 2 d_p above eta(x);
- the grain flux q(x) = sum V_p u_p / (dx L_z) of the mobile grains of the particle snapshot of
  the same index, in the fluid's x cells [m^2/s].
Of each quantity f, per mode k: the complex ratio f_k / h_k to the bed's mode (both
(2/N) sum f e^(-2 pi i k x / L_x)), averaged over the snapshots. Its argument is the lead over the
crest (positive: the maximum lies upstream of the crest, by lead / 360 of the wavelength).
Exner's equation (1 - n) d eta / dt = -d q / dx then gives each mode's growth rate and celerity
from the flux alone, sigma = kappa |q_k / h_k| sin(lead_q) / (1 - n) and
c = |q_k / h_k| cos(lead_q) / (1 - n), with n = 0.4, to set beside `analyze modes`' fits of the bed.
The flux lags the near-bed flow by the saturation length's phase, tan(lead_u - lead_q) =
kappa L_sat (a flux relaxing towards its local saturated value over L_sat), which the table gives too.
"""
import csv
import glob
import math
import os
import sys

import h5py
import numpy as np

HEIGHTS = (0.5, 1.0, 2.0)
POROSITY = 0.4


def bed_and_velocity(path, d):
    with h5py.File(path) as f:
        eps = f["eps_s"][:]          # (nz, ny, nx)
        u = f["velocity"][..., 0]
        yf = f["y_faces"][:]
        xf = f["x_faces"][:]
        zf = f["z_faces"][:]
        t = float(f.attrs["time"])
    if eps.max() < 0.1:  # written before the grains reached the grid (a run's first snapshot)
        return t, None, None, None, None
    yc = 0.5 * (yf[1:] + yf[:-1])
    nz, ny, nx = eps.shape
    eta = np.zeros(nx)
    for i in range(nx):
        for k in range(nz):
            col = eps[k, :, i]
            j = ny - 2
            while j > 0 and col[j] < 0.1:
                j -= 1
            e = yc[j] + (0.1 - col[j]) / (col[j + 1] - col[j]) * (yc[j + 1] - yc[j]) if col[j] >= 0.1 else yf[0]
            eta[i] += e / nz
    um = u.mean(axis=0)              # (ny, nx)
    vel = {h: np.array([np.interp(eta[i] + h * d, yc, um[:, i]) for i in range(nx)]) for h in HEIGHTS}
    return t, xf, zf[-1] - zf[0], eta, vel


def grain_flux(path, xf, lz):
    with h5py.File(path) as f:
        mobile = f["kind"][:] == 0
        x = f["position"][:, 0][mobile]
        u = f["velocity"][:, 0][mobile]
        r = f["radius"][:][mobile]
    vol = 4.0 / 3.0 * math.pi * r ** 3
    q, _ = np.histogram(np.mod(x, xf[-1] - xf[0]) + xf[0], bins=xf, weights=vol * u)
    return q / ((xf[1] - xf[0]) * lz)


def main(run, out, t0, t1, modes="1,2,3,4,5,6"):
    t0, t1 = float(t0), float(t1)
    ks = [int(k) for k in modes.split(",")]
    with open(os.path.join(run, "config.toml")) as f:
        d = next(float(l.split("=")[1].split("#")[0]) for l in f
                 if l.strip().startswith("diameter"))
    ratios = {}  # (name, k) -> list of f_k / h_k
    bed_amp = {k: [] for k in ks}
    used = []
    for fluid in sorted(glob.glob(os.path.join(run, "snapshots", "fluid_*.h5"))):
        t, xf, lz, eta, vel = bed_and_velocity(fluid, d)
        if eta is None or not (t0 - 1e-9 <= t <= t1 + 1e-9):
            continue
        grains = fluid.replace("fluid_", "particles_")
        quantities = dict((f"u_f_at_eta_plus_{h:g}d", v) for h, v in vel.items())
        if os.path.exists(grains):
            quantities["grain_flux"] = grain_flux(grains, xf, lz)
        xc = 0.5 * (xf[1:] + xf[:-1])
        length = xf[-1] - xf[0]
        used.append(t)
        for k in ks:
            wave = np.exp(-2j * math.pi * k * xc / length) * 2 / len(xc)
            h_k = np.sum(eta * wave)
            bed_amp[k].append(abs(h_k) / d)
            for name, v in quantities.items():
                ratios.setdefault((name, k), []).append(np.sum(v * wave) / h_k)
    if not used:
        sys.exit(f"no fluid snapshot of {run} lies in [{t0}, {t1}] s")
    names = sorted({n for n, _ in ratios}, key=lambda n: (n == "grain_flux", n))
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["mode", "wavelength_dp", "bed_amplitude_dp", "snapshots"]
                   + [f"{n}_lead_deg" for n in names] + [f"{n}_ratio" for n in names]
                   + ["sigma_exner_per_s", "celerity_exner_m_s", "saturation_length_dp"])
        for k in ks:
            lam = length / k / d
            kappa = 2 * math.pi * k / length
            mean = {n: np.mean(ratios[(n, k)]) for n in names}
            lead = {n: math.degrees(np.angle(mean[n])) for n in names}
            row = [k, f"{lam:.4g}", f"{np.mean(bed_amp[k]):.4g}", len(bed_amp[k])]
            row += [f"{lead[n]:+.1f}" for n in names] + [f"{abs(mean[n]):.4g}" for n in names]
            if "grain_flux" in mean and abs(mean["grain_flux"]) > 0:  # grains moving
                r, psi = abs(mean["grain_flux"]), np.angle(mean["grain_flux"])
                sig = kappa * r * math.sin(psi) / (1 - POROSITY)
                cel = r * math.cos(psi) / (1 - POROSITY)
                lag = math.radians(lead["u_f_at_eta_plus_1d"] - lead["grain_flux"])
                lsat = math.tan(lag) / kappa / d if abs(lag) < math.pi / 2 else float("nan")
                row += [f"{sig:.4g}", f"{cel:.4g}", f"{lsat:.3g}"]
            else:
                row += ["", "", ""]
            w.writerow(row)
    print(f"{out}: modes {ks} from {len(used)} snapshots at t = {used[0]:.4g} .. {used[-1]:.4g} s")
    with open(out) as f:
        sys.stdout.write(f.read())


if __name__ == "__main__":
    if len(sys.argv) not in (5, 6):
        sys.exit(__doc__)
    main(*sys.argv[1:])
