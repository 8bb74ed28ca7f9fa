#!/usr/bin/python3
"""Figures of `sandflow analyze bedforms` (docs/analysis.md), drawn from the tables it wrote into
RUN_DIR/analysis/, into RUN_DIR/analysis/figures/. The numbers all come from the C++ analysis;
this script only draws them.

  space_time.png      eta(x, t) - initial bed, grey scale (the paper's space-time diagram)
  bed_profiles.png    bed profiles in the moving frame X = x - U_d t, overlaid, and their mean
  concentration.png   moving-frame eps_s with grain-velocity arrows
  fluid_velocity.png  moving-frame fluid velocity with streamlines and the bed profile
  trajectories.png    tracked grains: stoss-side fast grains and surface grains
  jump_pdf.png        probability density of streamwise jump lengths
  entrainment.png     bed-averaged entrainment rate (eps_s = 0.1, range over the levels)
                      against the empirical functions, versus the Shields parameter
  vertical_flux.png   entrainment and deposition at eps_s = 0.1 along X, with the bed profile
  loads.png           total, bed and suspended loads along X, with the bed profile
  thickness.png       bed-load and suspended layer thicknesses and grain velocity along X
  shields.png         Shields diagram with the suspension criteria and the run's point

usage: /usr/bin/python3 scripts/plot_bedforms.py RUN_DIR/analysis
"""
import json
import os
import sys
import warnings

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def table(folder, name):
    path = os.path.join(folder, name)
    with open(path) as f:
        names = f.readline().strip().split(",")
    with warnings.catch_warnings():  # a table with a header only is a valid result (none found)
        warnings.filterwarnings("ignore", message="loadtxt: input contained no data")
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return names, data


def column(names, data, name):
    return data[:, names.index(name)]


def save(fig, out, name):
    fig.tight_layout()
    fig.savefig(os.path.join(out, name), dpi=90)
    plt.close(fig)


def with_bed(ax_bed, X, eta):
    ax_bed.fill_between(X, eta, eta.min() - 1, color="0.75")
    ax_bed.plot(X, eta, "k-", lw=1.5)
    ax_bed.set_xlabel("X / d_p")
    ax_bed.set_ylabel("eta / d_p")


