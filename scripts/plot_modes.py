#!/usr/bin/python3
"""Figure of `sandflow analyze modes` (docs/analysis.md), drawn from RUN_DIR/analysis/modes.csv
and mode_amplitudes.csv into RUN_DIR/analysis/figures/modes.png: the amplitude of the bed's
longest modes over time since the release (log scale) with each fit over its window, and the
growth rate and celerity against wavelength. The numbers come from the C++ analysis; this script
only draws them.

usage: /usr/bin/python3 scripts/plot_modes.py RUN_DIR/analysis [MODES]
  MODES: how many of the longest modes to draw in time (default 8)
"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def table(path):
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return {n: data[:, i] for i, n in enumerate(names)}


folder = sys.argv[1]
shown = int(sys.argv[2]) if len(sys.argv) > 2 else 8
modes = table(os.path.join(folder, "modes.csv"))
amp = table(os.path.join(folder, "mode_amplitudes.csv"))
t0, t1 = modes["window_start_s"][0], modes["window_end_s"][0]
os.makedirs(os.path.join(folder, "figures"), exist_ok=True)

fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
colours = plt.cm.viridis(np.linspace(0, 0.9, shown))
for k in range(1, min(shown, len(modes["mode"])) + 1):
    i = k - 1
    lam = modes["wavelength_dp"][i]
    ax.semilogy(amp["t_s"], amp[f"k{k}"], color=colours[i], lw=0.8,
                label=f"{lam:.0f} $d_p$: $\\sigma$ = {modes['growth_rate_per_s'][i]:.2g} /s")
    ts = np.array([t0, modes["fit_end_s"][i]])
    a0, a1 = modes["amplitude_start_dp"][i], modes["amplitude_end_dp"][i]
    ax.semilogy(ts, [a0, a1], color=colours[i], ls="--", lw=1.5)
ax.axvspan(t0, t1, color="0.92", zorder=0)
ax.set_xlabel("t after the release [s]")
ax.set_ylabel("mode amplitude $|h_k|$ / $d_p$")
ax.set_title("bed modes (dashed: each fit; shaded: the window)")
ax.legend(fontsize=7, loc="best")

lam = modes["wavelength_dp"]
keep = lam >= 4 * lam.min()  # eight cells or more: the shorter ones are the averaging kernel's
bx.errorbar(lam[keep], modes["growth_rate_per_s"][keep], yerr=modes["growth_rate_se_per_s"][keep],
            fmt="o", ms=3, color="C0", capsize=2)
bx.axhline(0, color="k", lw=0.6)
bx.set_xscale("log")
bx.set_xlabel("wavelength / $d_p$")
bx.set_ylabel("growth rate $\\sigma$ [1/s]", color="C0")
cx = bx.twinx()
cx.plot(lam[keep], modes["celerity_m_s"][keep], "s", ms=3, color="C3", mfc="none")
cx.set_ylabel("celerity [m/s]", color="C3")
bx.set_title(f"fits over t = {t0:.3g}-{t1:.3g} s after the release")
fig.tight_layout()
out = os.path.join(folder, "figures", "modes.png")
fig.savefig(out, dpi=120)
print(f"wrote {out}")
