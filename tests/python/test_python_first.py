# Controllers written in Python, save/restore/set_state/reset, run folders and frames from Python,
# one call at a time, Ctrl-C (issue 27; issue 26 items 7 and 9).
import json
import math
import os
import signal
import struct
import subprocess
import sys
import threading
import time
import zlib
from fractions import Fraction

import numpy as np
import pytest

import snakesim


def paper(scenes, **overrides):
    return snakesim.load_scene(str(scenes / "paper.json"), overrides=overrides or None)


def fma(a, b, c):
    """a * b + c rounded once, as the -mfma build evaluates eq. (63)'s phase."""
    return float(Fraction(a) * Fraction(b) + Fraction(c))


class Serpenoid(snakesim.Controller):
    """Eq. (63), the paper scene's lateral undulation, evaluated at t as given."""
    kind = "references"

    def __init__(self, joints):
        self.joints = joints
        self.calls = []

    def command(self, t, q, u):
        self.calls.append(t)
        A, omega, delta = math.radians(30.0), math.radians(60.0), math.radians(50.0)
        h = np.array([A * math.sin(fma(omega, t, i * delta)) for i in range(self.joints)])
        return h, np.zeros(self.joints)


def test_python_gait_controller_matches_the_built_in_gait(scenes):
    builtin, ours = snakesim.Simulation(paper(scenes)), snakesim.Simulation(paper(scenes))
    c = Serpenoid(ours.links - 1)
    ours.set_controller(c)
    assert ours.controller is c
    midpoints = []
    worst = 0.0
    for _ in range(1000):
        midpoints.append(ours.next_midpoint)
        ours.step()
        builtin.step()
        worst = max(worst, float(np.abs(ours.q[:, :3] - builtin.q[:, :3]).max()))
    assert ours.time == builtin.time == 1.0
    assert worst < 1e-6, f"largest CG difference {worst:.3g} m"
    # Exactly once per step, at the step's midpoint t_M.
    assert c.calls == midpoints
    # The snake really moved under it (not two snakes lying still).
    assert np.abs(ours.joint_angles()[:, 0]).max() > 0.2
    ours.set_controller(None)
    assert ours.controller is None


def test_controller_sees_midpoint_poses_and_start_velocities(scenes):
    sim = snakesim.Simulation(paper(scenes))
    sim.run(0.5)
    seen = {}

    class Look(snakesim.Controller):
        def command(self, t, q, u):
            seen.update(t=t, q=q.copy(), u=u.copy())
            return np.zeros(10), np.zeros(10)

    q_A, u_A = sim.q, sim.u
    sim.set_controller(Look())
    sim.step()
    assert seen["q"].shape == (11, 7) and seen["u"].shape == (11, 6)
    assert np.array_equal(seen["u"], u_A)
    # q_M = q_A + dt/2 F(q_A) u_A: the CGs moved by dt/2 v_A.
    np.testing.assert_allclose(seen["q"][:, :3], q_A[:, :3] + 0.5 * sim.dt * u_A[:, :3],
                               atol=1e-15)


def test_torque_controller_bends_the_joints(scenes):
    sim = snakesim.Simulation(paper(scenes))

    class Bend(snakesim.Controller):
        kind = "torques"

        def command(self, t, q, u):
            tau_h = np.zeros(10)
            tau_h[4] = 1.0  # N m on joint 4 alone; no PD law holds the others
            return tau_h, np.zeros(10)

    sim.set_controller(Bend())
    sim.run(0.5)
    a = np.abs(sim.joint_angles()[:, 0])
    assert np.argmax(a) == 4 and a[4] > 0.05


