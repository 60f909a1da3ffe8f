# The Python module against the command line and the built-in gait (issue 16).
import json
import math
import subprocess
from fractions import Fraction

import numpy as np
import pytest

import snakesim


def trajectory_row(sim):
    """A trajectory.csv row of the current state, as the CLI formats it (%.17g)."""
    values = [sim.time, *sim.cg, *sim.q.ravel()]
    return ",".join("%.17g" % v for v in values)


def test_paper_scene_two_seconds_gives_the_cli_trajectory_bytes(tmp_path, exe, scenes):
    paper = scenes / "paper.json"
    subprocess.run([exe, "run", str(paper), "--out", str(tmp_path), "--duration", "2",
                    "--quiet"], check=True)
    cli = (tmp_path / "trajectory.csv").read_bytes()

    scene = snakesim.load_scene(str(paper))
    sim = snakesim.Simulation(scene)
    n = sim.links
    header = "t,x_cg,y_cg,z_cg" + "".join(
        f",x_{i},y_{i},z_{i},e0_{i},e1_{i},e2_{i},e3_{i}" for i in range(1, n + 1))
    rows = [header, trajectory_row(sim)]
    steps_per_sample = round(1.0 / (scene.sample_rate * scene.dt))  # 10: samples on step ends
    for _ in range(200):
        sim.step(steps_per_sample)
        rows.append(trajectory_row(sim))
    ours = ("\n".join(rows) + "\n").encode()
    assert len(ours) == len(cli)
    assert ours == cli
    assert sim.steps == 2000 and sim.time == 2.0


def test_step_one_at_a_time_equals_run(scenes):
    scene = snakesim.load_scene(str(scenes / "paper.json"))
    a, b = snakesim.Simulation(scene), snakesim.Simulation(scene)
    for _ in range(300):
        a.step()
    b.run(0.3)
    assert a.time == b.time
    assert np.array_equal(a.q, b.q) and np.array_equal(a.u, b.u)


def fma(a, b, c):
    """a * b + c rounded once, as the -mfma build of engine/gait.cpp computes eq. (63)'s phase
    (Fraction arithmetic is exact, its conversion to float correctly rounded)."""
    return float(Fraction(a) * Fraction(b) + Fraction(c))


def test_lateral_undulation_from_python_matches_the_built_in_gait(scenes):
    # Eq. (63) in Python at each step's midpoint t + dt/2, through set_joint_reference,
    # against the scene's own lateral_undulation, over 2 s among the paper's obstacles.
    path = str(scenes / "paper.json")
    builtin = snakesim.Simulation(snakesim.load_scene(path))
    ours = snakesim.Simulation(snakesim.load_scene(path))
    A_h, omega_h = math.radians(30.0), math.radians(60.0)
    delta_h, psi_h = math.radians(50.0), 0.0
    joints = ours.links - 1
    alpha_v = np.zeros(joints)
    worst = 0.0
    for k in range(2000):
        t_M = ours.next_midpoint
        alpha_h = np.array([A_h * math.sin(fma(omega_h, t_M, i * delta_h)) + psi_h
                            for i in range(joints)])
        ours.set_joint_reference(alpha_h, alpha_v)
        ours.step()
        builtin.step()
        worst = max(worst, float(np.abs(ours.joint_angles() - builtin.joint_angles()).max()))
    assert ours.time == builtin.time == 2.0
    assert worst < 1e-12, f"largest joint angle difference {worst:.3g} rad"
    # The references really drive the snake: the joints bend by about the amplitude.
    assert np.abs(ours.joint_angles()[:, 0]).max() > 0.5 * A_h


def test_joint_reference_replaces_the_gait(scenes):
    # Zero references set once replace the lateral undulation: the snake moves as with the
    # `none` gait (PD joints holding it straight), and not as with the scene's gait.
    path = str(scenes / "paper.json")
    ours = snakesim.Simulation(snakesim.load_scene(path))
    straight = snakesim.Simulation(snakesim.load_scene(path, overrides={"gait.type": "none"}))
    gait = snakesim.Simulation(snakesim.load_scene(path))
    ours.set_joint_reference(np.zeros(ours.links - 1), np.zeros(ours.links - 1))
    for sim in (ours, straight, gait):
        sim.run(1.0)
    assert np.abs(ours.joint_angles() - straight.joint_angles()).max() < 1e-12
    assert np.abs(ours.joint_angles() - gait.joint_angles()).max() > 0.1
    with pytest.raises(ValueError, match=r"alpha_h: expected shape \(10,\), got \(3,\)"):
        ours.set_joint_reference(np.zeros(3), np.zeros(10))


