#!/usr/bin/env python3
"""A run folder written from Python and plotted: snakesim.run writes exactly the files of
`snakesim run` (here with a Python controller, which scene.json and summary.json name under
external_controller), then `snakesim plot DIR` draws its figures and matplotlib one more.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/run_folder.py \
        [--out py_run] [--duration 5] [--snakesim build/snakesim]
"""
import argparse
import math
import pathlib
import shutil
import subprocess
import sys

import numpy as np

try:
    import snakesim
except ImportError as e:
    sys.exit(f"run_folder: cannot import snakesim ({e}); run with "
             "PYTHONPATH=build/python /usr/bin/python3 (or from the installed prefix)")

ROOT = pathlib.Path(__file__).resolve().parents[2]


class Sidewind(snakesim.Controller):
    """Horizontal and vertical waves a quarter period apart (references, rad)."""
    kind = "references"

    def __init__(self, joints):
        self.i = np.arange(joints)

    def command(self, t, q, u):
        phase = math.radians(60) * t + self.i * math.radians(50)
        return math.radians(30) * np.sin(phase), math.radians(10) * np.cos(phase)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scene", default=str(ROOT / "assets" / "scenes" / "open_ground.json"))
    ap.add_argument("--out", default="py_run")
    ap.add_argument("--duration", type=float, default=5.0)
    ap.add_argument("--snakesim", default=shutil.which("snakesim") or str(ROOT / "build" / "snakesim"))
    a = ap.parse_args()
    scene = snakesim.load_scene(a.scene)
    summary = snakesim.run(scene, out=a.out, controller=Sidewind(scene.links - 1),
                           duration=a.duration, outputs="all")
    print(f"{a.out}: {summary['steps']} steps, status {summary['status']}, "
          f"distance {summary['distance']:.4f} m, driven by {summary['external_controller']['name']}")
    if pathlib.Path(a.snakesim).exists():
        subprocess.run([a.snakesim, "plot", a.out], check=True)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed (apt-get install python3-matplotlib): no extra plot")
        return 0
    traj = np.genfromtxt(pathlib.Path(a.out) / "trajectory.csv", delimiter=",", names=True)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(traj["x_cg"], traj["y_cg"])
    ax.set_xlabel("x_CG [m]")
    ax.set_ylabel("y_CG [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title("CG path, Python controller")
    fig.savefig(pathlib.Path(a.out) / "cg_path_matplotlib.png", dpi=100)
    print(f"{a.out}/cg_path_matplotlib.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