def test_exception_in_command_propagates_unchanged_with_the_last_state(scenes):
    sim = snakesim.Simulation(paper(scenes))
    sim.run(0.2)
    before = (sim.time, sim.steps, sim.q, sim.u)

    class Boom(Exception):
        pass

    class Raise(snakesim.Controller):
        def __init__(self):
            self.n = 0

        def command(self, t, q, u):
            self.n += 1
            if self.n == 3:
                raise Boom("at the third step")
            return np.zeros(10), np.zeros(10)

    sim.set_controller(Raise())
    with pytest.raises(Boom, match="third step"):
        sim.run(1.0)
    assert sim.steps == before[1] + 2 and abs(sim.time - (before[0] + 0.002)) < 1e-12
    sim.set_controller(Raise())
    sim.controller.n = 2
    t, q, u = sim.time, sim.q, sim.u
    with pytest.raises(Boom):
        sim.step()
    assert sim.time == t and np.array_equal(sim.q, q) and np.array_equal(sim.u, u)
    # The simulation goes on afterwards.
    sim.set_controller(None)
    sim.step(5)
    assert sim.steps == before[1] + 7


@pytest.mark.parametrize("ret, message", [
    ((np.zeros(3), np.zeros(10)), r"alpha_h: expected shape \(10,\), got \(3,\)"),
    ((np.zeros(10), np.zeros((10, 1))), r"alpha_v: expected shape \(10,\), got \(10, 1\)"),
    (np.zeros(10), r"must return \(alpha_h, alpha_v\)"),
    ((np.zeros(10), np.zeros(10), np.zeros(10)), r"must return"),
    ((np.zeros(10), np.full(10, np.nan)), r"not a finite number"),
])
def test_wrong_controller_output_raises_value_error_naming_the_shape(scenes, ret, message):
    sim = snakesim.Simulation(paper(scenes))

    class Wrong(snakesim.Controller):
        def command(self, t, q, u):
            return ret

    sim.set_controller(Wrong())
    with pytest.raises(ValueError, match=message):
        sim.step()
    assert sim.steps == 0 and sim.time == 0.0


def test_torque_shapes_are_named_as_torques(scenes):
    sim = snakesim.Simulation(paper(scenes))

    class T(snakesim.Controller):
        kind = "torques"

        def command(self, t, q, u):
            return [0.0] * 10, [0.0] * 9

    sim.set_controller(T())
    with pytest.raises(ValueError, match=r"tau_v: expected shape \(10,\), got \(9,\)"):
        sim.step()


def test_bad_controller_kind_and_missing_command(scenes):
    sim = snakesim.Simulation(paper(scenes))

    class K(snakesim.Controller):
        kind = "angles"

    with pytest.raises(ValueError, match="references.*torques"):
        sim.set_controller(K())

    class NoCommand:
        kind = "references"

    with pytest.raises(TypeError, match="command"):
        sim.set_controller(NoCommand())
    with pytest.raises(NotImplementedError):
        sim.set_controller(snakesim.Controller())
        sim.step()


def test_a_controller_cannot_step_its_own_simulation(scenes):
    sim = snakesim.Simulation(paper(scenes))
    reads = []

    class Reentrant(snakesim.Controller):
        def command(self, t, q, u):
            reads.append(sim.time)  # reading is fine
            sim.step()
            return np.zeros(10), np.zeros(10)

    sim.set_controller(Reentrant())
    with pytest.raises(RuntimeError, match="one call at a time"):
        sim.step()
    assert reads == [0.0] and sim.steps == 0


@pytest.mark.parametrize("name", ["paper.json", "step.json"])
def test_restore_continues_bit_for_bit(scenes, name):
    sim = snakesim.Simulation(snakesim.load_scene(str(scenes / name)))
    sim.run(0.7)
    snap = sim.save()
    assert snap.time == sim.time and snap.steps == 700
    sim.run(0.5)
    after = (sim.time, sim.q, sim.u, sim.contacts(), sim.summary())
    sim.step(123)  # wander off, then come back
    sim.restore(snap)
    assert sim.time == snap.time and sim.steps == 700
    sim.run(0.5)
    assert sim.time == after[0]
    assert np.array_equal(sim.q, after[1]) and np.array_equal(sim.u, after[2])
    c = sim.contacts()
    assert all(np.array_equal(c[k], after[3][k]) for k in c)
    s, s0 = sim.summary(), after[4]
    for d in (s, s0):
        d.pop("wall_seconds")
        d.pop("step_microseconds", None)
    assert s == s0
    # A fresh simulation of the same scene takes the snapshot too.
    other = snakesim.Simulation(snakesim.load_scene(str(scenes / name)))
    other.restore(snap)
    other.run(0.5)
    assert np.array_equal(other.q, after[1]) and np.array_equal(other.u, after[2])