def validate_messages(exe, path):
    r = subprocess.run([exe, "validate", str(path)], capture_output=True, text=True)
    assert r.returncode == 2
    return r.stderr.strip()


@pytest.mark.parametrize("snake, field", [
    ({"radius": -1}, "snake.radius: must be > 0"),
    ({"links": 1.5}, "snake.links"),
    ({"colour": "red"}, "snake.colour"),
])
def test_bad_scene_raises_value_error_with_the_validate_message(tmp_path, exe, snake, field):
    path = tmp_path / "bad.json"
    path.write_text(json.dumps({"snake": snake}))
    with pytest.raises(ValueError) as e:
        snakesim.load_scene(str(path))
    assert field in str(e.value)
    assert str(e.value) == validate_messages(exe, path)
    assert isinstance(e.value, snakesim.SceneError)


def test_missing_file_and_bad_override_raise(tmp_path, scenes):
    with pytest.raises(ValueError, match="cannot open file"):
        snakesim.load_scene(str(tmp_path / "none.json"))
    with pytest.raises(ValueError, match="snake.radius") as e:
        snakesim.load_scene(str(scenes / "paper.json"), overrides={"snake.radius": -0.1})
    # An override's problem is named as the override, not as a command-line --set.
    assert str(e.value).startswith("overrides.snake.radius: "), str(e.value)
    with pytest.raises(snakesim.SceneError) as e:
        snakesim.load_scene(str(scenes / "paper.json"), overrides={"gait.amplitude_degg": 3})
    assert str(e.value) == "overrides.gait.amplitude_degg: unknown field"


def test_overrides_change_the_scene(scenes):
    path = str(scenes / "paper.json")
    s = snakesim.load_scene(path, overrides={"gait.amplitude_deg": 20, "simulation.dt": 0.002,
                                             "gait.type": "none"})
    assert s.dt == 0.002
    sim = snakesim.Simulation(s)
    sim.run(0.5)
    assert np.abs(sim.joint_angles()).max() < 1e-6  # gait none: held straight


