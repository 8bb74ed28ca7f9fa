#!/usr/bin/env python3
"""u*' and v'/u*' near the bed over the frozen stage of several coupled runs, beside the paper's u*'.

    validation/plot_frozen_bed.py SERIES.csv FIGURE.png LABEL=RUN_DIR[:U_B] ...   from runs
    validation/plot_frozen_bed.py SERIES.csv FIGURE.png                          from SERIES.csv

From runs it first writes SERIES.csv (label, U_b, time since the stage began, u_star, v_rms_bed:
every 10th diagnostics row of each frozen stage), so that the figure can be drawn again without
them.
"""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PAPER = {0.3913: 0.032, 0.5217: 0.045, 0.6522: 0.057, 0.7826: 0.069}  # Table 2: U_b -> u*'


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def series_of(label, run, u_b):
    stages = read(f"{run}/stages.csv")
    t0 = float(stages[-2]["time"]) if len(stages) >= 2 else float(stages[0]["time"])
    t1 = float(stages[-1]["time"]) if len(stages) >= 2 else float("inf")
    rows = [r for r in read(f"{run}/diagnostics.csv") if t0 < float(r["time"]) <= t1]
    return [dict(label=label, u_b=u_b, t=f"{float(r['time']) - t0:.5g}", u_star=r["u_star"],
                 v_rms_bed=r["v_rms_bed"]) for r in rows[::10]]


def main():
    out_csv, out_png, specs = sys.argv[1], sys.argv[2], sys.argv[3:]
    if specs:
        rows = []
        for spec in specs:
            label, rest = spec.split("=", 1)
            run, u_b = rest.rsplit(":", 1)
            rows += series_of(label, run, float(u_b))
        with open(out_csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)
    rows = read(out_csv)
    labels = list(dict.fromkeys(r["label"] for r in rows))
    fig, ax = plt.subplots(2, 1, figsize=(7, 6.5), sharex=True)
    for k, label in enumerate(labels):
        mine = [r for r in rows if r["label"] == label]
        t = [float(r["t"]) for r in mine]
        u = [float(r["u_star"]) for r in mine]
        ratio = [float(r["v_rms_bed"]) / x if x > 0 else float("nan")
                 for r, x in zip(mine, u)]
        style = "--" if "paper" in label else "-"
        ax[0].plot(t, u, style, color=f"C{k}", lw=1, label=label)
        ax[1].plot(t, ratio, style, color=f"C{k}", lw=1)
        paper = PAPER.get(float(mine[0]["u_b"]))
        if paper:
            ax[0].axhline(paper, color=f"C{k}", ls=":", lw=0.8)
    ax[0].set_ylabel(r"$u_*' = \sqrt{f_{drive} H_b}$ [m/s]  (dotted: paper)")
    ax[0].set_ylim(0, 0.12)
    ax[0].legend(fontsize=7, ncol=2)
    ax[1].axhline(0.3, color="0.5", ls=":", lw=1)
    ax[1].set_ylabel(r"$v'/u_*'$ at 0.15 $H_b$ above the bed")
    ax[1].set_xlabel("time over the frozen bed [s]")
    ax[1].set_ylim(0, 1.6)
    fig.suptitle("Flow over the frozen bed, reduced box 104 x 33 x 16 $d_p$", fontsize=10)
    fig.tight_layout()
    fig.savefig(out_png, dpi=120)
    print(f"plot_frozen_bed: {out_png} from {len(labels)} runs")


if __name__ == "__main__":
    main()
