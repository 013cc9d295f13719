#!/usr/bin/env bash
# One command on a fresh Debian 12 machine: dependencies, build, main demo.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
cmake -S . -B build/release -DCMAKE_BUILD_TYPE=Release -DCTAMP_BUILD_TESTS=OFF -DCTAMP_BUILD_BENCH=OFF
cmake --build build/release -j"$(nproc)"
echo "== ctamp-task: fetch the occluded can (pddl/mobile_manipulator/fetch_can.pddl), optimal A* with LM-cut"
build/release/apps/ctamp-task --search astar --validate \
  pddl/mobile_manipulator/domain.pddl pddl/mobile_manipulator/fetch_can.pddl
