#!/usr/bin/env python3
"""Writes assets/scenes/dense_field.json: 120 vertical cylinders on a jittered grid.

Deterministic (fixed seed, Python's Mersenne Twister), standard library only:
    python3 tools/make_dense_field.py [--out PATH] [--seed N]

The field covers x in [-2, 12] m, y in [-3, 3] m with a 15 x 10 grid of cells. Each cell may
hold one cylinder of radius 0.05-0.25 m placed at random inside the cell (at least MARGIN from
its walls, so no two cylinders overlap). Cylinders that would reach into the start area around
the straight snake (11 links of 0.269 m along +x, CG at the origin) are dropped, and COUNT of
the remaining cells are kept.
"""
import argparse
import json
import os
import random

X_RANGE = (-2.0, 12.0)          # m
Y_RANGE = (-3.0, 3.0)           # m
COLUMNS, ROWS = 15, 10          # cells 0.933 m x 0.6 m
RADIUS_RANGE = (0.05, 0.25)     # m
MARGIN = 0.02                   # m, least clearance between a cylinder and its cell walls
CLEAR = (-1.9, 1.9, -0.55, 0.55)  # start area kept free: x_min, x_max, y_min, y_max [m]
COUNT = 120


def clear_of_start(x, y, r):
    x0, x1, y0, y1 = CLEAR
    dx = max(x0 - x, 0.0, x - x1)
    dy = max(y0 - y, 0.0, y - y1)
    return dx * dx + dy * dy > r * r


def make(seed):
    rng = random.Random(seed)
    cw = (X_RANGE[1] - X_RANGE[0]) / COLUMNS
    ch = (Y_RANGE[1] - Y_RANGE[0]) / ROWS
    candidates = []
    for i in range(COLUMNS):
        for j in range(ROWS):
            r = rng.uniform(*RADIUS_RANGE)
            hx = cw / 2 - r - MARGIN
            hy = ch / 2 - r - MARGIN
            assert hx >= 0 and hy >= 0, "cell too small for the radius"
            x = X_RANGE[0] + (i + 0.5) * cw + rng.uniform(-hx, hx)
            y = Y_RANGE[0] + (j + 0.5) * ch + rng.uniform(-hy, hy)
            if clear_of_start(x, y, r):
                candidates.append((round(x, 4), round(y, 4), round(r, 4)))
    assert len(candidates) >= COUNT, f"only {len(candidates)} cells outside the start area"
    kept = sorted(rng.sample(candidates, COUNT))
    return kept


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=os.path.join(here, "..", "assets", "scenes",
                                                      "dense_field.json"))
    parser.add_argument("--seed", type=int, default=20240601)
    args = parser.parse_args()

    obstacles = [{"shape": "cylinder", "center": [x, y], "radius": r}
                 for (x, y, r) in make(args.seed)]
    scene = {
        "description": (f"{COUNT} cylinders (radius {RADIUS_RANGE[0]}-{RADIUS_RANGE[1]} m) on a "
                        f"jittered grid over x in [{X_RANGE[0]:g}, {X_RANGE[1]:g}] m, y in "
                        f"[{Y_RANGE[0]:g}, {Y_RANGE[1]:g}] m, start area kept clear. Generated "
                        f"by tools/make_dense_field.py --seed {args.seed}; do not edit by hand."),
        "snake": {"start": {"position": [0.0, 0.0], "heading_deg": 0.0, "height": 0.0,
                            "velocity": [0.0, 0.0, 0.0]}},
        "gait": {"type": "lateral_undulation", "amplitude_deg": 30, "frequency_deg_per_s": 60,
                 "phase_offset_deg": 50, "direction_deg": 0},
        "ground": {"friction": 0.05},
        "simulation": {"duration": 20.0, "dt": 0.001, "sample_rate": 100},
    }
    # One section and one obstacle a line keeps the file readable and its diffs small.
    sections = [f"  {json.dumps(k)}: {json.dumps(v)}" for k, v in scene.items()]
    rows = ",\n".join("    " + json.dumps(o) for o in obstacles)
    text = "{\n" + ",\n".join(sections) + ',\n  "obstacles": [\n' + rows + "\n  ]\n}\n"
    json.loads(text)  # still valid JSON
    tmp = args.out + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, args.out)
    print(f"wrote {args.out}: {len(obstacles)} cylinders")


if __name__ == "__main__":
    main()
