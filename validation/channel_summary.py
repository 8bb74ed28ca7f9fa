#!/usr/bin/python3
"""Summary of a channel run directory against the DNS of Moser, Kim & Mansour (1999).

    channel_summary.py RUN_DIR START [DNS_CSV]

C_f from the mean driving force of diagnostics.csv (rows after START, dt-weighted between
rows), its standard error from eight batch means; the averaged profiles of
snapshots/fluid_profiles.csv (lower half, u_tau of the driving force) against the DNS table
interpolated linearly in y+: U+ for y+ >= 5 and the rms peaks.
"""
import csv
import math
import sys
import tomllib
from pathlib import Path

from channel_friction import friction

run = Path(sys.argv[1])
start = float(sys.argv[2])
here = Path(__file__).resolve().parent
dns_path = Path(sys.argv[3]) if len(sys.argv) > 3 else here / "data/mkm1999_retau180_profiles.csv"
cfg = tomllib.loads((run / "config.toml").read_text())
fl, gr = cfg["fluid"], cfg["grid"]
closed = fl.get("top", "free_slip") == "no_slip"
h = gr["ly"] / 2 if closed else gr["ly"]
rho, ub, nu = fl.get("rho", 1000.0), fl["u_bulk"], fl["nu"]

utau, cf, se, T, t_end = friction(run, start, h, ub, rho)
print(f"averaging {start:.1f}-{t_end:.1f} s = {T * utau / h:.1f} h/u_tau; Re_tau {utau * h / nu:.1f}; "
      f"C_f {cf:.5f} +- {se:.5f}")

dns = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(
    (l for l in open(dns_path) if not l.startswith("#")))]
def dns_at(col, yp):
    for a, b in zip(dns, dns[1:]):
        if a["y_plus"] <= yp <= b["y_plus"]:
            w = (yp - a["y_plus"]) / (b["y_plus"] - a["y_plus"])
            return (1 - w) * a[col] + w * b[col]
    return float("nan")
prof = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(
    (l for l in open(run / "snapshots/fluid_profiles.csv") if not l.startswith("#")))]
lower = [p for p in prof if p["y"] <= h]
worst = 0.0
for p in lower:
    yp = p["y"] * utau / nu
    if yp >= 5:
        worst = max(worst, abs(p["U"] / utau / dns_at("U_plus", yp) - 1))
print(f"U+ worst relative deviation for y+ >= 5: {100 * worst:.1f} %")
for name, col in (("u", "urms_plus"), ("v", "vrms_plus"), ("w", "wrms_plus")):
    les = max(p[name + "_rms"] for p in lower) / utau
    ref = max(d[col] for d in dns)
    print(f"{name}_rms+ peak {les:.3f}  DNS {ref:.3f}  ({100 * (les / ref - 1):+.1f} %)")
uv = min(p["uv"] for p in lower) / utau**2
print(f"-u'v'+ max (resolved) {-uv:.3f}  DNS {-min(d['uv_plus'] for d in dns):.3f}")
