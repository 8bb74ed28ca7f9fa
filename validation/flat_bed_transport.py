#!/usr/bin/python3
"""Flat-bed transport q*(theta) of coupled runs, beside the classical bedload laws.

    validation/flat_bed_transport.py OUT.csv FIGURE.png LABEL=RUN_DIR [LABEL=RUN_DIR ...]   (the last = splits)
    validation/flat_bed_transport.py OUT.csv FIGURE.png          # redraw from OUT.csv

With four points or more it fits and draws; with fewer (a comparison of two runs) it only tabulates.

For each run, over its release stage (the last row of stages.csv) from SKIP = 0.2 s after the
release (the bed's transport has risen to its level by then; see the series in OUT.csv's
header runs) to the end:
  q* = <particle_flux> / sqrt(R_s g d^3)   (particle_flux: sum of V_p u_p / (L_x L_z), mobile grains)
  theta = <u*'>^2 / (R_s g d)              (u_star: sqrt(|f_drive| H_b), the bed shear velocity)
with standard errors from 6 blocks, and the bed's rms height about its mean at the last bed row
(eta_rms / d: the bed stays flat when it is well below a grain). Beside them: Meyer-Peter &
Mueller (1948), 8 (theta - 0.047)^1.5; Wong & Parker (2006), 3.97 (theta - 0.0495)^1.5; Nielsen
(1992), 12 theta^0.5 (theta - 0.05); and the paper's four cases (Table 2: theta, q_t*, over
their bedforms). Fits q* = A (theta - theta_c)^n to the points (least squares in log q*, a
scan of theta_c in [0, the smallest theta)), with n free and with n = 1.5, and prints both.
"""
import csv
import math
import sys

