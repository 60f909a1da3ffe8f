#!/usr/bin/env python3
"""A contact-reactive controller written in Python: the lateral undulation of eq. (63), whose
amplitude grows when the obstacles push less on the snake (read from sim.contacts() at every
step), so the snake pushes harder against the pegs it has lost.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/contact_reactive.py \
        [--scene assets/scenes/paper.json] [--duration 10]

Prints x_CG and the mean obstacle force every second, for the reactive controller and for the
fixed gait.
"""
import argparse
import math
import pathlib
import sys

import numpy as np

try:
    import snakesim
except ImportError as e:
    sys.exit(f"contact_reactive: cannot import snakesim ({e}); run with "
             "PYTHONPATH=build/python /usr/bin/python3 (or from the installed prefix)")

ROOT = pathlib.Path(__file__).resolve().parents[2]


def obstacle_force(sim):
    """Sum of the normal forces of the obstacles on the snake in the last step [N]."""
    c = sim.contacts()
    pegs = np.char.startswith(c["target"], "obstacle_")
    return float(c["fn"][pegs].sum())


class Reactive(snakesim.Controller):
    """alpha_h,i = A(t) sin(omega t + i delta) [rad], A between A_min and A_max: it grows at
    `gain` rad/s while the obstacle force is below `wanted` [N] and shrinks back above it."""
    kind = "references"

    def __init__(self, sim, A_min=math.radians(25), A_max=math.radians(45), wanted=60.0,
                 gain=math.radians(10)):
        self.sim, self.A, self.A_min, self.A_max = sim, A_min, A_min, A_max
        self.wanted, self.gain = wanted, gain
        self.omega, self.delta = math.radians(60), math.radians(50)
        self.t_last = 0.0
        self.forces = []

    def command(self, t, q, u):
        F = obstacle_force(self.sim)  # the previous step's contacts
        self.forces.append(F)
        dt, self.t_last = t - self.t_last, t
        step = self.gain * dt * (1.0 if F < self.wanted else -1.0)
        self.A = min(self.A_max, max(self.A_min, self.A + step))
        i = np.arange(self.sim.links - 1)
        return self.A * np.sin(self.omega * t + i * self.delta), np.zeros(self.sim.links - 1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scene", default=str(ROOT / "assets" / "scenes" / "paper.json"))
    ap.add_argument("--duration", type=float, default=10.0)
    a = ap.parse_args()
    reactive = snakesim.Simulation(snakesim.load_scene(a.scene))
    fixed = snakesim.Simulation(snakesim.load_scene(a.scene))
    ctrl = Reactive(reactive)
    reactive.set_controller(ctrl)
    print(" t [s]   x_CG reactive [m]  A [deg]  F_obst [N] |  x_CG fixed gait [m]")
    for k in range(int(a.duration)):
        reactive.run(1.0)  # one command() call a step, at its midpoint
        fixed.run(1.0)
        F = np.mean(ctrl.forces[-1000:]) if ctrl.forces else 0.0
        print(f"{reactive.time:5.1f}   {reactive.cg[0]:14.4f}   {math.degrees(ctrl.A):7.2f}"
              f"  {F:9.2f}  |  {fixed.cg[0]:14.4f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
