#!/usr/bin/python3
"""Figures of a coupled LES-DEM run (docs/coupling.md), into RUN_DIR/figures/:

  space_time.png  the bed surface eta(x, t) (the eps_s = 0.1 iso-surface, laterally averaged,
                  from RUN_DIR/bed_surface.csv), relative to its mean, as a space-time diagram
  flux.png        the total particle flux q* and the shear velocity u* over time, the stages
                  shaded (RUN_DIR/diagnostics.csv, RUN_DIR/stages.csv)
  grains.png      side view of the grains of the last snapshot coloured by speed, beside the
                  laterally averaged fluid velocity and solid fraction profiles

usage: /usr/bin/python3 scripts/plot_coupled.py RUN_DIR
"""
import csv
import glob
import os
import re
import sys
import tomllib

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    if not os.path.exists(path):
        sys.exit(f"plot_coupled: {path} is missing (is this a coupled run directory?)")
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        sys.exit(f"plot_coupled: {path} has no data rows")
    return rows[0], np.array([[float(v) for v in r] for r in rows[1:] if len(r) == len(rows[0])])


def numbered(run, name):
    files = glob.glob(os.path.join(run, "snapshots", f"{name}_*.h5"))
    return sorted(files, key=lambda f: int(re.search(r"_(\d+)\.h5$", f).group(1)))


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    run = sys.argv[1]
    with open(os.path.join(run, "config.toml"), "rb") as f:
        cfg = tomllib.load(f)
    d = cfg["bed"]["mobile"]["diameter"]
    rho_s, rho_f = cfg["material"]["density"], cfg["fluid"]["rho"]
    u_b, h_b = cfg["fluid"]["u_bulk"], cfg["coupling"]["flow_depth"]
    g = 9.81
    q_scale = d * np.sqrt(g * (rho_s - rho_f) / rho_f * d)
    out = os.path.join(run, "figures")
    os.makedirs(out, exist_ok=True)

    _, stages = read_csv(os.path.join(run, "stages.csv"))
    names = ["settle", "frozen flow", "release"][-len(stages):] if len(stages) <= 3 else None
    t_release = stages[-1, 0]

    # Space-time diagram of the bed.
    head, bed = read_csv(os.path.join(run, "bed_surface.csv"))
    x = np.array([float(h.split("=")[1]) for h in head[1:]])
    t, eta = bed[:, 0], bed[:, 1:]
    fig, ax = plt.subplots(figsize=(6, 4.5))
    rel = (eta - eta.mean()) / d
    lim = max(np.abs(rel).max(), 1e-6)
    m = ax.pcolormesh(x / d, (t - t_release) * u_b / h_b, rel, cmap="RdBu_r", vmin=-lim, vmax=lim,
                      shading="nearest")
    fig.colorbar(m, label=r"$(\eta - \bar\eta) / d_p$")
    ax.axhline(0, color="k", lw=0.8, ls="--")
    ax.set_xlabel(r"$x / d_p$")
    ax.set_ylabel(r"$t^* = (t - t_{release}) U_b / H_b$")
    ax.set_title(f"bed surface (mean {eta.mean() / d:.2f} $d_p$ above the wall)")
    fig.tight_layout()
    fig.savefig(os.path.join(out, "space_time.png"), dpi=120)
    plt.close(fig)

    # Flux and shear velocity over time, stages shaded.
    head, diag = read_csv(os.path.join(run, "diagnostics.csv"))
    col = {h: i for i, h in enumerate(head)}
    fig, ax = plt.subplots(3, 1, figsize=(6.5, 7), sharex=True)
    tt = diag[:, col["time"]]
    ax[0].plot(tt, diag[:, col["particle_flux"]] / q_scale, "k-", lw=1)
    ax[0].set_ylabel(r"$q^* = q / (d_p \sqrt{g R_s d_p})$")
    ax[1].plot(tt, diag[:, col["u_star"]], "C0-", lw=1)
    ax[1].set_ylabel(r"$u_*' = \sqrt{f_{drive} H_b}$ [m/s]")
    # The frozen stage's turbulence indicator: v' near the bed against u*' (developed: ~0.8-1).
    u = diag[:, col["u_star"]]
    ratio = np.where(u > 0, diag[:, col["v_rms_bed"]] / np.where(u > 0, u, 1), np.nan)
    ax[2].plot(tt, ratio, "C3-", lw=1)
    ax[2].axhline(0.3, color="0.5", ls=":", lw=1)
    ax[2].set_ylabel(r"$v'/u_*'$ near the bed")
    ax[2].text(tt[0], 0.31, "development criterion's floor", fontsize=7, color="0.4", va="bottom")
    ax[2].set_xlabel("t [s]")
    ends = list(stages[1:, 0]) + [tt[-1]]
    for k, (t0, t1) in enumerate(zip(stages[:, 0], ends)):
        for a in ax:
            a.axvspan(t0, t1, color=f"C{k + 1}", alpha=0.12, lw=0)
        if names:
            ax[0].text(0.5 * (t0 + t1), 0.98, names[k], transform=ax[0].get_xaxis_transform(),
                       ha="center", va="top", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "flux.png"), dpi=120)
    plt.close(fig)

    # Grains coloured by speed, with the fluid's profiles.
    parts = numbered(run, "particles")
    if not parts:
        sys.exit(f"plot_coupled: no particle snapshots in {run}/snapshots")
    with h5py.File(parts[-1], "r") as f:
        pos, vel, kind, time = f["position"][()], f["velocity"][()], f["kind"][()], f.attrs["time"]
    fig, ax = plt.subplots(1, 2, figsize=(9, 4), gridspec_kw={"width_ratios": [3, 1]})
    speed = np.linalg.norm(vel, axis=1)
    mob = kind == 0
    ax[0].scatter(pos[~mob, 0] / d, pos[~mob, 1] / d, s=6, c="0.6", lw=0)
    sc = ax[0].scatter(pos[mob, 0] / d, pos[mob, 1] / d, s=6, c=speed[mob], cmap="viridis", lw=0)
    fig.colorbar(sc, ax=ax[0], label=r"$|u_p|$ [m/s]")
    ax[0].set_aspect("equal")
    ax[0].set_xlabel(r"$x / d_p$")
    ax[0].set_ylabel(r"$y / d_p$")
    ax[0].set_title(f"grains at t* = {(time - t_release) * u_b / h_b:.1f} after release (fixed: grey)")
    fluids = numbered(run, "fluid")
    if fluids:
        with h5py.File(fluids[-1], "r") as f:
            yf = f["y_faces"][()]
            u = f["velocity"][()][..., 0].mean(axis=(0, 2))
            es = f["eps_s"][()].mean(axis=(0, 2))
        yc = 0.5 * (yf[1:] + yf[:-1]) / d
        ax[1].plot(u / u_b, yc, "C0-", label=r"$\langle u \rangle / U_b$")
        ax[1].plot(es, yc, "C3-", label=r"$\langle \epsilon_s \rangle$")
        ax[1].set_ylabel(r"$y / d_p$")
        ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(out, "grains.png"), dpi=120)
    plt.close(fig)
    print(f"plot_coupled: figures in {out}: space_time.png flux.png grains.png")


if __name__ == "__main__":
    main()