R_S, G, D_P = 1.5, 9.81, 0.5e-3
Q_SCALE = math.sqrt(R_S * G * D_P ** 3)
SKIP, BLOCKS = 0.2, 6
PAPER = [(0.15, 0.04), (0.28, 1.12), (0.44, 0.97), (0.65, 4.65)]  # Table 2: theta, q_t*
LAWS = {
    "Meyer-Peter & Mueller (1948)": lambda t: 8 * max(t - 0.047, 0) ** 1.5,
    "Wong & Parker (2006)": lambda t: 3.97 * max(t - 0.0495, 0) ** 1.5,
    "Nielsen (1992)": lambda t: 12 * math.sqrt(t) * max(t - 0.05, 0),
}
FIELDS = ["label", "u_b", "release_s", "theta", "theta_se", "q_star", "q_star_se",
          "eta_rms_over_d", "mpm", "wong_parker", "nielsen"]


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def mean_se(values):
    m = sum(values) / len(values)
    bl = [values[i * len(values) // BLOCKS:(i + 1) * len(values) // BLOCKS] for i in range(BLOCKS)]
    bm = [sum(b) / len(b) for b in bl if b]
    return m, math.sqrt(sum((b - m) ** 2 for b in bm) / (len(bm) * (len(bm) - 1)))


def point(label, run):
    t0 = float(read(f"{run}/stages.csv")[-1]["time"])
    rows = [r for r in read(f"{run}/diagnostics.csv") if float(r["time"]) > t0 + SKIP]
    if len(rows) < 2 * BLOCKS:
        raise SystemExit(f"{run}: {len(rows)} diagnostics rows after t = {t0 + SKIP:.4g} s; "
                         "the release is too short for this measurement")
    q, q_se = mean_se([float(r["particle_flux"]) / Q_SCALE for r in rows])
    u, u_se = mean_se([float(r["u_star"]) for r in rows])
    theta = u * u / (R_S * G * D_P)
    with open(f"{run}/bed_surface.csv") as f:
        last = list(csv.reader(f))[-1]
    eta = [float(v) for v in last[1:]]
    eta_m = sum(eta) / len(eta)
    eta_rms = math.sqrt(sum((e - eta_m) ** 2 for e in eta) / len(eta)) / D_P
    u_b = float(rows[-1]["u_bulk"])
    return dict(label=label, u_b=f"{u_b:.4g}", release_s=f"{float(rows[-1]['time']) - t0:.3g}",
                theta=f"{theta:.4f}", theta_se=f"{2 * theta * u_se / u:.4f}",
                q_star=f"{q:.4f}", q_star_se=f"{q_se:.4f}", eta_rms_over_d=f"{eta_rms:.3f}",
                **{k: f"{LAWS[n](theta):.4f}" for k, n in
                   zip(("mpm", "wong_parker", "nielsen"), LAWS)})


def fit(points, n_fixed=None):
    """q* = A (theta - theta_c)^n: for each theta_c in [0, smallest theta), n and A from a line
    in log-log (or A alone for a given n); the theta_c with the least squared log error."""
    best = None
    t_min = min(t for t, _ in points)
    for i in range(0, 1000):
        tc = t_min * i / 1000
        xs = [math.log(t - tc) for t, _ in points]
        ys = [math.log(q) for _, q in points]
        mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
        sxx = sum((x - mx) ** 2 for x in xs)
        n = n_fixed if n_fixed else sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
        a = math.exp(my - n * mx)
        err = sum((y - (math.log(a) + n * x)) ** 2 for x, y in zip(xs, ys))
        if best is None or err < best[0]:
            best = (err, a, tc, n)
    return best[1:]


def plot(table, fits, figure):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    th = [0.03 + i * 0.005 for i in range(200)]
    fig, ax = plt.subplots(figsize=(5.5, 4.2))
    for (name, law), style in zip(LAWS.items(), ("-", "--", ":")):
        ax.loglog(th, [max(law(t), 1e-4) for t in th], "k" + style, lw=1, label=name)
    ax.loglog([p[0] for p in PAPER], [p[1] for p in PAPER], "bs", mfc="none",
              label="paper, Cases 1-4 (over bedforms)")
    ts, qs = [float(r["theta"]) for r in table], [float(r["q_star"]) for r in table]
    ax.errorbar(ts, qs, xerr=[float(r["theta_se"]) for r in table],
                yerr=[float(r["q_star_se"]) for r in table], fmt="ro", capsize=2,
                label="sandflow, flat bed (reduced box)")
    for (a, tc, n), style in zip(fits, ("-", "--")):
        tt = [tc + (max(ts) * 1.3 - tc) * (i / 100) ** 2 for i in range(1, 101)]
        ax.loglog(tt, [a * (t - tc) ** n for t in tt], "r" + style, lw=0.8,
                  label=f"fit {a:.3g} (theta - {tc:.3f})^{n:.2f}")
    ax.set_xlim(0.03, 1.0)
    ax.set_ylim(1e-3, 20)
    ax.set_xlabel("Shields number theta = u*'^2 / (R_s g d)")
    ax.set_ylabel("total load q* = q / sqrt(R_s g d^3)")
    ax.legend(fontsize=7, loc="upper left")
    fig.tight_layout()
    fig.savefig(figure, dpi=120)


def main():
    out, figure, specs = sys.argv[1], sys.argv[2], sys.argv[3:]
    if specs:
        table = [point(*s.rsplit("=", 1)) for s in specs]
        table.sort(key=lambda r: float(r["theta"]))
        with open(out, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=FIELDS)
            w.writeheader()
            w.writerows(table)
    else:
        table = read(out)
    print("| " + " | ".join(FIELDS) + " |\n|" + "---|" * len(FIELDS))
    for r in table:
        print("| " + " | ".join(str(r[k]) for k in FIELDS) + " |")
    if len(table) < 4:
        print("fewer than four points: no fit, no figure")
        return
    pts = [(float(r["theta"]), float(r["q_star"])) for r in table]
    fits = [fit(pts), fit(pts, 1.5)]
    for (a, tc, n), what in zip(fits, ("free exponent", "exponent 1.5, the laws' own")):
        print(f"\nfit ({what}): q* = {a:.3g} (theta - {tc:.3g})^{n:.3g}")
    plot(table, fits, figure)


if __name__ == "__main__":
    main()
