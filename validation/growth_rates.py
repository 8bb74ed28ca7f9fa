#!/usr/bin/python3
"""The bed's growth rate against wavelength, sigma(lambda), from seeded runs: the table and figure.

    validation/growth_rates.py RUNS.csv TABLE.csv FIGURE.png

RUNS.csv lists the runs, one per line, with columns case, run, modes, window, u_star_flat,
command:
- case: the label of the row (the flow, or the one thing changed);
- run: a run directory of a seeded bed (cases/bed_growth.toml), on which
  `sandflow analyze modes RUN --window T0:T1` has written analysis/modes.csv;
- modes: the seeded modes k to report, separated by spaces;
- window: the window of that analysis, T0:T1 in seconds after the release (recorded here);
- u_star_flat: the shear velocity of the same flow over the flat frozen bed [m/s]
  (validation/data/frozen_bed_ustar.csv), which sets theta: over the seeded bed the driving
  force also carries the relief's form drag;
- command: the command that made the run.
For each run it reads u_b ([fluid] u_bulk of RUN/config.toml) and u* over the seeded frozen bed
(the log's release line), and writes TABLE.csv, one row per (run, mode): case, u_b,
u_star_seeded, u_star_flat, theta (= u_star_flat^2 / ((rho_s / rho_f - 1) g d)), wavelength_dp, sigma_per_s,
sigma_se_per_s, sigma_hb_ub, celerity_m_s, celerity_ub, amplitude_start_dp, amplitude_end_dp,
window_s, fit_end_s (where the fit of a mode that fell into the noise ended), command. The figure draws sigma H_b / U_b against lambda / d_p with its standard
errors, one series per case.
"""
import csv
import math
import os
import re
import sys
import tomllib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

G = 9.81


def run_params(run):
    with open(os.path.join(run, "config.toml"), "rb") as f:
        cfg = tomllib.load(f)
    u_b = cfg["fluid"]["u_bulk"]
    d = cfg["bed"]["mobile"]["diameter"]
    s = cfg["material"]["density"] / cfg["fluid"]["rho"]
    with open(os.path.join(run, "log.txt")) as f:
        m = re.findall(r"grains released at t = ([0-9.eE+-]+) s; skin-friction u\*' = ([0-9.eE+-]+) m/s", f.read())
    if not m:
        sys.exit(f"{run}/log.txt: no release line (has the run reached its release?)")
    return u_b, d, float(m[-1][1]), s, cfg["coupling"]["flow_depth"]


def main(runs_csv, table, figure):
    rows = []
    with open(runs_csv) as f:
        for spec in csv.DictReader(f):
            run = spec["run"]
            u_b, d, u_seeded, s, h_b = run_params(run)
            u_flat = float(spec["u_star_flat"])
            theta = u_flat ** 2 / ((s - 1) * G * d)
            with open(os.path.join(run, "analysis", "modes.csv")) as g:
                modes = {int(float(r["mode"])): r for r in csv.DictReader(g)}
            for k in (int(v) for v in spec["modes"].split()):
                m = modes[k]
                rows.append({
                    "case": spec["case"], "u_b": u_b, "u_star_seeded": f"{u_seeded:.4g}",
                    "u_star_flat": u_flat,
                    "theta": f"{theta:.3g}", "wavelength_dp": f"{float(m['wavelength_dp']):.4g}",
                    "sigma_per_s": f"{float(m['growth_rate_per_s']):.4g}",
                    "sigma_se_per_s": f"{float(m['growth_rate_se_per_s']):.2g}",
                    "sigma_hb_ub": f"{float(m['growth_rate_hb_ub']):.3g}",
                    "celerity_m_s": f"{float(m['celerity_m_s']):.3g}",
                    "celerity_ub": f"{float(m['celerity_ub']):.3g}",
                    "amplitude_start_dp": f"{float(m['amplitude_start_dp']):.3g}",
                    "amplitude_end_dp": f"{float(m['amplitude_end_dp']):.3g}",
                    "window_s": spec["window"], "fit_end_s": f"{float(m['fit_end_s']):.3g}",
                    "command": spec["command"],
                    "_hb_ub": h_b / u_b, "_se": float(m["growth_rate_se_hb_ub"])})
    with open(table, "w", newline="") as f:
        names = [n for n in rows[0] if not n.startswith("_")]
        w = csv.DictWriter(f, fieldnames=names, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    fig, ax = plt.subplots(figsize=(7, 4.5))
    cases = list(dict.fromkeys(r["case"] for r in rows))
    for i, c in enumerate(cases):
        sel = [r for r in rows if r["case"] == c]
        lam = [float(r["wavelength_dp"]) * (1 + 0.015 * (i - len(cases) / 2)) for r in sel]
        ax.errorbar(lam, [float(r["sigma_hb_ub"]) for r in sel], yerr=[r["_se"] for r in sel],
                    fmt="o-", ms=4, capsize=3, lw=0.8,
                    label=f"{c} (theta {sel[0]['theta']})")
    ax.axhline(0, color="k", lw=0.6)
    ax.axvspan(75, 100, color="0.9", zorder=0, label="cut-off of K&U (75-100 $d_p$)")
    ax.set_xscale("log")
    ticks = sorted({round(float(r["wavelength_dp"])) for r in rows})
    ax.set_xticks(ticks, [str(t) for t in ticks])
    ax.minorticks_off()
    ax.set_xlabel("wavelength $\\lambda$ / $d_p$")
    ax.set_ylabel("growth rate $\\sigma H_b / U_b$")
    ax.set_title("the bed's growth rate from seeded beds")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(figure, dpi=130)
    print(f"wrote {table} ({len(rows)} rows) and {figure}")


if __name__ == "__main__":
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    main(*sys.argv[1:])
