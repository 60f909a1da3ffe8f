#!/usr/bin/env python3
"""The Python module's per-call cost against C++: times the paper scene's steps through
`snakesim` (sim.step() one call a step, and sim.run(20 s) in one call) and the same steps of the
C++ facade (snakesim_bench BM_SimulationStep / BM_SimulationRun), and a trivial Python
snakesim.Controller against the same zero references held in C++ (sim.run(20 s) both),
alternating A B A B on this noisy machine and keeping each side's minimum. With --cpu, process CPU time instead of wall
time on both sides (steadier when other jobs share the cores).

    PYTHONPATH=build/python /usr/bin/python3 tools/bench_python.py [--cpu] [--controller] [build/snakesim_bench] [ROUNDS]

--controller: only the Python controller against the references held in C++.
"""
import json
import pathlib
import subprocess
import sys
import time

import numpy as np

import snakesim

ROOT = pathlib.Path(__file__).resolve().parents[1]
PAPER = str(ROOT / "assets" / "scenes" / "paper.json")
STEPS = 20000  # 20 s after a 2 s warm-up, as BM_PaperStep
CPU = "--cpu" in sys.argv
clock = time.process_time if CPU else time.perf_counter


def python_step():
    sim = snakesim.Simulation(snakesim.load_scene(PAPER))
    sim.run(2.0)
    step = sim.step
    t0 = clock()
    for _ in range(STEPS):
        step()
    return 1e6 * (clock() - t0) / STEPS


def python_run():
    sim = snakesim.Simulation(snakesim.load_scene(PAPER))
    sim.run(2.0)
    t0 = clock()
    sim.run(20.0)
    return 1e6 * (clock() - t0) / STEPS


class Trivial(snakesim.Controller):
    """The cheapest Python controller: the same zero references every step."""
    kind = "references"

    def __init__(self, joints):
        self.h = np.zeros(joints)
        self.v = np.zeros(joints)

    def command(self, t, q, u):
        return self.h, self.v


def held_run(python_controller):
    """sim.run(20 s) with zero references: from a trivial Python controller (called at every
    step through the Controller seam) or held in C++ (set_joint_reference): the same physics."""
    sim = snakesim.Simulation(snakesim.load_scene(PAPER))
    joints = sim.links - 1
    if python_controller:
        sim.set_controller(Trivial(joints))
    else:
        sim.set_joint_reference(np.zeros(joints), np.zeros(joints))
    sim.run(2.0)
    t0 = clock()
    sim.run(20.0)
    return 1e6 * (clock() - t0) / STEPS


def python_call():
    """sim.step(0): the Python -> C++ call and step()'s own bookkeeping, no physics."""
    import timeit
    sim = snakesim.Simulation(snakesim.load_scene(PAPER))
    sim.run(0.1)
    f = sim.step
    n = 200000
    call = min(timeit.repeat(lambda: f(0), number=n, repeat=5, timer=clock)) / n
    empty = min(timeit.repeat(lambda: None, number=n, repeat=5, timer=clock)) / n
    return 1e6 * (call - empty)


def cpp(bench, name):
    out = subprocess.run([bench, f"--benchmark_filter={name}/", "--benchmark_format=json"],
                         capture_output=True, text=True, check=True).stdout
    runs = [b for b in json.loads(out)["benchmarks"] if b.get("run_type") == "iteration"]
    key = "cpu_time" if CPU else "real_time"
    if name == "BM_SimulationRun":
        return min(1e3 * b[key] / STEPS for b in runs)  # ms per 20000 steps -> us
    return min(b[key] for b in runs)


def main():
    args = [a for a in sys.argv[1:] if a not in ("--cpu", "--controller")]
    bench = args[0] if args else str(ROOT / "build" / "snakesim_bench")
    rounds = int(args[1]) if len(args) > 1 else 3
    best = {}
    if "--controller" in sys.argv:  # the controller pair alone (no snakesim_bench needed)
        for _ in range(rounds):
            for key, python_controller in [("held_cpp", False), ("held_py", True)]:
                best[key] = min(best.get(key, float("inf")), held_run(python_controller))
        print(f"paper scene, {STEPS} steps, minimum of {rounds} alternating rounds "
              f"({'CPU' if CPU else 'wall'} time):")
        print(f"  run(20), zero references held in C++ : {best['held_cpp']:6.2f} us a step")
        print(f"  run(20), trivial Python Controller   : {best['held_py']:6.2f} us a step")
        print(f"  Python controller overhead           : {best['held_py'] - best['held_cpp']:+6.2f} "
              "us a step (limit +5 us)")
        return 0
    for _ in range(rounds):
        for key, f in [("cpp_step", lambda: cpp(bench, "BM_SimulationStep")),
                       ("py_step", python_step),
                       ("cpp_run", lambda: cpp(bench, "BM_SimulationRun")),
                       ("py_run", python_run),
                       ("py_call", python_call),
                       ("held_cpp", lambda: held_run(False)),
                       ("held_py", lambda: held_run(True))]:
            best[key] = min(best.get(key, float("inf")), f())
    print(f"paper scene, {STEPS} steps, minimum of {rounds} alternating rounds "
          f"({'CPU' if CPU else 'wall'} time):")
    print(f"  sim.step() from Python : {best['py_step']:6.2f} us a step")
    print(f"  Simulation::step(1) C++: {best['cpp_step']:6.2f} us a step")
    print(f"  per-call overhead      : {best['py_step'] - best['cpp_step']:+6.2f} us (limit +2 us)")
    print(f"  sim.step(0) call alone : {best['py_call']:6.2f} us (the overhead without the step's noise)")
    print(f"  sim.run(20) from Python: {best['py_run']:6.2f} us a step")
    print(f"  Simulation::run(20) C++: {best['cpp_run']:6.2f} us a step")
    print(f"  run overhead           : {best['py_run'] - best['cpp_run']:+6.2f} us a step")
    print(f"  run(20), zero references held in C++   : {best['held_cpp']:6.2f} us a step")
    print(f"  run(20), trivial Python Controller     : {best['held_py']:6.2f} us a step")
    print(f"  Python controller overhead             : {best['held_py'] - best['held_cpp']:+6.2f} us "
          "a step (limit +5 us)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
