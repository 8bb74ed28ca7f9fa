"""The wall friction of a channel run from its diagnostics.csv, for the validation scripts."""
import csv
import math


def friction(run_dir, start, h, ub, rho, batches=8):
    """The mean driving force f over the rows after `start` (dt-weighted between rows):
    (u_tau = sqrt(f h), C_f = 2 f h / U_b^2, the standard error of C_f from `batches` batch
    means, the averaging time, the last time)."""
    rows = list(csv.DictReader(open(run_dir / "diagnostics.csv")))
    t = [float(r["time"]) for r in rows]
    f = [-float(r["dpdx"]) / rho for r in rows]
    samples = [(t[n] - t[n - 1], 0.5 * (f[n] + f[n - 1]), t[n]) for n in range(1, len(t)) if t[n - 1] >= start]
    T = sum(s[0] for s in samples)
    bt, bf = [0.0] * batches, [0.0] * batches
    for dt, fv, tv in samples:
        b = min(batches - 1, int(batches * (tv - start) / (t[-1] - start)))
        bt[b] += dt
        bf[b] += dt * fv
    fm = sum(bf) / T
    cfb = [2 * bf[b] / bt[b] * h / ub**2 for b in range(batches)]
    mb = sum(cfb) / batches
    se = math.sqrt(sum((c - mb) ** 2 for c in cfb) / (batches - 1) / batches)
    return math.sqrt(fm * h), 2 * fm * h / ub**2, se, T, t[-1]
