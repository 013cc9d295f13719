#!/usr/bin/env bash
# One command on a fresh Debian 12 machine: dependencies, build, main demo.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DCTAMP_BUILD_TESTS=OFF -DCTAMP_BUILD_BENCH=OFF
cmake --build build/release -j"$(nproc)"
echo "== ctamp-plan: NAMO, a light board blocks the short way (examples/namo/long_detour.yaml)"
build/release/apps/ctamp-plan examples/namo/long_detour.yaml --out build/demo --ktree build/demo/ktree.dot
echo "== the same with the blocked-only baseline (moves obstacles only when no detour exists)"
build/release/apps/ctamp-plan examples/namo/long_detour.yaml --mode blocked-only
echo "== executed in the simulated world: the board falls from the gripper, then an obstacle appears (replanning)"
build/release/apps/ctamp-plan examples/namo/long_detour.yaml --execute \
  --faults examples/replanning/dropped_and_blocked.yaml --out build/demo/execution
echo "== open in a browser: build/demo/plan.html (the plan in 3-D), build/demo/execution/execution.html"
echo "== pictures and data: build/demo/plan.svg, build/demo/solution.json, build/demo/ktree.dot,"
echo "   build/demo/execution/execution.svg and execution.json"
