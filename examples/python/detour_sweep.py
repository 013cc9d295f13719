"""Sweeps how far the detour round a wall is and plans the NAMO scene in both modes at each
point: effort against the detour ratio (the detour's length over the straight line's). Where
the detour is short the robot goes round; past some ratio, moving the board wins. The scene is
built in code from examples/namo/long_detour.yaml: the wall north of the board is replaced by
one that leaves a 1.1 m opening at distance Y from the doorway.

    PYTHONPATH=build/ci/python python3 examples/python/detour_sweep.py [--points N] [--png FILE]

Prints a table; with matplotlib (Debian: python3-matplotlib) also writes the plot as a PNG.
"""
import argparse
import math
import os

import ctamp

here = os.path.dirname(os.path.abspath(__file__))
NAMO = os.path.join(here, "..", "namo", "long_detour.yaml")
START, GOAL = (-3.0, 0.0), (3.0, 0.0)
WALL_FROM, WORKSPACE_TOP, OPENING = 0.6, 7.5, 1.1  # m: where the north wall starts, the workspace's edge


def scene_with_opening_at(y):
    """The scene with the northern opening's centre y metres north of the doorway."""
    scene = ctamp.load_scene(NAMO)
    scene.remove_object("wall_north")
    low, high = y - OPENING / 2, y + OPENING / 2
    scene.add_object("wall_north", shape="box", size=[0.3, low - WALL_FROM, 1.0],
                     pose=[0, (WALL_FROM + low) / 2, 0.5, 0])
    if WORKSPACE_TOP - high > 0.05:
        scene.add_object("wall_top", shape="box", size=[0.3, WORKSPACE_TOP - high, 1.0],
                         pose=[0, (high + WORKSPACE_TOP) / 2, 0.5, 0])
    return scene


def detour_ratio(y):
    straight = math.dist(START, GOAL)
    return (math.dist(START, (0, y)) + math.dist((0, y), GOAL)) / straight


def main():
    args = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    args.add_argument("--points", type=int, default=6, help="openings between 1.2 m and 6.8 m north")
    args.add_argument("--png", default="detour_sweep.png", help="where the plot goes (with matplotlib)")
    args.add_argument("--seed", type=int, default=1)
    a = args.parse_args()
    ys = [1.2 + (6.8 - 1.2) * k / max(1, a.points - 1) for k in range(a.points)]
    rows = []
    print(f"{'opening y m':>11} {'detour ratio':>12} {'effort s':>9} {'baseline s':>10}  moved")
    for y in ys:
        scene = scene_with_opening_at(y)
        effort = ctamp.solve(scene, mode="effort", seed=a.seed)
        base = ctamp.solve(scene, mode="blocked-only", seed=a.seed)
        rows.append((detour_ratio(y), effort.total_effort, base.total_effort))
        print(f"{y:11.2f} {rows[-1][0]:12.2f} {effort.total_effort:9.2f} {base.total_effort:10.2f}  "
              f"{', '.join(effort.moved_objects) or '-'}")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not found (Debian: python3-matplotlib): no plot")
        return
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot([r[0] for r in rows], [r[1] for r in rows], "o-", label="effort mode (may move the board)")
    ax.plot([r[0] for r in rows], [r[2] for r in rows], "s--", label="blocked-only baseline (detours)")
    ax.set_xlabel("detour ratio (detour length / straight line)")
    ax.set_ylabel("execution time (s)")
    ax.set_title("NAMO: moving the board against driving round")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(a.png, dpi=120)
    print(f"plot: {a.png}")


if __name__ == "__main__":
    main()