def test_restore_refuses_another_snake(scenes):
    snap = snakesim.Simulation(paper(scenes)).save()
    sim = snakesim.Simulation(paper(scenes, **{"snake.links": 5}))
    with pytest.raises(ValueError, match="11 links"):
        sim.restore(snap)


def test_set_state_and_reset(scenes):
    fresh = snakesim.Simulation(paper(scenes))
    q0, u0 = fresh.q, fresh.u
    fresh.run(0.5)
    sim = snakesim.Simulation(paper(scenes))
    sim.run(1.3)
    # reset: the scene's start, the same steps as a new simulation.
    sim.reset()
    assert sim.time == 0.0 and sim.steps == 0 and np.array_equal(sim.q, q0)
    assert sim.contacts()["link"].shape == (0,)
    sim.run(0.5)
    assert np.array_equal(sim.q, fresh.q) and np.array_equal(sim.u, fresh.u)
    assert sim.summary()["steps"] == 500
    # set_state to the start at t = 0: warm starts cleared, as at the start.
    sim.run(0.3)
    sim.set_state(q0, u0, t=0.0)
    assert sim.time == 0.0
    sim.run(0.5)
    assert np.array_equal(sim.q, fresh.q) and np.array_equal(sim.u, fresh.u)
    # t unchanged unless given; given, the steps end at t + k dt.
    t = sim.time
    q = sim.q
    q[:, 2] += 0.01  # lift the snake by 1 cm
    sim.set_state(q, sim.u)
    assert sim.time == t and np.array_equal(sim.q[:, :3], q[:, :3])
    steps = sim.steps
    sim.set_state(q, np.zeros((11, 6)), t=5.0)
    sim.step()
    assert sim.time == 5.0 + sim.dt and sim.steps == steps + 1
    # Euler parameters are normalised.
    q = sim.q
    q[:, 3:] *= 2.0
    sim.set_state(q, sim.u)
    np.testing.assert_allclose(np.linalg.norm(sim.q[:, 3:], axis=1), 1.0, atol=1e-15)


@pytest.mark.parametrize("q_shape, u_shape, message", [
    ((11, 6), (11, 6), r"q: expected shape \(11, 7\), got \(11, 6\)"),
    ((11, 7), (66,), r"u: expected shape \(11, 6\), got \(66,\)"),
])
def test_set_state_shapes(scenes, q_shape, u_shape, message):
    sim = snakesim.Simulation(paper(scenes))
    with pytest.raises(ValueError, match=message):
        sim.set_state(np.zeros(q_shape), np.zeros(u_shape))


def test_set_state_refuses_non_finite_and_zero_rotations(scenes):
    sim = snakesim.Simulation(paper(scenes))
    q = sim.q
    q[3, 0] = np.inf
    with pytest.raises(ValueError, match="finite"):
        sim.set_state(q, sim.u)
    q = sim.q
    q[4, 3:] = 0.0
    with pytest.raises(ValueError, match="link 4: the Euler parameters"):
        sim.set_state(q, sim.u)


