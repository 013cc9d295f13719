"""The Python module against the same examples as the C++ tests: a NAMO solve in both
modes, the solution's parts, the errors with their places, Ctrl-C, the task planner,
and the same plan as ctamp-plan for one seed."""
import json
import os
import subprocess
import sys
import threading
import _thread

import numpy as np
import pytest

import ctamp

EXAMPLES = os.environ["CTAMP_EXAMPLES_DIR"]
NAMO = os.path.join(EXAMPLES, "namo", "long_detour.yaml")


def test_namo_effort_mode_moves_the_board_and_beats_the_baseline():
    scene = ctamp.load_scene(NAMO)
    effort = ctamp.solve(scene, mode="effort", seed=1, time_limit=60)
    baseline = ctamp.solve(scene, mode="blocked-only", seed=1, time_limit=60)
    assert effort.solved and baseline.solved, (effort.message, baseline.message)
    assert effort.moved_objects == ["board"]
    assert baseline.moved_objects == []
    assert effort.total_effort < baseline.total_effort
    assert ctamp.unmet_goal(scene, effort) == []
    assert abs(sum(a.effort for a in effort.actions) - effort.total_effort) < 1e-9
    assert "Solution(solved" in repr(effort)


def test_actions_carry_paths_times_and_place_poses():
    scene = ctamp.load_scene(NAMO)
    sol = ctamp.solve(scene, seed=1)
    nq = len(scene.q_start)
    motions = [a for a in sol.actions if a.name in ("move-base", "move-arm")]
    assert motions
    for a in motions:
        assert isinstance(a.path, np.ndarray) and a.path.shape[1] == nq
        assert len(a.times) == a.path.shape[0]
        assert a.times[0] == 0 and abs(a.times[-1] - a.duration) < 1e-9
    places = [a for a in sol.actions if a.name == "place"]
    assert places and len(places[0].object_pose) == 4
    board = sol.final_state.objects["board"]
    assert board[:2] == pytest.approx(places[0].object_pose[:2])
    assert sol.final_state.held == ""
    assert sol.stats["motion_queries"] > 0


def test_a_push_moves_the_crate_rigidly_with_the_base():
    scene = ctamp.load_scene(os.path.join(EXAMPLES, "namo", "crate.yaml"))
    sol = ctamp.solve(scene, seed=1, time_limit=60)
    assert sol.solved, sol.message
    pushes = [a for a in sol.actions if a.name == "push"]
    assert len(pushes) == 1 and pushes[0].object == "crate"
    push = pushes[0]
    assert push.path.shape[0] == 2
    drove = push.path[-1][:2] - push.path[0][:2]
    crate = sol.final_state.objects["crate"]
    assert crate[:2] == pytest.approx(list(np.array([0.0, 0.0]) + drove), abs=1e-9)
    assert crate[:2] == pytest.approx(push.object_pose[:2])
    assert push.duration > push.times[-1]  # making and breaking contact count too


def test_a_misspelt_goal_is_a_scene_error_with_its_place():
    scene = ctamp.load_scene(NAMO)
    scene.goal = "(robot-at nowhere)"
    with pytest.raises(ctamp.SceneError) as e:
        ctamp.solve(scene)
    assert e.value.key == "task.goal"
    assert e.value.file.endswith("long_detour.yaml") and e.value.line > 0
    assert "unknown location 'nowhere'" in str(e.value)