def main(folder):
    out = os.path.join(folder, "figures")
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(folder, "summary.json")) as f:
        s = json.load(f)
    d = s["d_p"]
    eta0 = s["initial_bed"] / d

    names, st = table(folder, "space_time.csv")
    x = np.array([float(n) for n in names[1:]])
    fig, ax = plt.subplots(figsize=(6, 4))
    m = ax.pcolormesh(x, st[:, 0], st[:, 1:], cmap="gray_r", shading="nearest")
    fig.colorbar(m, ax=ax, label="(eta - eta_0) / d_p")
    ax.set_xlabel("x / d_p")
    ax.set_ylabel("t*")
    ax.set_title("space-time diagram of the bed surface")
    save(fig, out, "space_time.png")

    names, bp = table(folder, "bed_profiles.csv")
    fig, ax = plt.subplots(figsize=(6, 3.2))
    for k in range(2, len(names)):
        ax.plot(bp[:, 0], bp[:, k], lw=0.8, label=names[k])
    ax.plot(bp[:, 0], bp[:, 1], "k-", lw=2, label="mean")
    ax.set_xlabel("X = x - U_d t  [d_p]")
    ax.set_ylabel("(eta - eta_0) / d_p")
    ax.set_title(f"moving frame: L_d = {s['L_d_over_d']:.3g} d_p, H_d = {s['H_d_over_d']:.3g} d_p,"
                 f" U_d = {s['U_d_over_U_b']:.3g} U_b")
    ax.legend(fontsize=6, ncol=3)
    save(fig, out, "bed_profiles.png")

    names, mf = table(folder, "moving_frame.csv")
    nx = int(column(names, mf, "i").max()) + 1
    ny = int(column(names, mf, "j").max()) + 1
    grid = lambda name: column(names, mf, name).reshape(nx, ny).T  # noqa: E731
    X = grid("X")[0] / d
    y = 0.5 * (grid("y_lo")[:, 0] + grid("y_hi")[:, 0]) / d
    eps = grid("eps_s")
    lnames, lp = table(folder, "loads_profile.csv")
    LX = column(lnames, lp, "X_over_d")
    bed = column(lnames, lp, "eta_over_d") + eta0
    fig, ax = plt.subplots(figsize=(6, 3.5))
    m = ax.pcolormesh(X, y, eps, cmap="YlOrBr", shading="nearest", vmin=0)
    fig.colorbar(m, ax=ax, label="eps_s")
    keep = eps > 0.01
    up, vp = np.where(keep, grid("u_p"), np.nan), np.where(keep, grid("v_p"), np.nan)
    sx, sy = max(1, nx // 24), max(1, ny // 24)
    ax.quiver(np.meshgrid(X, y)[0][::sy, ::sx], np.meshgrid(X, y)[1][::sy, ::sx],
              up[::sy, ::sx], vp[::sy, ::sx], color="k", width=0.003)
    ax.plot(LX, bed, "b-", lw=1, label="eps_s = 0.1")
    ax.set_xlabel("X / d_p")
    ax.set_ylabel("y / d_p")
    ax.set_title("moving-frame solid concentration and grain velocity")
    ax.legend(fontsize=7, loc="upper right")
    save(fig, out, "concentration.png")

    fig, ax = plt.subplots(figsize=(6, 3.5))
    mnames, meta = table(folder, "moving_frame_meta.csv")
    if column(mnames, meta, "fluid_samples")[0] > 0:
        uf, vf = grid("u_f"), grid("v_f")
        m = ax.pcolormesh(X, y, uf, cmap="viridis", shading="nearest")
        fig.colorbar(m, ax=ax, label="u_f [m/s]")
        yu = np.linspace(y[0], y[-1], len(y))  # streamplot needs equal spacing
        ui = np.array([np.interp(yu, y, uf[:, i]) for i in range(nx)]).T
        vi = np.array([np.interp(yu, y, vf[:, i]) for i in range(nx)]).T
        ax.streamplot(X, yu, ui, vi, color="w", linewidth=0.6, density=1.0)
    else:
        ax.text(0.5, 0.5, "no fluid averages in this run", ha="center", transform=ax.transAxes)
    ax.plot(LX, bed, "k-", lw=2)
    ax.set_xlabel("X / d_p")
    ax.set_ylabel("y / d_p")
    ax.set_title("moving-frame fluid velocity, streamlines, bed profile")
    save(fig, out, "fluid_velocity.png")

    tnames, tr = table(folder, "trajectories.csv")
    fig, axes = plt.subplots(1, 2, figsize=(8, 3.2))
    for ax, which, title in ((axes[0], 0, "fast grains on the stoss side"),
                             (axes[1], 1, "grains on the surface at the start")):
        sel = tr[tr[:, 0] == which] if tr.size else tr
        if not sel.size:
            ax.text(0.5, 0.5, "no grain of this set tracked", ha="center", va="center",
                    transform=ax.transAxes, fontsize=9)
        for gid in np.unique(sel[:, 1]) if sel.size else []:
            g = sel[sel[:, 1] == gid]
            ax.plot(g[:, 3], g[:, 4], "-", lw=0.8)
            ax.plot(g[0, 3], g[0, 4], "r.", ms=4)
        ax.set_xlabel("x / d_p (unwrapped)")
        ax.set_ylabel("y / d_p")
        ax.set_title(title, fontsize=9)
    save(fig, out, "trajectories.png")

    jnames, jl = table(folder, "jump_lengths.csv")
    lo, hi, pdf = (column(jnames, jl, n) for n in ("length_lo", "length_hi", "pdf"))
    fig, ax = plt.subplots(figsize=(5, 3.2))
    ax.stairs(pdf * d, np.append(lo, hi[-1]) / d)
    ax.set_xlabel("jump length / d_p")
    ax.set_ylabel("probability density x d_p")
    ax.set_title(f"jumps (u_p > U_d): {s['jumps']}, mean {s['mean_jump_over_d']:.3g} d_p")
    save(fig, out, "jump_pdf.png")

    enames, ef = table(folder, "entrainment_functions.csv")
    th = column(enames, ef, "theta")
    fig, ax = plt.subplots(figsize=(5, 3.6))
    for n, style in (("van_rijn_1984", "-"), ("smith_mclean_1977", "--"),
                     ("garcia_parker_1991", ":")):
        ax.loglog(th, column(enames, ef, n), style, label=n.replace("_", " "))
    E = np.array(s["entrainment_star"])
    levels = np.array(s["levels"])
    main_e = E[np.argmin(abs(levels - 0.1))]
    if main_e > 0:
        ax.errorbar([s["theta"]], [main_e], yerr=[[main_e - E.min()], [E.max() - main_e]],
                    fmt="ko", capsize=3, label="this run (eps_s = 0.1; 0.05-0.5)")
    ax.set_xlabel("Shields parameter theta")
    ax.set_ylabel("entrainment rate E / sqrt(g R_s d_p)")
    ax.legend(fontsize=7)
    save(fig, out, "entrainment.png")

    fig, (ax, axb) = plt.subplots(2, 1, figsize=(6, 4.5), sharex=True,
                                  gridspec_kw={"height_ratios": [2, 1]})
    ax.plot(LX, column(lnames, lp, "entrainment_star_0.1"), "r-", label="entrainment")
    ax.plot(LX, column(lnames, lp, "deposition_star_0.1"), "b-", label="deposition")
    ax.set_ylabel("rate / sqrt(g R_s d_p)")
    ax.set_title("vertical exchange through eps_s = 0.1")
    ax.legend(fontsize=7)
    with_bed(axb, LX, column(lnames, lp, "eta_over_d"))
    save(fig, out, "vertical_flux.png")

    fig, (ax, axb) = plt.subplots(2, 1, figsize=(6, 4.5), sharex=True,
                                  gridspec_kw={"height_ratios": [2, 1]})
    for n, lab in (("q_t_star", "total q_t*"), ("q_b_star", "bed load q_b*"),
                   ("q_s_star", "suspended q_s*")):
        ax.plot(LX, column(lnames, lp, n), label=lab)
    ax.set_ylabel("q*")
    ax.set_title(f"loads: alpha_s = {s['alpha_s']:.3g}, eps_s,cr = {s['eps_cr']:.3g}")
    ax.legend(fontsize=7)
    with_bed(axb, LX, column(lnames, lp, "eta_over_d"))
    save(fig, out, "loads.png")

    fig, (ax, axu) = plt.subplots(2, 1, figsize=(6, 4.5), sharex=True)
    ax.plot(LX, column(lnames, lp, "delta_b_over_d"), label="bed-load layer (0.5 to eps_s,cr)")
    ax.plot(LX, column(lnames, lp, "delta_s_over_d"), label="suspended layer (eps_s,cr to 0.01)")
    ax.set_ylabel("thickness / d_p")
    ax.legend(fontsize=7)
    axu.plot(LX, column(lnames, lp, "u_layer_over_U_b"), "k-")
    axu.set_ylabel("u_p / U_b")
    axu.set_xlabel("X / d_p")
    save(fig, out, "thickness.png")

    snames, sd = table(folder, "shields_diagram.csv")
    ds = column(snames, sd, "D_star")
    fig, ax = plt.subplots(figsize=(5, 3.8))
    ax.loglog(ds, column(snames, sd, "theta_cr"), "k-", label="Shields curve (Brownlie)")
    ax.fill_between(ds, column(snames, sd, "theta_suspension_van_rijn"),
                    column(snames, sd, "theta_suspension_bagnold"), color="yellow", alpha=0.4,
                    label="initiation of suspension (van Rijn to Bagnold)")
    ax.loglog([s["D_star"]], [s["theta"]], "r*", ms=12, label="this run")
    ax.set_xlabel("D*")
    ax.set_ylabel("theta")
    ax.legend(fontsize=7)
    save(fig, out, "shields.png")
    print(f"wrote the figures into {out}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
