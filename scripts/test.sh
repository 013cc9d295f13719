#!/usr/bin/env bash
# One command: dependencies, a warnings-as-errors Release build with every ctest
# suite (unit, packaging, module isolation), then the unit tests, a part of the integration
# tests and the leak check of the command-line tools under AddressSanitizer (with
# LeakSanitizer) and UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/deps.sh
jobs=$(nproc)
cmake -S . -B build/ci -DCMAKE_BUILD_TYPE=Release -DCTAMP_WERROR=ON
cmake --build build/ci -j"$jobs"
ctest --test-dir build/ci --output-on-failure -j"$jobs"

cmake -S . -B build/asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCTAMP_WERROR=ON -DCTAMP_SANITIZE=ON \
  -DCTAMP_BUILD_BENCH=OFF -DCTAMP_PACKAGE_TESTS=OFF
cmake --build build/asan -j"$jobs"
# The unit tests' few wall-clock budgets (anytime searches) are scaled as well.
CTAMP_TEST_TIME_SCALE=4 ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/asan --output-on-failure -j"$jobs" -L unit
# Whole planning runs under the sanitizers, their wall-clock budgets scaled by 4 (the planners
# run several times slower there; tests/common/time_scale.hpp). CI runs the NAMO planning tests,
# a replan after a drop, a contemplated branch and the conditional plan (about 6 minutes of
# CPU); CTAMP_SANITIZE_ALL=1 runs all 24 integration tests (about 20 minutes of CPU;
# docs/robustness.md).
integration=(-R '^(Namo|ConditionalPlan)\.|^Execution\.(DroppedObject|ContemplatedOcclusion|CancelledBefore)')
if [ "${CTAMP_SANITIZE_ALL:-0}" = 1 ]; then integration=(); fi
CTAMP_TEST_TIME_SCALE=4 ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  ctest --test-dir build/asan --output-on-failure -j"$jobs" -L integration \
  ${integration[@]+"${integration[@]}"} --no-tests=error
# The command-line tools over benchmarks, examples and malformed input with LeakSanitizer
# (scripts/leakcheck.sh): expected exit statuses, no leak, no sanitizer report.
ctest --test-dir build/asan --output-on-failure -j"$jobs" -L leakcheck --no-tests=error

# A short run of every libFuzzer target (clang, ASan + UBSan; only the libraries
# they need are built): a crash, leak, hang or unexpected exception fails CI.
bash scripts/fuzz.sh 10
