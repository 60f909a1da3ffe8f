#!/usr/bin/env python3
"""A save/restore "what if" study: run the paper's snake for a while, save the state, then try
several gait amplitudes from that very state (restore before each), and compare how far each
gets. Every branch starts from the same bits: restore(snap) then step() repeats exactly the
steps that followed save().

    PYTHONPATH=build/python /usr/bin/python3 examples/python/what_if.py \
        [--scene assets/scenes/paper.json] [--before 4] [--after 3] [--amplitudes 15,30,45]
"""
import argparse
import math
import pathlib
import sys

import numpy as np

try:
    import snakesim
except ImportError as e:
    sys.exit(f"what_if: cannot import snakesim ({e}); run with "
             "PYTHONPATH=build/python /usr/bin/python3 (or from the installed prefix)")

ROOT = pathlib.Path(__file__).resolve().parents[2]


class Serpenoid(snakesim.Controller):
    """Eq. (63) with amplitude A [rad], omega 60 deg/s, delta 50 deg (the paper's gait)."""
    kind = "references"

    def __init__(self, joints, A):
        self.i, self.A = np.arange(joints), A

    def command(self, t, q, u):
        return (self.A * np.sin(math.radians(60) * t + self.i * math.radians(50)),
                np.zeros(len(self.i)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scene", default=str(ROOT / "assets" / "scenes" / "paper.json"))
    ap.add_argument("--before", type=float, default=4.0, help="seconds before the branch point")
    ap.add_argument("--after", type=float, default=3.0, help="seconds of each branch")
    ap.add_argument("--amplitudes", default="15,30,45", help="A_h of each branch [deg]")
    a = ap.parse_args()
    sim = snakesim.Simulation(snakesim.load_scene(a.scene))
    sim.run(a.before)
    snap = sim.save()
    start = sim.cg
    print(f"branch point t = {snap.time:.3f} s, CG at ({start[0]:.4f}, {start[1]:.4f}) m")
    for A in [float(x) for x in a.amplitudes.split(",")]:
        sim.restore(snap)
        sim.set_controller(Serpenoid(sim.links - 1, math.radians(A)))
        sim.run(a.after)
        d = sim.cg - start
        print(f"  A_h = {A:5.1f} deg: dx = {d[0]:+.4f} m, dy = {d[1]:+.4f} m in {a.after} s, "
              f"energy {sim.summary()['energy']['actuator_energy']:.2f} J so far")
    sim.restore(snap)  # and the scene's own gait from the same point, twice: the same bits
    sim.set_controller(None)
    sim.run(a.after)
    first = sim.q
    sim.restore(snap)
    sim.run(a.after)
    print(f"  the scene's gait, twice from the snapshot: identical = {np.array_equal(first, sim.q)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
