#!/usr/bin/env python3
"""u*' over the frozen bed of coupled runs, beside the paper's Table 2 and two correlations.

    validation/frozen_bed_ustar.py OUT.csv LABEL=RUN_DIR:U_B [LABEL=RUN_DIR:U_B ...]

For each run: when its log first says the flow has developed (the frozen stage's criterion),
u*' = sqrt(-dpdx / rho_f H_b) (the u_star column of diagnostics.csv) averaged over the second
half of the frozen stage, its standard error from 8 blocks, and v_rms_bed / u*' over
the same span; beside it the paper's u*' for the U_b (Table 2), a smooth-wall correlation (Dean's
C_f = 0.073 Re_m^-1/4, Re_m = 2 U_b H_b / nu, for a channel of half-height H_b) and the rough-wall
log law averaged over the depth, U_b / u* = (ln(H_b / z0) - 1) / kappa, z0 = k_s / 30, with
k_s = 2.5 d_p. Writes OUT.csv and prints a markdown table.
"""
import csv
import math
import re
import sys

RHO_F, NU, H_B, D_P, KAPPA = 1000.0, 1.5e-6, 0.0115, 0.5e-3, 0.41
PAPER = {0.3913: 0.032, 0.5217: 0.045, 0.6522: 0.057, 0.7826: 0.069}  # Table 2: U_b -> u*'


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return rows


def frozen_span(run):
    """The frozen stage is the one before the release, the last: [t0, t1) of stages.csv."""
    stages = read(f"{run}/stages.csv")
    t0 = float(stages[-2]["time"]) if len(stages) >= 2 else float(stages[0]["time"])
    t1 = float(stages[-1]["time"]) if len(stages) >= 2 else math.inf
    return t0, t1


def summary(run):
    t0, t1 = frozen_span(run)
    rows = [r for r in read(f"{run}/diagnostics.csv") if t0 < float(r["time"]) <= t1]
    t_end = float(rows[-1]["time"])
    half = [r for r in rows if float(r["time"]) > 0.5 * (t0 + t_end)]
    u = [float(r["u_star"]) for r in half]
    v = [float(r["v_rms_bed"]) for r in half]
    mean = sum(u) / len(u)
    blocks = [u[i * len(u) // 8:(i + 1) * len(u) // 8] for i in range(8)]
    bm = [sum(b) / len(b) for b in blocks if b]
    se = math.sqrt(sum((b - mean) ** 2 for b in bm) / (len(bm) * (len(bm) - 1)))
    return mean, se, (sum(v) / len(v)) / mean, t_end - t0


def developed_at(run):
    """When the run's log first says the development criterion is met (s after the stage began)."""
    t0, _ = frozen_span(run)
    with open(f"{run}/log.txt") as f:
        for line in f:
            m = re.search(r"frozen bed at t = ([0-9.e+-]+) s: .*: developed$", line.strip())
            if m:
                return float(m.group(1)) - t0
    return float("nan")


def dean(u_b):
    re_m = 2 * u_b * H_B / NU
    return u_b * math.sqrt(0.073 * re_m ** -0.25 / 2)


def rough_log(u_b, ks=2.5 * D_P):
    return u_b * KAPPA / (math.log(H_B / (ks / 30)) - 1)


def main():
    out, specs = sys.argv[1], sys.argv[2:]
    table = []
    for spec in specs:
        label, rest = spec.split("=", 1)
        run, u_b = rest.rsplit(":", 1)
        u_b = float(u_b)
        mean, se, v_ratio, span = summary(run)
        paper = PAPER.get(u_b, float("nan"))
        table.append(dict(label=label, u_b=u_b, frozen_s=f"{span:.2f}",
                          developed_s=f"{developed_at(run):.2f}", u_star=f"{mean:.4f}",
                          u_star_se=f"{se:.4f}", v_over_u_star=f"{v_ratio:.2f}",
                          paper=f"{paper:.3f}", vs_paper_pct=f"{100 * (mean / paper - 1):+.0f}",
                          dean_smooth=f"{dean(u_b):.4f}", rough_log=f"{rough_log(u_b):.4f}"))
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(table[0]))
        w.writeheader()
        w.writerows(table)
    cols = list(table[0])
    print("| " + " | ".join(cols) + " |")
    print("|" + "---|" * len(cols))
    for r in table:
        print("| " + " | ".join(str(r[c]) for c in cols) + " |")


if __name__ == "__main__":
    main()