def test_indices_are_zero_based(scenes):
    sim = snakesim.Simulation(paper(scenes))
    sim.run(3.0)  # touching the first obstacle
    c = sim.contacts()
    assert c["link"].min() == 0 and c["link"].max() == sim.links - 1
    assert c["link"].dtype == np.int64
    assert all(isinstance(v, np.ndarray) and v.shape == c["link"].shape for v in c.values())
    assert np.all(c["t"] == sim.time)
    assert c["target"].dtype.kind == "U" and c["mode"].dtype.kind == "U"
    assert sim.joint_angles().shape == (sim.links - 1, 2)
    # Link 0 is the tail: the head (link n - 1) leads along the heading (+x).
    assert sim.q[-1, 0] > sim.q[0, 0]


def test_run_refuses_infinite_nan_and_negative_durations(scenes):
    sim = snakesim.Simulation(paper(scenes))
    for d in (math.inf, math.nan, -1.0):
        with pytest.raises(ValueError, match="duration"):
            sim.run(d)
    with pytest.raises(ValueError):
        sim.step(-1)
    sim.run(0.0)
    assert sim.steps == 0


def test_uninitialised_simulation_raises_runtime_error():
    sim = snakesim.Simulation.__new__(snakesim.Simulation)
    for call in (lambda: sim.step(), lambda: sim.run(1.0), lambda: sim.q, lambda: sim.save(),
                 lambda: sim.contacts(), lambda: sim.reset()):
        with pytest.raises(RuntimeError, match="not initialised"):
            call()
    with pytest.raises(TypeError):
        snakesim.Simulation.step(42)


def test_second_thread_is_refused_while_the_first_runs(scenes):
    sim = snakesim.Simulation(paper(scenes))
    result = {}

    def first():
        sim.run(60.0)
        result["time"] = sim.time

    th = threading.Thread(target=first)
    th.start()
    refused = []
    while th.is_alive() and not refused:  # until the first thread's run is under way
        try:
            sim.q
        except RuntimeError as e:
            refused.append(str(e))
        time.sleep(0.0005)
    for call in (lambda: sim.run(1.0), lambda: sim.step(2), lambda: sim.contacts(),
                 lambda: sim.save(), lambda: sim.set_controller(None), lambda: sim.reset()):
        with pytest.raises(RuntimeError, match="one call at a time"):
            call()
    th.join()
    assert refused and "one call at a time" in refused[0]
    assert result["time"] == 60.0 and sim.steps == 60000  # the first run was not disturbed


SIGINT_CHILD = r"""
import sys, time, snakesim
sim = snakesim.Simulation(snakesim.load_scene(sys.argv[1]))
sim.step(3)
print("ready", flush=True)
try:
    if sys.argv[2] == "run":
        sim.run(1e7)
    else:
        sim.step(10**12)
    print("finished", flush=True)
except KeyboardInterrupt:
    t = time.perf_counter()
    print("interrupted", t, sim.steps, repr(sim.time), repr(sim.steps * sim.dt), flush=True)
"""


@pytest.mark.parametrize("mode", ["run", "step"])
def test_ctrl_c_raises_keyboard_interrupt_at_a_completed_step(scenes, mode):
    p = subprocess.Popen([sys.executable, "-c", SIGINT_CHILD, str(scenes / "paper.json"), mode],
                         stdout=subprocess.PIPE, text=True, env=dict(os.environ))
    try:
        assert p.stdout.readline().strip() == "ready"
        time.sleep(0.3)
        sent = time.perf_counter()
        p.send_signal(signal.SIGINT)
        line = p.stdout.readline().split()
        assert p.wait(timeout=60) == 0
    finally:
        p.kill()
    assert line[0] == "interrupted"
    steps, t = int(line[2]), float(line[3])
    assert steps > 3 and t == float(line[4])  # t = k dt: the last completed step
    # Not a timed test: the bound only catches "not at all" (measured: a few ms, README).
    assert float(line[1]) - sent < 30.0


