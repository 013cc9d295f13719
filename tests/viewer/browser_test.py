#!/usr/bin/env python3
"""The plan viewer in a real browser: ctamp-plan writes plan.html for a NAMO
scene and a table scene (the shipped robot, a mesh base), headless Chromium
opens each (and the execution page of a run with faults) with #selftest (the page renders the robot alone at t = 0 and
halfway and counts pixels) and takes screenshots at t = 0 and mid-plan, kept
beside the page as test artefacts. Asserts: the canvas is not blank, the
robot is drawn and its pixels move, the console has no error, the page lists
every action of solution.json.

usage: browser_test.py PLAN CHROMIUM EXAMPLES_DIR OUT_DIR
"""
import json
import pathlib
import re
import subprocess
import sys

SCENES = [("namo/long_detour.yaml", [], "plan.html"), ("transport/transport.yaml", [], "plan.html"),
          ("namo/long_detour.yaml", ["--execute", "--faults", "replanning/dropped_and_blocked.yaml"], "execution.html")]
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--use-angle=swiftshader", "--enable-unsafe-swiftshader",
         "--window-size=1400,900", "--virtual-time-budget=10000", "--enable-logging=stderr", "--v=0"]


def chromium(browser, url, *extra):
    run = subprocess.run([browser, *FLAGS, *extra, url], capture_output=True, text=True, timeout=180)
    console_errors = [l for l in run.stderr.splitlines() if "CONSOLE" in l and ("Uncaught" in l or "Error" in l)]
    return run, console_errors


def check(plan, browser, scene, extra, html, out):
    problems = []
    run = subprocess.run([plan, str(scene), "--out", str(out), *extra], capture_output=True, text=True, timeout=300)
    if run.returncode != 0 or not (out / html).exists():
        return [f"ctamp-plan exit {run.returncode}, {html} {'written' if (out / html).exists() else 'missing'}: "
                f"{run.stderr.strip()[:300]}"]
    if "warning" in run.stderr:
        problems.append("ctamp-plan warned: " + run.stderr.strip()[:300])
    solution = json.loads((out / "solution.json").read_text())
    page = (out / html).resolve().as_uri()
    dom, errors = chromium(browser, page + "#selftest", "--dump-dom")
    problems += [f"console: {e}" for e in errors]
    m = re.search(r'<pre id="selftest">([^<]*)</pre>', dom.stdout)
    if not m:
        return problems + ["the page wrote no self-test result (its script failed?)"]
    r = json.loads(m.group(1))
    print(scene.name, r)
    if r["errors"]:
        problems.append(f"page errors: {r['errors']}")
    if r["drawn"] < 0.05 * r["pixels"]:
        problems.append(f"canvas nearly blank: {r['drawn']} of {r['pixels']} pixels drawn")
    if min(r["robot0"], r["robot1"]) < 100:
        problems.append(f"robot hardly drawn: {r['robot0']} and {r['robot1']} pixels")
    if r["moved"] < 100:
        problems.append(f"the robot's pixels do not move between t = 0 and mid-plan ({r['moved']} differ)")
    if html == "plan.html" and r["actions"] != len(solution["actions"]):
        problems.append(f"the page lists {r['actions']} actions, solution.json {len(solution['actions'])}")
    if html == "execution.html":
        execution = json.loads((out / "execution.json").read_text())
        if r["actions"] != len(execution["executed"]) or r["events"] != len(execution["events"]):
            problems.append(f"the page lists {r['actions']} actions and {r['events']} events, execution.json "
                            f"{len(execution['executed'])} and {len(execution['events'])}")
    shots = []
    for t in ("0", "mid"):
        shot = out / f"screenshot_t_{t}.png"
        _, errors = chromium(browser, f"{page}#t={t}", f"--screenshot={shot}")
        problems += [f"console (t={t}): {e}" for e in errors]
        shots.append(shot.read_bytes() if shot.exists() else b"")
    if not all(len(s) > 10000 for s in shots) or shots[0] == shots[1]:
        problems.append("the screenshots at t = 0 and mid-plan are missing, tiny or the same")
    return problems


def main():
    plan, browser, examples, out = sys.argv[1], sys.argv[2], pathlib.Path(sys.argv[3]), pathlib.Path(sys.argv[4])
    failed = []
    for scene, extra, html in SCENES:
        d = out / (pathlib.Path(scene).stem + ("_executed" if extra else ""))
        d.mkdir(parents=True, exist_ok=True)
        extra = [str(examples / e) if e.endswith(".yaml") else e for e in extra]
        failed += [f"{scene} {html}: {p}" for p in check(plan, browser, examples / scene, extra, html, d)]
    for f in failed:
        print("FAIL", f)
    print(f"artefacts in {out}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
