#!/usr/bin/env python3
"""Plots channel profiles (fluid_profiles.csv, or the validation's channelNNN_profiles.csv) in
wall units against the full DNS table of validation/data: U+, the resolved u'rms+, v'rms+,
w'rms+ and -u'v'+ (AJZM's file adds its standard deviations as error bars).

usage: /usr/bin/python3 validation/plot_channel.py OUT.png --dns DNS.csv \
           --run LABEL PROFILES.csv ROWS [--run LABEL PROFILES.csv ROWS ...]
ROWS: the rows of the lower half (closed channel: ny/2; open channel: all, ny). Wall units of
the friction velocity in the file's header line (mean wall shear).
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--dns", required=True)
    ap.add_argument("--run", nargs=3, action="append", metavar=("LABEL", "CSV", "ROWS"), required=True)
    a = ap.parse_args()
    with open(a.dns) as f:
        table = [l for l in f if not l.startswith("#")]
    dns = np.genfromtxt(table, delimiter=",", names=True)
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
    ax[0].semilogx(dns["y_plus"][1:], dns["U_plus"][1:], "k-", lw=2, label="DNS")
    for c, st in (("urms_plus", "-"), ("vrms_plus", "--"), ("wrms_plus", ":")):
        ax[1].plot(dns["y_plus"], dns[c], "k" + st, lw=2, label="DNS " + c.split("_")[0])
    ax[2].plot(dns["y_plus"], -dns["uv_plus"], "k-", lw=2, label="DNS")
    for label, path, rows in a.run:
        d = np.genfromtxt(path, delimiter=",", names=True, skip_header=1)[: int(rows)]
        utau = d["U"][0] / d["U_plus"][0]
        line = ax[0].semilogx(d["y_plus"], d["U_plus"], "o-", ms=3, label=label)[0]
        col = line.get_color()
        for c, st in (("u_rms", "-"), ("v_rms", "--"), ("w_rms", ":")):
            ax[1].plot(d["y_plus"], d[c] / utau, st, color=col, marker="o", ms=2,
                       label=f"{label} {c.split('_')[0]}")
        ax[2].plot(d["y_plus"], -d["uv"] / utau**2, "o-", ms=3, color=col, label=label + " (resolved)")
    ax[0].set_ylabel("U+")
    ax[1].set_ylabel("resolved rms+")
    ax[2].set_ylabel("-u'v'+")
    for x in ax:
        x.set_xlabel("y+")
        x.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()