def read_png(path):
    """RGB8 PNG as written by render/png.cpp (no row filter), top row first."""
    data = path.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, w, h = 8, b"", 0, 0
    while pos < len(data):
        n, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + n]
        if kind == b"IHDR":
            w, h, depth, colour = struct.unpack(">IIBB", body[:10])
            assert depth == 8 and colour == 2
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    raw = zlib.decompress(idat)
    rows = np.frombuffer(raw, np.uint8).reshape(h, 1 + 3 * w)
    assert np.all(rows[:, 0] == 0), "a PNG row filter other than none"
    return rows[:, 1:].reshape(h, w, 3)


@pytest.mark.parametrize("camera", ["follow", "top"])
def test_render_equals_the_cli_frame(tmp_path, exe, scenes, camera):
    subprocess.run([exe, "run", str(scenes / "paper.json"), "--out", str(tmp_path), "--quiet",
                    "--duration", "1", "--frames", "--width", "320", "--height", "180",
                    "--camera", camera], check=True)
    cli = read_png(tmp_path / "frames" / "frame_00030.png")  # t = 30 / 30 fps = 1 s
    sim = snakesim.Simulation(paper(scenes))
    sim.run(1.0)
    img = sim.render(camera=camera, width=320, height=180)
    assert img.shape == (180, 320, 3) and img.dtype == np.uint8
    assert np.array_equal(img, cli)
    # Another time, another picture.
    sim.run(0.5)
    assert not np.array_equal(sim.render(camera=camera, width=320, height=180), cli)


def test_render_options_are_checked(scenes):
    sim = snakesim.Simulation(paper(scenes))
    with pytest.raises(ValueError, match="unknown camera"):
        sim.render(camera="drone")
    with pytest.raises(ValueError, match="camera_position"):
        sim.render(camera="fixed")
    with pytest.raises(ValueError, match=r"camera_position: expected shape \(3,\)"):
        sim.render(camera="fixed", camera_position=[1.0, 2.0])
    img = sim.render(camera="fixed", camera_position=[0.0, -5.0, 2.0], width=64, height=48)
    assert img.shape == (48, 64, 3)


def folder_files(d):
    return sorted(p.relative_to(d).as_posix() for p in d.rglob("*") if p.is_file())


VOLATILE = ("wall_seconds", "step_microseconds", "command_line")


def comparable_summary(path):
    s = json.loads(path.read_text())
    for k in VOLATILE:
        s.pop(k, None)
    return s


