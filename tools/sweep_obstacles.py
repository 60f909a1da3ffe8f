#!/usr/bin/env python3
"""Sweep obstacle layouts of the paper's scene (assets/scenes/paper.json) for forward progress.

Each candidate keeps the paper's ten radii in order and places obstacle j (1-based) at
x_j = x0 + spacing (j - 1) (mode "alt": alternately left and right of the x axis, first side
`first`), or pairs (2k-1, 2k) on both sides at the same x (mode "pairs", spacing between pairs),
with the surface of every obstacle `gap` m from the x axis: |y_j| = gap + r_j.
Every candidate runs from several perturbed starts (start y, heading), since obstacle runs are
chaotic; the score is the worst and the mean x progress of the CG.

Usage: tools/sweep_obstacles.py [--exe build-scene/snakesim] [--jobs 2] [--duration 20]
       [--grid gap=0.12,0.15 spacing=0.6,0.8 x0=-1.2 mode=alt first=1] [--starts 5]
Candidate scenes and run folders go to /tmp/sweep_obstacles/. Python 3 standard library only.
"""
import argparse
import concurrent.futures as cf
import itertools
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
RADII = [0.05, 0.2, 0.02, 0.05, 0.3, 0.05, 0.2, 0.1, 0.05, 0.25]
# Perturbed starts: (dy [m], heading [deg]); the first is the unperturbed scene.
STARTS = [(0.0, 0.0), (1e-6, 0.0), (-1e-6, 0.0), (0.0, 1e-4), (0.0, -1e-4),
          (2e-6, 0.0), (0.0, 2e-4)]


def layout(gap, spacing, x0, mode="alt", first=1, stagger=0.0):
    """The ten obstacles of a candidate."""
    obs = []
    for j, r in enumerate(RADII):
        if mode == "alt":
            side = first if j % 2 == 0 else -first
            x = x0 + spacing * j
        elif mode == "pairs":
            side = first if j % 2 == 0 else -first
            # pair k = j // 2 at x0 + spacing k; the second of a pair shifted by `stagger`
            x = x0 + spacing * (j // 2) + (stagger if j % 2 else 0.0)
        else:
            raise ValueError(mode)
        y = side * (gap + r)
        obs.append({"shape": "cylinder", "center": [round(x, 4), round(y, 4)], "radius": r})
    return obs


def scene_text(base, obstacles, dy, heading_deg, duration):
    s = json.loads(json.dumps(base))
    s["obstacles"] = obstacles
    s["snake"]["start"]["position"] = [0.0, dy]
    s["snake"]["start"]["heading_deg"] = heading_deg
    s["simulation"]["duration"] = duration
    return json.dumps(s, indent=1)


def run_one(exe, path, out):
    r = subprocess.run([exe, "run", path, "--out", out, "--quiet"], capture_output=True, text=True)
    if r.returncode != 0:
        return {"error": r.stderr.strip()[:300]}
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--exe", default=os.path.join(ROOT, "build-scene", "snakesim"))
    ap.add_argument("--base", default=os.path.join(ROOT, "assets", "scenes", "paper.json"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--starts", type=int, default=5)
    ap.add_argument("--scale", type=float, default=1.0,
                    help="multiply the start perturbations by this (e.g. 1000: 1 mm, 0.1 deg)")
    ap.add_argument("--grid", nargs="*", default=[],
                    help="key=v1,v2 with keys gap, spacing, x0, mode, first, stagger")
    ap.add_argument("--tmp", default="/tmp/sweep_obstacles")
    ap.add_argument("--json", help="write all results to this file")
    a = ap.parse_args()

    grid = {"gap": [0.15], "spacing": [0.58], "x0": [-1.2], "mode": ["alt"], "first": [1],
            "stagger": [0.0]}
    for g in a.grid:
        k, v = g.split("=", 1)
        if k not in grid:
            sys.exit(f"unknown grid key {k}")
        grid[k] = [x if k == "mode" else (int(x) if k == "first" else float(x))
                   for x in v.split(",")]
    with open(a.base) as f:
        base = json.load(f)
    os.makedirs(a.tmp, exist_ok=True)
    keys = list(grid)
    cands = [dict(zip(keys, vals)) for vals in itertools.product(*(grid[k] for k in keys))]
    jobs = []
    for ci, c in enumerate(cands):
        obs = layout(**c)
        for si, (dy, hd) in enumerate(STARTS[:a.starts]):
            dy, hd = dy * a.scale, hd * a.scale
            path = os.path.join(a.tmp, f"c{ci:03d}_s{si}.json")
            with open(path, "w") as f:
                f.write(scene_text(base, obs, dy, hd, a.duration))
            jobs.append((ci, si, path, os.path.join(a.tmp, f"c{ci:03d}_s{si}")))
    res = {}
    with cf.ThreadPoolExecutor(a.jobs) as ex:
        futs = {ex.submit(run_one, a.exe, p, o): (ci, si) for ci, si, p, o in jobs}
        for fu in cf.as_completed(futs):
            res[futs[fu]] = fu.result()
    rows = []
    for ci, c in enumerate(cands):
        dx, pen, unc = [], 0.0, 0
        for si in range(min(a.starts, len(STARTS))):
            s = res[(ci, si)]
            if "error" in s or s.get("stop_reason") != "completed":
                dx.append(float("nan"))
                continue
            dx.append(s["cg_end"][0] - s["cg_start"][0])
            pen = max(pen, s["max_penetration"])
            unc += s["solver"]["unconverged_steps"]
        ok = [d for d in dx if d == d]
        rows.append({"cand": c, "dx": dx, "min": min(ok) if ok else float("nan"),
                     "mean": sum(ok) / len(ok) if ok else float("nan"),
                     "max_penetration": pen, "unconverged": unc,
                     "obstacles": layout(**c)})
    rows.sort(key=lambda r: -(r["min"] if r["min"] == r["min"] else -1e9))
    for r in rows:
        c = r["cand"]
        print(f"{c['mode']:5s} first={c['first']:+d} gap={c['gap']:.3f} spacing={c['spacing']:.3f} "
              f"x0={c['x0']:+.2f} stagger={c['stagger']:.2f}  min {r['min']:+.3f}  "
              f"mean {r['mean']:+.3f}  dx " + " ".join(f"{d:+.2f}" for d in r["dx"]) +
              f"  pen {r['max_penetration']:.2e}  unconv {r['unconverged']}", flush=True)
    if a.json:
        with open(a.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
