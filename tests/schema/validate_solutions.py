#!/usr/bin/env python3
"""Runs ctamp-plan on every example scene (and the test robot's scenes) and checks each
solution.json against docs/solution.schema.json, then what a schema cannot say: every
configuration has one entry per joint name, trajectory times rise and match the path, the
actions' efforts add up to the total, the moved objects are in the final state.

usage: validate_solutions.py PLAN SOURCE_DIR OUT_DIR
"""
import json
import math
import pathlib
import subprocess
import sys

import jsonschema

# Not run here: the custom skill's scene needs its own program (examples/custom_skill),
# table_contingencies is the table scene's layout again and takes minutes.
SKIP = {"custom_skill/wipe.yaml", "replanning/table_contingencies.yaml"}
# Slow scenes run under a short limit: whatever the status, the layout is checked
# (the not-solved layout is the point of one of them).
LIMITED = {"cluttered_table/table.yaml": "3"}


def scenes(source):
    examples = source / "examples"
    for path in sorted(examples.rglob("*.yaml")):
        rel = path.relative_to(examples).as_posix()
        if rel in SKIP or not path.read_text().lstrip().startswith(("robot:", "#")):
            continue
        if "robot:" not in path.read_text():  # fault scripts
            continue
        yield rel, path, []
    yield "namo/crate.yaml (energy)", examples / "namo/crate.yaml", ["--effort", "energy"]
    yield "namo/long_detour.yaml (blocked-only)", examples / "namo/long_detour.yaml", ["--mode", "blocked-only"]
    for name in ("side_grip_namo.yaml", "side_grip_table.yaml", "walled_in.yaml"):
        yield "tests/" + name, source / "tests/data/scenes" / name, []


def semantic_problems(j):
    n = len(j["joint_names"])
    out = []
    for i, a in enumerate(j["actions"]):
        where = f"actions[{i}] ({a['name']})"
        for q in a["path"]:
            if len(q) != n:
                out.append(f"{where}: a path configuration has {len(q)} entries, joint_names {n}")
                break
        t = a.get("trajectory")
        if t:
            if len(t["time"]) != len(t["positions"]) or t["positions"] != a["path"]:
                out.append(f"{where}: trajectory positions do not match the path")
            if any(b < a_ for a_, b in zip(t["time"], t["time"][1:])):
                out.append(f"{where}: trajectory times fall")
            if t["time"][-1] > a["duration"] + 1e-6:
                out.append(f"{where}: trajectory ends at {t['time'][-1]} after the action's {a['duration']} s")
    if j["status"] == "solved":
        total = sum(a["effort"] for a in j["actions"])
        if not math.isclose(total, j["total_effort"], rel_tol=1e-6, abs_tol=1e-6):
            out.append(f"the actions' efforts add up to {total}, total_effort is {j['total_effort']}")
        f = j["final_state"]
        if len(f["q"]) != n:
            out.append(f"final_state.q has {len(f['q'])} entries, joint_names {n}")
        for o in j["moved_objects"]:
            if o not in f["objects"] and o != f["held"]:
                out.append(f"moved object {o} is not in final_state.objects")
    return out


def main():
    plan, source, out = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2]), pathlib.Path(sys.argv[3])
    schema = json.loads((source / "docs/solution.schema.json").read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    failed, statuses = [], set()
    for k, (name, path, extra) in enumerate(scenes(source)):
        d = out / str(k)
        d.mkdir(parents=True, exist_ok=True)
        args = [str(plan), str(path), "--out", str(d), *extra]
        rel = path.relative_to(source / "examples").as_posix() if "examples" in path.parts else ""
        if rel in LIMITED:
            args += ["--time-limit", LIMITED[rel]]
        run = subprocess.run(args, capture_output=True, text=True, timeout=600)
        if run.returncode not in (0, 10, 12):
            failed.append(f"{name}: ctamp-plan exit {run.returncode}: {run.stderr.strip()[:300]}")
            continue
        j = json.loads((d / "solution.json").read_text())
        statuses.add(j["status"])
        problems = [f"{'/'.join(map(str, e.absolute_path)) or '(top)'}: {e.message}" for e in validator.iter_errors(j)]
        problems += semantic_problems(j)
        print(f"{name}: {j['status']}, {len(problems)} problems")
        failed += [f"{name}: {p}" for p in problems[:5]]
    if "solved" not in statuses or len(statuses) < 2:
        failed.append(f"statuses seen {sorted(statuses)}: want the solved layout and a not-solved one")
    for f in failed:
        print("FAIL", f)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