def test_run_folder_has_the_cli_bytes(tmp_path, exe, scenes):
    cli, ours = tmp_path / "cli", tmp_path / "py"
    subprocess.run([exe, "run", str(scenes / "paper.json"), "--out", str(cli), "--quiet",
                    "--duration", "1", "--outputs", "all"], check=True)
    summary = snakesim.run(str(scenes / "paper.json"), out=str(ours), duration=1.0,
                           outputs=["all"])
    assert folder_files(ours) == folder_files(cli)
    assert "trajectory.csv" in folder_files(ours) and "contacts.csv" in folder_files(ours)
    for name in folder_files(cli):
        if name != "summary.json":
            assert (ours / name).read_bytes() == (cli / name).read_bytes(), name
    assert comparable_summary(ours / "summary.json") == comparable_summary(cli / "summary.json")
    assert summary["steps"] == 1000 and summary["status"] == "ok"
    assert "external_controller" not in summary
    # A Scene object and the default outputs, into the same folder again (it is reused).
    snakesim.run(paper(scenes), out=str(ours), duration=0.5)
    assert "contacts.csv" not in folder_files(ours)
    r = subprocess.run([exe, "plot", str(ours)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr


def test_run_folder_with_a_python_controller_says_so_and_plots(tmp_path, exe, scenes):
    out = tmp_path / "py"
    c = Serpenoid(10)
    summary = snakesim.run(paper(scenes), out=str(out), controller=c, duration=0.5)
    assert len(c.calls) == 500
    ext = summary["external_controller"]
    assert ext["kind"] == "references" and ext["name"] == "python: Serpenoid"
    scene = json.loads((out / "scene.json").read_text())
    assert scene["external_controller"] == ext
    # The folder is not taken for a plain run of its scene.
    r = subprocess.run([exe, "validate", str(out / "scene.json")], capture_output=True,
                       text=True)
    assert r.returncode == 0 and "external_controller" in r.stderr and "warning" in r.stderr
    assert "python: Serpenoid" in r.stderr
    r = subprocess.run([exe, "plot", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    # The same motion as the built-in gait (1e-6 m, as step by step above).
    cli = tmp_path / "cli"
    subprocess.run([exe, "run", str(scenes / "paper.json"), "--out", str(cli), "--quiet",
                    "--duration", "0.5"], check=True)
    a = np.loadtxt(out / "trajectory.csv", delimiter=",", skiprows=1)
    b = np.loadtxt(cli / "trajectory.csv", delimiter=",", skiprows=1)
    assert a.shape == b.shape and np.abs(a - b).max() < 1e-6


def test_run_folder_controller_exception_keeps_the_folder(tmp_path, scenes):
    class Late(snakesim.Controller):
        def __init__(self):
            self.n = 0

        def command(self, t, q, u):
            self.n += 1
            if self.n > 200:
                raise ArithmeticError("stop here")
            return np.zeros(10), np.zeros(10)

    with pytest.raises(ArithmeticError, match="stop here"):
        snakesim.run(paper(scenes), out=str(tmp_path), controller=Late(), duration=1.0)
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["status"] == "stopped" and s["steps"] == 201
    rows = (tmp_path / "trajectory.csv").read_text().splitlines()
    # t = 0 .. 0.2 at 100 Hz, then t_end = 0.201 (the step under way held the last commands).
    assert len(rows) == 1 + 21 + 1 and float(rows[-1].split(",")[0]) == 0.201


def test_run_folder_bad_input(tmp_path, scenes):
    with pytest.raises(ValueError, match="duration"):
        snakesim.run(paper(scenes), out=str(tmp_path), duration=math.inf)
    with pytest.raises(ValueError, match="outputs"):
        snakesim.run(paper(scenes), out=str(tmp_path), outputs="trajectory,pictures")
    (tmp_path / "file").write_text("x")
    with pytest.raises(ValueError, match="out"):
        snakesim.run(paper(scenes), out=str(tmp_path / "file"), duration=0.01)
    with pytest.raises(ValueError, match="cannot open"):
        snakesim.run(str(tmp_path / "missing.json"), out=str(tmp_path / "x"))


RUN_SIGINT_CHILD = r"""
import sys, numpy as np, snakesim
class C(snakesim.Controller):
    def command(self, t, q, u):
        return np.zeros(10), np.zeros(10)
print("ready", flush=True)
try:
    snakesim.run(sys.argv[1], out=sys.argv[2], duration=1000,
                 controller=C() if sys.argv[3] == "controller" else None)
    print("finished", flush=True)
except KeyboardInterrupt:
    print("interrupted", flush=True)
"""


@pytest.mark.parametrize("mode", ["plain", "controller"])
def test_ctrl_c_in_run_folder_keeps_the_folder(tmp_path, scenes, mode):
    p = subprocess.Popen([sys.executable, "-c", RUN_SIGINT_CHILD, str(scenes / "paper.json"),
                          str(tmp_path), mode], stdout=subprocess.PIPE, text=True)
    try:
        assert p.stdout.readline().strip() == "ready"
        time.sleep(1.0)
        p.send_signal(signal.SIGINT)
        assert p.stdout.readline().strip() == "interrupted"
        assert p.wait(timeout=60) == 0
    finally:
        p.kill()
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["status"] == "stopped" and s["stop_reason"] == "interrupted" and s["steps"] > 0
    rows = (tmp_path / "trajectory.csv").read_text().splitlines()
    assert len(rows) >= 2 and abs(float(rows[-1].split(",")[0]) - s["t_end"]) < 1e-12