def test_shapes_and_dtypes(scenes):
    sim = snakesim.Simulation(snakesim.load_scene(str(scenes / "paper.json")))
    n = sim.links
    assert n == 11
    assert sim.contacts()["link"].shape == (0,)  # no step yet
    sim.run(1.0)
    for name, arr, shape in [("q", sim.q, (n, 7)), ("u", sim.u, (n, 6)), ("cg", sim.cg, (3,)),
                             ("joint_angles", sim.joint_angles(), (n - 1, 2))]:
        assert isinstance(arr, np.ndarray), name
        assert arr.shape == shape, name
        assert arr.dtype == np.float64, name
        assert arr.flags["C_CONTIGUOUS"], name
    assert isinstance(sim.time, float) and abs(sim.time - 1.0) < 1e-12
    np.testing.assert_allclose(np.linalg.norm(sim.q[:, 3:], axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(sim.cg, sim.q[:, :3].mean(axis=0), atol=1e-15)
    c = sim.contacts()
    m = len(c["link"])
    assert m >= 11  # lying on the ground
    assert c["link"].dtype == np.int64 and c["link"].min() >= 0 and c["link"].max() <= n - 1
    for key in ["x", "y", "z", "nx", "ny", "nz", "fn", "ft_x", "ft_y", "ft_z", "gap"]:
        assert c[key].shape == (m,) and c[key].dtype == np.float64, key
    for key in ["target", "mode"]:  # numpy string arrays like every other column
        assert isinstance(c[key], np.ndarray) and c[key].shape == (m,) and c[key].dtype.kind == "U"
    assert set(c["mode"]) <= {"stick", "slip", "open"}
    assert all(t in ("ground_front", "ground_rear") or t.startswith("obstacle_")
               for t in c["target"])
    ground = np.array([t.startswith("ground") for t in c["target"]])
    # The ground carries the weight: sum of normal forces about m g n (within the dynamics).
    assert abs(c["fn"][ground].sum() - 7.0 * 9.81 * n) < 0.2 * 7.0 * 9.81 * n
    # The returned arrays are copies: writing them leaves the simulation alone.
    q = sim.q
    q[:] = 0.0
    assert np.abs(sim.q).max() > 0.0


def test_summary_has_the_summary_json_fields(tmp_path, exe, scenes):
    sim = snakesim.Simulation(snakesim.load_scene(str(scenes / "paper.json")))
    sim.run(0.5)
    s = sim.summary()
    subprocess.run([exe, "run", str(scenes / "paper.json"), "--out", str(tmp_path),
                    "--duration", "0.5", "--quiet"], check=True)
    cli = json.loads((tmp_path / "summary.json").read_text())
    assert set(cli) <= set(s)
    assert s["steps"] == cli["steps"] == 500
    assert s["cg_end"] == cli["cg_end"]
    assert s["max_penetration"] == cli["max_penetration"]
    assert s["solver"]["max_residual"] == cli["solver"]["max_residual"]
    assert s["status"] == "ok"
    np.testing.assert_array_equal(s["cg_end"], sim.cg)


def test_summary_energy_and_propulsion_match_the_cli(tmp_path, exe, scenes):
    # The same step ledger as `snakesim run`: summary.json's energy and propulsion, exactly.
    sim = snakesim.Simulation(snakesim.load_scene(str(scenes / "paper.json")))
    sim.run(0.5)
    s = sim.summary()
    subprocess.run([exe, "run", str(scenes / "paper.json"), "--out", str(tmp_path),
                    "--duration", "0.5", "--quiet"], check=True)
    cli = json.loads((tmp_path / "summary.json").read_text())
    assert set(s) == set(cli)
    for key in ["energy", "propulsion", "cost_of_transport", "distance", "distance_3d",
                "status", "stop_reason", "t_end", "max_joint_gap", "scene", "version"]:
        assert s[key] == cli[key], key
    solver = {k: v for k, v in s["solver"].items()}
    assert solver == cli["solver"]
    assert s["energy"]["actuator_energy"] > 0.0


def csv_field(v):
    return v if isinstance(v, str) else "%.17g" % v


def test_contacts_are_the_rows_of_contacts_csv(tmp_path, exe, scenes):
    # contacts.csv sampled every step (--sample-rate 1/dt): its rows at t = 0.5 s are, byte for
    # byte, what contacts() returns after 500 steps.
    paper = scenes / "paper.json"
    subprocess.run([exe, "run", str(paper), "--out", str(tmp_path), "--duration", "0.5",
                    "--sample-rate", "1000", "--outputs", "contacts", "--quiet"], check=True)
    lines = (tmp_path / "contacts.csv").read_text().splitlines()
    header = lines[0].split(",")
    cli = [line for line in lines[1:] if line.split(",")[0] == "0.5"]
    sim = snakesim.Simulation(snakesim.load_scene(str(paper)))
    sim.step(500)
    c = sim.contacts()
    assert list(c) == header
    # contacts.csv numbers links from 1, Python from 0.
    c["link"] = c["link"] + 1
    ours = [",".join(["0.5"] + [csv_field(c[k][i].item()) for k in header[1:]])
            for i in range(len(c["link"]))]
    assert len(ours) >= 11
    assert ours == cli


@pytest.mark.parametrize("name", ["step.json", "anisotropic_open_ground.json",
                                  "reference_gait.json", "slope.json"])
def test_other_scenes_end_where_the_cli_ends(tmp_path, exe, scenes, name):
    # Terrain (FCL), anisotropic friction, a tabulated gait, inclined ground; a duration that
    # is not a multiple of dt (the last step cut, as `snakesim run --duration` cuts it).
    path = scenes / name
    subprocess.run([exe, "run", str(path), "--out", str(tmp_path), "--duration", "0.3005",
                    "--quiet"], check=True)
    last = (tmp_path / "trajectory.csv").read_text().splitlines()[-1]
    sim = snakesim.Simulation(snakesim.load_scene(str(path)))
    sim.run(0.3005)
    assert trajectory_row(sim) == last
    cli = json.loads((tmp_path / "summary.json").read_text())
    s = sim.summary()
    assert s["steps"] == cli["steps"] and s["solver"] == cli["solver"]
    assert s["energy"] == cli["energy"]


def test_a_run_that_goes_wrong_raises(tmp_path, scenes):
    # The first touch of an obstacle goes deeper than 1e-12 m.
    scene = snakesim.load_scene(str(scenes / "paper.json"),
                                overrides={"simulation.stop_penetration": 1e-12})
    sim = snakesim.Simulation(scene)
    with pytest.raises(RuntimeError, match="penetration"):
        sim.run(20.0)
    assert sim.summary()["status"] == "stopped"
    with pytest.raises(RuntimeError):
        sim.step()


def test_run_releases_the_gil(scenes):
    import threading
    import time
    sim = snakesim.Simulation(snakesim.load_scene(str(scenes / "open_ground.json")))
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(time.perf_counter())
            time.sleep(0.001)

    th = threading.Thread(target=count)
    th.start()
    t0 = time.perf_counter()
    sim.run(2.0)
    t1 = time.perf_counter()
    done.set()
    th.join()
    during = [t for t in ticks if t0 < t < t1]
    # With the GIL held the counting thread could not run at all during sim.run.
    assert len(during) >= 5, f"{len(during)} ticks during a {t1 - t0:.3f} s run"
