#!/usr/bin/python3
"""An open-channel run (free-slip top, depth h) beside the lower half of a closed channel at the
same Re_tau, from the DNS of Moser, Kim & Mansour (1999) in validation/data.

    open_vs_closed.py RUN_DIR START [CLOSED_RUN_DIR CLOSED_START]

C_f = 2 u_tau^2 / U_b^2 with u_tau^2 = f h from the mean driving force of diagnostics.csv after
START (dt-weighted, standard error from eight batch means), Re_tau = u_tau h / nu and
U_b+ = U_b / u_tau. The closed channel at that Re_tau: U_b+ and U_c+ of the DNS interpolated
linearly in ln Re_tau between the bracketing DNS (Re_tau 178, 392, 587), C_f = 2 / U_b+^2.
U+ of the run's fluid_profiles.csv (averaged from [statistics] start) at y+ = 5, 10, 30, 100
and at the surface (y = h) beside the closed channel's U+ at the same y+ (at the surface: its
centre line), the DNS profiles interpolated in ln Re_tau the same way. With CLOSED_RUN_DIR (a
closed-channel LES, half-height h), its C_f, Re_tau, U_b+ and lower-half U+ are printed beside.
"""
import csv
import math
import sys
import tomllib
from pathlib import Path

from channel_friction import friction

run = Path(sys.argv[1])
start = float(sys.argv[2])
data = Path(__file__).resolve().parent / "data"
cfg = tomllib.loads((run / "config.toml").read_text())
fl = cfg["fluid"]
if fl.get("top", "free_slip") != "free_slip":
    sys.exit("open_vs_closed.py: the run has no free-slip top")
h, nu, ub, rho = cfg["grid"]["ly"], fl["nu"], fl["u_bulk"], fl.get("rho", 1000.0)

utau, cf, se, T, t_end = friction(run, start, h, ub, rho)
re_tau = utau * h / nu

scal = [r for r in csv.DictReader(l for l in open(data / "channel_dns_scalars.csv") if not l.startswith("#"))
        if r["dataset"] == "MKM1999"]
scal.sort(key=lambda r: float(r["Re_tau"]))
lo, hi = next(((a, b) for a, b in zip(scal, scal[1:]) if float(a["Re_tau"]) <= re_tau <= float(b["Re_tau"])),
              (scal[0], scal[1]))
wgt = math.log(re_tau / float(lo["Re_tau"])) / math.log(float(hi["Re_tau"]) / float(lo["Re_tau"]))
between = lambda a, b: (1 - wgt) * a + wgt * b
ubp_closed = between(float(lo["Ub_plus"]), float(hi["Ub_plus"]))
ucp_closed = between(float(lo["Uc_plus"]), float(hi["Uc_plus"]))
cf_closed = 2 / ubp_closed**2
print(f"open channel, {start:.2f}-{t_end:.2f} s = {T * utau / h:.1f} h/u_tau: Re_tau {re_tau:.1f}, "
      f"C_f {cf:.5f} +- {se:.5f}, U_b+ {ub / utau:.2f}")
print(f"closed channel (MKM, Re_tau {lo['Re_tau']}-{hi['Re_tau']} interpolated in ln Re_tau): "
      f"C_f {cf_closed:.5f}, U_b+ {ubp_closed:.2f}, U_c+ {ucp_closed:.2f}; "
      f"open/closed C_f {100 * (cf / cf_closed - 1):+.1f} %")

def table(name):
    return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(
        l for l in open(data / name) if not l.startswith("#"))]
def at(tab, yp):
    for a, b in zip(tab, tab[1:]):
        if a["y_plus"] <= yp <= b["y_plus"]:
            s = (yp - a["y_plus"]) / (b["y_plus"] - a["y_plus"])
            return (1 - s) * a["U_plus"] + s * b["U_plus"]
    return float("nan")
files = {178.12: "mkm1999_retau180_profiles.csv", 392.24: "mkm1999_retau395_profiles.csv"}
tab_lo, tab_hi = (table(files[float(r["Re_tau"])]) if float(r["Re_tau"]) in files else None for r in (lo, hi))
def profile(run_dir):
    return [{k: float(v) for k, v in r.items()} for r in csv.DictReader(
        l for l in open(run_dir / "snapshots/fluid_profiles.csv") if not l.startswith("#"))]
def les_at(prof, ut, yp):
    for a, b in zip(prof, prof[1:]):
        ya, yb = a["y"] * ut / nu, b["y"] * ut / nu
        if ya <= yp <= yb:
            s = (yp - ya) / (yb - ya)
            return ((1 - s) * a["U"] + s * b["U"]) / ut
    return float("nan")
prof = profile(run)
closed_les = None
if len(sys.argv) > 4:
    crun = Path(sys.argv[3])
    ccfg = tomllib.loads((crun / "config.toml").read_text())
    if ccfg["fluid"]["u_bulk"] != ub or ccfg["fluid"]["nu"] != nu:
        sys.exit("open_vs_closed.py: the closed run needs the open run's u_bulk and nu")
    hc = ccfg["grid"]["ly"] / 2
    cut, ccf, cse, cT, ct_end = friction(crun, float(sys.argv[4]), hc, ub, ccfg["fluid"].get("rho", 1000.0))
    cprof = [p for p in profile(crun) if p["y"] <= hc]
    closed_les = (cprof, cut)
    print(f"closed-channel LES {crun}, h = {hc:g} m, {sys.argv[4]}-{ct_end:.2f} s = {cT * cut / hc:.1f} h/u_tau: "
          f"Re_tau {cut * hc / nu:.1f}, C_f {ccf:.5f} +- {cse:.5f}, U_b+ {ub / cut:.2f}; "
          f"open/closed LES C_f {100 * (cf / ccf - 1):+.1f} %")
print("y+        U+ open   U+ closed DNS   difference" + ("   U+ closed LES   difference" if closed_les else ""))
def row(label, o, d, c):
    line = f"{label:<9} {o:8.2f} {d:14.2f}   {100 * (o / d - 1):+.1f} %"
    if closed_les:
        line += f"   {c:13.2f}   {100 * (o / c - 1):+.1f} %"
    print(line)
for yp in (5, 10, 30, 100):
    closed = between(at(tab_lo, yp), at(tab_hi, yp)) if tab_lo and tab_hi else float("nan")
    row(yp, les_at(prof, utau, yp), closed, les_at(*closed_les, yp) if closed_les else 0)
# The open run's top cell centre (half a cell below the surface) against the closed centre line.
row("surface", prof[-1]["U"] / utau, ucp_closed, closed_les[0][-1]["U"] / closed_les[1] if closed_les else 0)
