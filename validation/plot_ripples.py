#!/usr/bin/python3
"""Space-time diagram and growth of the bed of a ripple run, from a small committed table.

    validation/plot_ripples.py BED.csv FIGURE.png [RUN_DIR]

With RUN_DIR it first writes BED.csv from RUN_DIR/bed_surface.csv: the rows of the release stage
(the last row of stages.csv) every EVERY = 0.05 s, t* = (t - t_release) U_b / H_b (U_b the run's
[fluid] u_bulk, H_b its [coupling] flow_depth), and the bed
height eta - <eta> of each column in d_p to two decimals (the bed's mean rises as it dilates at
the release; the diagram shows the relief). Then it draws FIGURE.png from BED.csv: the diagram,
and the bed's rms relief and crest-to-trough height against t*.
"""
import csv
import math
import sys
import tomllib

D_P, EVERY = 0.5e-3, 0.05


def write_table(run, out):
    with open(f"{run}/config.toml", "rb") as f:
        cfg = tomllib.load(f)
    u_b, h_b = cfg["fluid"]["u_bulk"], cfg["coupling"]["flow_depth"]
    with open(f"{run}/stages.csv") as f:
        t_rel = float(list(csv.DictReader(f))[-1]["time"])
    with open(f"{run}/bed_surface.csv") as f:
        rows = list(csv.reader(f))
    xs = [float(h.split("=")[1]) / D_P for h in rows[0][1:]]
    next_t = t_rel
    with open(out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t_star"] + [f"{x:.2f}" for x in xs])
        for r in rows[1:]:
            t = float(r[0])
            if t < next_t - 1e-9:
                continue
            next_t += EVERY
            eta = [float(v) for v in r[1:]]
            m = sum(eta) / len(eta)
            w.writerow([f"{(t - t_rel) * u_b / h_b:.2f}"] + [f"{(e - m) / D_P:.2f}" for e in eta])


def plot(table, figure):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    with open(table) as f:
        rows = list(csv.reader(f))
    xs = [float(v) for v in rows[0][1:]]
    ts = [float(r[0]) for r in rows[1:]]
    eta = [[float(v) for v in r[1:]] for r in rows[1:]]
    rms = [math.sqrt(sum(e * e for e in row) / len(row)) for row in eta]
    span = [max(row) - min(row) for row in eta]
    fig, (ax, axg) = plt.subplots(1, 2, figsize=(9, 4.2), gridspec_kw={"width_ratios": [3, 1.3]})
    lim = max(abs(v) for row in eta for v in row)
    im = ax.pcolormesh(xs, ts, eta, cmap="gray_r", vmin=-lim, vmax=lim, shading="nearest")
    fig.colorbar(im, ax=ax, label="(eta - <eta>) / d_p")
    ax.set_xlabel("x / d_p")
    ax.set_ylabel("t* = t U_b / H_b since the release")
    length = len(xs) * (xs[1] - xs[0])  # the box, from the columns' spacing
    ax.set_title(f"bed surface, ripple case ({length:.0f} x 33 x 16 d_p)", fontsize=9)
    axg.plot(span, ts, "k-", label="crest to trough")
    axg.plot(rms, ts, "k--", label="rms")
    axg.set_xlabel("height / d_p")
    axg.set_ylim(ax.get_ylim())
    axg.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(figure, dpi=120)


def main():
    table, figure = sys.argv[1], sys.argv[2]
    if len(sys.argv) > 3:
        write_table(sys.argv[3], table)
    plot(table, figure)


if __name__ == "__main__":
    main()
