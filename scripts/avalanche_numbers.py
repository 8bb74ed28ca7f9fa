#!/usr/bin/python3
"""The numbers docs/avalanche.md and the README quote for a finished avalanche run, measured
from the run directory, so that the docs are regenerated rather than edited by hand:

  settling time      "[bed.settle] settled at t = T s" in RUN_DIR/log.txt (the release starts
                     there: times of the run count from the start of settling)
  settled column     top of the highest mobile grain (centre + radius) in the first snapshot
                     at or after the end of settling
  end, max |u|       time and fastest mobile grain of the last snapshot; the stop criterion
                     from the log
  repose angle       `sandflow analyze repose` with fit windows of 10, 20 (default), 30 d_p
  run-out            last profile bin standing a grain diameter above the bed; farthest grain
  heap height        top of the highest mobile grain in the last snapshot

Prints the table row of docs/avalanche.md ("## Result") and the figures of its text.

usage: /usr/bin/python3 scripts/avalanche_numbers.py RUN_DIR [--sandflow build/sandflow]
"""
import argparse
import glob
import json
import os
import re
import subprocess
import sys
import tempfile

import h5py
import numpy as np


def snapshots(run_dir):
    files = glob.glob(os.path.join(run_dir, "snapshots", "particles_*.h5"))
    key = lambda f: int(re.search(r"particles_(\d+)\.h5$", f).group(1))
    return sorted(files, key=key)


def read(path):
    with h5py.File(path, "r") as f:
        mobile = f["kind"][...] == 0
        return {
            "time": float(f.attrs["time"]),
            "pos": f["position"][...][mobile],
            "vel": f["velocity"][...][mobile],
            "radius": f["radius"][...][mobile],
        }


def repose(sandflow, run_dir, window):
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "repose.json")
        subprocess.run([sandflow, "analyze", "repose", run_dir, "--window", str(window),
                        "--json", out], check=True, stdout=subprocess.DEVNULL)
        with open(out) as f:
            return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--sandflow", default=os.path.join(os.path.dirname(__file__), "..", "build",
                                                       "sandflow"))
    a = ap.parse_args()
    log = open(os.path.join(a.run_dir, "log.txt")).read()
    settle = re.findall(r"\[bed\.settle\] settled at t = ([0-9.eE+-]+) s", log)
    stop = re.findall(r"finished when every mobile grain has \|u\| < ([0-9.eE+-]+) m/s", log)
    files = snapshots(a.run_dir)
    if not files:
        sys.exit(f"avalanche_numbers: no particle snapshots in {a.run_dir}/snapshots")
    # The settled column: the first snapshot at or after the end of settling (a snapshot is
    # written at every stage boundary); the first of all when the log has no settling.
    t_release = float(settle[-1]) if settle else 0.0
    frames = [read(f) for f in (files[0], files[-1])]
    for f in files:
        frame = read(f)
        if frame["time"] >= t_release - 1e-9:
            frames[0] = frame
            break
    first, last = frames
    column = np.max(first["pos"][:, 1] + first["radius"])
    speed = np.max(np.linalg.norm(last["vel"], axis=1))
    top = np.max(last["pos"][:, 1] + last["radius"])
    farthest = np.max(last["pos"][:, 0] + last["radius"])
    fits = {w: repose(a.sandflow, a.run_dir, w) for w in (10, 20, 30)}
    d = fits[20]["diameter"]
    x, h = np.array(fits[20]["profile_x"]), np.array(fits[20]["profile_h"])
    bed = np.min(h)
    front = np.max(x[h > bed + d]) if np.any(h > bed + d) else float("nan")
    # The run's own account of how it ended: the stop criterion, t_end, or a signal.
    if "interrupted by a signal" in log.rsplit("stage", 1)[-1]:
        crit = "stopped by a signal before the stop criterion"
    else:
        crit = f"every grain < {float(stop[-1]):.0e} m/s" if stop else "t_end"
    case = re.search(r"case '[^']*' from (\S+),", log)
    label = f"{case.group(1) if case else a.run_dir} (dry)"
    angles = " | ".join(f"{fits[w]['repose_angle_deg']:.1f}°" for w in (20, 10, 30))
    print("| run | grains | end | max \\|u\\| at end | window 20 d_p (default) | 10 d_p | 30 d_p |")
    print(f"| {label} | {len(last['radius']):,} | t = {last['time']:.3f} s, {crit} | "
          f"{speed:.1e} m/s | {angles} |")
    print(f"settling: {float(settle[-1]):.3f} s" if settle else "settling: not settled (see log)")
    print(f"settled column: {column * 1e3:.1f} mm high")
    print(f"at rest: t = {last['time']:.3f} s ({last['time'] - t_release:.3f} s after the release); heap {top * 1e3:.1f} mm high; front at x = "
          f"{front * 1e3:.0f} mm, farthest grain at x = {farthest * 1e3:.0f} mm")


if __name__ == "__main__":
    main()
