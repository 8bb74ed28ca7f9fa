#!/usr/bin/python3
"""Which wavelengths of a ripple run's bed persist and which decay: the bed's Fourier modes.

    validation/bed_modes.py BED.csv TABLE.csv FIGURE.png [T0]

BED.csv is a bed-relief table of validation/plot_ripples.py (t_star, then (eta - <eta>) / d_p per
column). For each mode k of the box (wavelength L_x / k) over t* >= T0 (default 20, after the
relief's first rise) it writes:
- the rms amplitude of the complex mode h_k(t) = (2/N) sum_x eta e^(-2 pi i k x / L_x), in d_p;
- std/mean of |h_k|: 0.52 for a complex Gaussian (a damped mode driven by noise: Rayleigh
  amplitudes), well below it for a wave that keeps its amplitude;
- |R_k(tau)| = |<h_k(t + tau) conj(h_k(t))>| / <|h_k|^2>, whose modulus a steady migration leaves
  at 1: it decays to the sampling noise for a damped mode, as exp(-tau / tau_k) for the linear
  model dh_k/dt = (sigma_k - i omega_k) h_k + noise, sigma_k = -1 / tau_k;
- tau_k: the lag at which |R_k| first falls below 1/e (linear between samples), or empty if it
  does not within half the window.
The figure shows the amplitude per wavelength, |R_k(tau)| and the first modes' amplitude in time.
"""
import csv
import math
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

MODES = 10


def read(path):
    with open(path) as f:
        rows = list(csv.reader(f))
    x = np.array([float(v) for v in rows[0][1:]])
    t = np.array([float(r[0]) for r in rows[1:]])
    h = np.array([[float(v) for v in r[1:]] for r in rows[1:]])
    return x, t, h


def e_folding(lag, r):
    for i in range(1, len(r)):
        if r[i] < 1 / math.e:
            f = (r[i - 1] - 1 / math.e) / (r[i - 1] - r[i])
            return lag[i - 1] + f * (lag[i] - lag[i - 1])
    return None


def main(bed, table, figure, t0):
    x, t, h = read(bed)
    keep = t >= t0
    t, h = t[keep], h[keep]
    dt = np.diff(t)
    if dt.max() - dt.min() > 1e-2 * dt.mean():
        sys.exit(f"{bed}: the rows after t* = {t0} are not evenly spaced ({dt.min()}..{dt.max()})")
    dx = x[1] - x[0]
    length = len(x) * dx
    hk = np.fft.rfft(h, axis=1) * 2 / len(x)
    lags = np.arange(len(t) // 2)
    rows, corr = [], []
    for k in range(1, MODES + 1):
        z = hk[:, k]
        r0 = np.mean(np.abs(z) ** 2)
        r = np.array([1.0] + [abs(np.mean(z[l:] * np.conj(z[:-l]))) / r0 for l in lags[1:]])
        corr.append(r)
        tau = e_folding(lags * dt.mean(), r)
        a = np.abs(z)
        rows.append({"k": k, "wavelength_over_d": length / k, "rms_amplitude_over_d": math.sqrt(r0),
                     "std_over_mean": a.std() / a.mean(),
                     "R_at_10": float(np.interp(10, lags * dt.mean(), r)),
                     "R_at_50": float(np.interp(50, lags * dt.mean(), r)),
                     "tau_star": "" if tau is None else tau})
    with open(table, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.4g}" if isinstance(v, float) else v) for k, v in r.items()})
    for r in rows:
        tau = r["tau_star"]
        print(f"k {r['k']:2d}  L {r['wavelength_over_d']:6.1f} d_p  rms {r['rms_amplitude_over_d']:.3f} d_p"
              f"  std/mean {r['std_over_mean']:.2f}  |R(10)| {r['R_at_10']:.2f}  |R(50)| {r['R_at_50']:.2f}"
              f"  tau* {'> half the window' if tau == '' else f'{tau:.1f}'}")

    fig, ax = plt.subplots(1, 3, figsize=(14, 4))
    ax[0].loglog([r["wavelength_over_d"] for r in rows], [r["rms_amplitude_over_d"] for r in rows], "o-")
    ax[0].set_xlabel("wavelength / d_p")
    ax[0].set_ylabel("rms amplitude of the mode / d_p")
    ax[0].set_title(f"modes of the bed, t* >= {t0:g}")
    for k in range(min(5, MODES)):
        ax[1].plot(lags * dt.mean(), corr[k], label=f"{length / (k + 1):.0f} d_p")
    ax[1].axhline(1 / math.e, color="k", lw=0.5, ls="--")
    ax[1].set_xlim(0, min(120, lags[-1] * dt.mean()))
    ax[1].set_xlabel("lag t*")
    ax[1].set_ylabel("|R_k(lag)|")
    ax[1].set_title("memory of each mode (1/e dashed)")
    ax[1].legend()
    xall, tall, hall = read(bed)
    hkall = np.fft.rfft(hall, axis=1) * 2 / len(xall)
    for k in range(1, 4):
        ax[2].plot(tall, np.abs(hkall[:, k]), lw=0.8, label=f"{length / k:.0f} d_p")
    ax[2].set_xlabel("t*")
    ax[2].set_ylabel("|h_k| / d_p")
    ax[2].set_title("amplitude of the first modes")
    ax[2].legend()
    fig.tight_layout()
    fig.savefig(figure, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) not in (4, 5):
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4]) if len(sys.argv) == 5 else 20.0)
