"""Plans the NAMO examples in both modes and prints effort, planning time and what moved.

    PYTHONPATH=build/ci/python python3 examples/python/namo_modes.py
"""
import os
import sys

import ctamp

here = os.path.dirname(os.path.abspath(__file__))
scenes = sys.argv[1:] or [os.path.join(here, "..", "namo", f) for f in ("short_detour.yaml", "long_detour.yaml")]
print(f"{'scene':<20} {'mode':<13} {'status':<8} {'effort s':>9} {'plan s':>7}  moved")
for path in scenes:
    scene = ctamp.load_scene(path)
    for mode in ("effort", "blocked-only"):
        s = ctamp.solve(scene, mode=mode, seed=1)
        effort = f"{s.total_effort:9.2f}" if s.solved else f"{'-':>9}"
        print(f"{os.path.basename(path):<20} {mode:<13} {s.status:<8} {effort} {s.stats['total_seconds']:7.2f}  "
              f"{', '.join(s.moved_objects) or '-'}")