def test_a_bad_scene_file_is_a_scene_error(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("robot: {urdf: missing.urdf}\ntusk: {}\n")
    with pytest.raises(ctamp.SceneError) as e:
        ctamp.load_scene(str(bad))
    assert e.value.file == str(bad)
    assert isinstance(e.value, ctamp.Error)


def test_ctrl_c_stops_a_solve_and_raises_keyboard_interrupt():
    scene = ctamp.load_scene(os.path.join(EXAMPLES, "cluttered_table", "table.yaml"))
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        ctamp.solve(scene, time_limit=300)
    timer.cancel()


def test_the_task_planner_plans_and_parse_errors_keep_their_place(tmp_path):
    domain = os.path.join(os.path.dirname(EXAMPLES), "pddl", "mobile_manipulator", "domain.pddl")
    problem = tmp_path / "p.pddl"
    problem.write_text("""(define (problem p) (:domain mobile-manipulator)
  (:objects b1 b2 - base-pose)
  (:init (robot-at b1) (arm-at tucked) (hand-empty) (= (total-cost) 0)
         (= (drive-cost b1 b2) 3) (= (drive-cost b2 b1) 3) (= (drive-cost b1 b1) 0) (= (drive-cost b2 b2) 0)
         (= (arm-cost tucked extended) 1) (= (arm-cost extended tucked) 1)
         (= (arm-cost tucked tucked) 0) (= (arm-cost extended extended) 0))
  (:goal (robot-at b2)) (:metric minimize (total-cost)))""")
    r = ctamp.task.plan(domain, str(problem), search="astar")
    assert r["status"] == "solved" and r["cost"] == 3
    assert r["plan"].strip() == "(move-base b1 b2)"
    broken = tmp_path / "broken.pddl"
    broken.write_text("(define (problem p) (:domain mobile-manipulator)\n  (:objects b1 - base-pose\n")
    with pytest.raises(ctamp.ParseError) as e:
        ctamp.task.plan(domain, str(broken))
    assert e.value.file == str(broken) and e.value.line >= 2


def test_python_and_ctamp_plan_give_the_same_plan_for_one_seed(tmp_path):
    # Each in a fresh process: OMPL's random stream runs on across solves in one.
    script = ("import ctamp, json, sys; s = ctamp.solve(ctamp.load_scene(sys.argv[1]), seed=3); "
              "print(json.dumps([[a.name, a.args, round(a.duration, 9)] for a in s.actions]))")
    py = subprocess.run([sys.executable, "-c", script, NAMO], capture_output=True, text=True, check=True)
    out = tmp_path / "out"
    subprocess.run([os.environ["CTAMP_PLAN"], NAMO, "--seed", "3", "--out", str(out)], capture_output=True, check=True)
    cli = json.loads((out / "solution.json").read_text())
    assert json.loads(py.stdout) == [[a["name"], a["args"], round(a["duration"], 9)] for a in cli["actions"]]


def test_the_python_example_prints_both_modes():
    script = os.path.join(EXAMPLES, "python", "namo_modes.py")
    out = subprocess.run([sys.executable, script], capture_output=True, text=True, check=True).stdout.splitlines()
    rows = [line.split() for line in out[1:]]
    assert len(rows) == 4 and all(r[2] == "solved" for r in rows), out
    long_effort, long_baseline = float(rows[2][3]), float(rows[3][3])
    assert rows[2][5] == "board" and long_effort < long_baseline


def test_progress_receives_the_engines_decisions_while_it_plans():
    scene = ctamp.load_scene(NAMO)
    lines = []
    sol = ctamp.solve(scene, seed=1, progress=lines.append)
    assert sol.solved
    assert any(l.startswith("query base lazy") for l in lines), lines[:5]
    assert len(lines) >= sol.stats["motion_queries"]  # one line per query, at least
    with pytest.raises(ValueError):  # the callback's own error reaches the caller
        ctamp.solve(scene, seed=1, progress=lambda line: int("not a number"))


def test_execute_replans_after_a_drop_and_reports_its_events():
    scene = ctamp.load_scene(NAMO)
    faults = "faults:\n  - {type: drop, at: 0.4}\n"  # 40 % through the plan, the board in the hand
    report = ctamp.execute(scene, faults_yaml=faults, seed=1)
    assert report.succeeded, report.message
    assert report.replans == 1
    kinds = [e.kind for e in report.events]
    assert "unexpected" in kinds and "replan" in kinds, report.events
    assert report.executed[-1].completed
    assert any(not a.completed for a in report.executed)  # the action the drop cut short
    assert report.executed_effort > report.planned_effort  # the drop cost something
    clean = ctamp.execute(scene, seed=1)
    assert clean.succeeded and clean.replans == 0 and abs(clean.executed_effort - clean.planned_effort) < 1e-6
    with pytest.raises(ctamp.SceneError):
        ctamp.execute(scene, faults_yaml="faults:\n  - {type: explode, at: 1}\n")


def test_scenes_are_edited_in_code_and_checked_again():
    scene = ctamp.load_scene(os.path.join(EXAMPLES, "namo", "short_detour.yaml"))
    before = ctamp.solve(scene, seed=1)
    # A heavy crate closing the side opening: the short detour is gone.
    scene.add_object("crate", shape="box", size=[0.3, 1.0, 0.6], pose=[0, 1.45, 0.3, 0], movable=False)
    assert "crate" in scene.objects
    after = ctamp.solve(scene, seed=1)
    assert after.solved and after.total_effort > before.total_effort + 0.5, (before, after)
    scene.remove_object("crate")
    assert "crate" not in scene.objects
    with pytest.raises(ctamp.SceneError) as e:  # on the robot's start
        scene.add_object("crate2", shape="box", size=[0.5, 0.5, 0.5], pose=[-3, 0, 0.25, 0])
    assert e.value.key == "robot.base"
    assert "crate2" not in scene.objects  # a refused edit leaves the scene as it was
    with pytest.raises(ValueError):
        scene.add_object("board", shape="box", size=[1, 1, 1], pose=[2, 2, 0.5, 0])
    with pytest.raises(ctamp.SceneError) as e:
        scene.add_location("in_the_wall", [0, -4, 0])
    assert "wall_south" in str(e.value)
    scene.add_location("north", [-3, 2, 0])
    assert "north" in scene.locations
    scene.goal = "(robot-at north)"
    assert ctamp.solve(scene, seed=1).solved


def test_a_scene_from_yaml_text_and_the_viewer_page(tmp_path):
    with open(NAMO) as f:
        text = f.read()
    scene = ctamp.scene_from_yaml(text, base_dir=os.path.dirname(NAMO), name="namo.yaml")
    sol = ctamp.solve(scene, seed=1)
    assert sol.solved
    page = tmp_path / "plan.html"
    ctamp.write_plan_html(scene, sol, str(page))
    html = page.read_text()
    assert "ctamp-data" in html and "OrbitControls" in html and len(html) > 500_000
    with pytest.raises(ctamp.SceneError) as e:
        ctamp.scene_from_yaml(text.replace("urdf:", "urdff:"), base_dir=os.path.dirname(NAMO), name="namo.yaml")
    assert e.value.file == "namo.yaml" and e.value.line > 0


def test_the_detour_sweep_example_finds_where_moving_the_board_wins(tmp_path):
    script = os.path.join(EXAMPLES, "python", "detour_sweep.py")
    png = tmp_path / "sweep.png"
    out = subprocess.run([sys.executable, script, "--points", "3", "--png", str(png)], capture_output=True,
                         text=True, check=True).stdout.splitlines()
    rows = [line.split() for line in out[1:4]]
    ratios, efforts, baselines = ([float(r[k]) for r in rows] for k in (1, 2, 3))
    assert ratios == sorted(ratios)
    assert all(e <= b + 1e-6 for e, b in zip(efforts, baselines))
    assert rows[0][4] == "-" and rows[-1][4] == "board", out  # a near opening is used, a far one is not
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        return
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_ktree_and_the_validator():
    scene = ctamp.load_scene(NAMO)
    sol = ctamp.solve(scene, seed=1)
    tree = sol.ktree
    assert tree and tree[0].parents == []
    assert all(n.id == i for i, n in enumerate(tree))
    on = [n for n in tree if n.on_solution]
    assert len(on) >= 2 and all(p < n.id for n in tree for p in n.parents)
    assert sol.stats["ktree_nodes"] == len(tree)
    domain = os.path.join(os.environ["CTAMP_BENCH_DIR"], "ipc", "blocks", "domain.pddl")
    problem = os.path.join(os.path.dirname(domain), "probBLOCKS-10-0.pddl")
    r = ctamp.task.plan(domain, problem)
    assert r["status"] == "solved"
    ok = ctamp.task.validate(domain, problem, r["plan"])
    assert ok["valid"] and ok["failed_step"] == -1, ok
    first = r["plan"].splitlines()[0]
    bad = ctamp.task.validate(domain, problem, r["plan"].replace(first, "", 1))  # a step left out
    assert not bad["valid"] and bad["reason"], bad
