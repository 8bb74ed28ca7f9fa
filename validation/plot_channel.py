#!/usr/bin/env python3
"""Plots the mean velocity and rms profiles of a channel run (fluid_profiles.csv or the
validation's channel180_profiles.csv) in wall units, with the log law and a few values of the
Re_tau = 178 DNS of Moser, Kim & Mansour (1999) transcribed here.

usage: /usr/bin/python3 validation/plot_channel.py PROFILES.csv OUT.png [half_height_cells]
The bottom half of the profile is plotted (closed channel: give ny/2; default all rows).
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

# MKM (1999) Re_tau = 178: y+, U+, u_rms+.
MKM = np.array([
    [5.338, 5.113, 1.763],
    [10.41, 8.774, 2.540],
    [15.28, 10.97, 2.658],
    [30.02, 13.87, 2.216],
    [52.17, 15.42, 1.703],
    [98.04, 17.09, 1.261],
    [178.1, 18.30, 0.814],
])


def main():
    path, out = sys.argv[1], sys.argv[2]
    d = np.genfromtxt(path, delimiter=",", names=True, skip_header=1)  # line 1: "# samples ..."
    rows = int(sys.argv[3]) if len(sys.argv) > 3 else len(d)
    d = d[:rows]
    utau = d["U"][0] / d["U_plus"][0]
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].semilogx(d["y_plus"], d["U_plus"], "o-", ms=3, label="sandflow LES")
    yp = np.logspace(0, np.log10(200), 50)
    ax[0].semilogx(yp, np.log(yp) / 0.41 + 5.2, "k--", label="log law")
    ax[0].semilogx(yp[yp < 12], yp[yp < 12], "k:", label="U+ = y+")
    ax[0].plot(MKM[:, 0], MKM[:, 1], "rs", label="MKM 1999 DNS")
    ax[0].set_xlabel("y+")
    ax[0].set_ylabel("U+")
    ax[0].legend()
    ax[1].plot(d["y_plus"], d["u_rms"] / utau, "o-", ms=3, label="u_rms+ (resolved)")
    ax[1].plot(d["y_plus"], d["v_rms"] / utau, "o-", ms=3, label="v_rms+")
    ax[1].plot(d["y_plus"], d["w_rms"] / utau, "o-", ms=3, label="w_rms+")
    ax[1].plot(MKM[:, 0], MKM[:, 2], "rs", label="MKM u_rms+")
    ax[1].set_xlabel("y+")
    ax[1].legend()
    fig.tight_layout()
    fig.savefig(out, dpi=120)


if __name__ == "__main__":
    main()
