#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ with clang (ASan + UBSan) in build/fuzz
# and runs each for SECONDS_PER_TARGET seconds (default 60) on a corpus seeded
# from fuzz/seeds, the shared IPC benchmarks and the examples.
# Exits non-zero when a target crashed, leaked, timed out or ran out of memory;
# the input that did it is printed (build/fuzz/crashes/TARGET/...).
#   bash scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
seconds=${1:-60}
shift || true
all_targets=(fuzz_pddl_domain fuzz_pddl_problem fuzz_plan fuzz_scene fuzz_urdf)
if [ $# -gt 0 ]; then targets=("$@"); else targets=("${all_targets[@]}"); fi
jobs=${CTAMP_JOBS:-2}
build=build/fuzz

if [ -n "${CTAMP_SHARED_DIR:-}" ]; then shared=$CTAMP_SHARED_DIR; else shared=$root/../shared; fi
ipc=$shared/benchmarks/ipc

CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCTAMP_FUZZ=ON \
  -DCTAMP_BUILD_TESTS=OFF -DCTAMP_BUILD_BENCH=OFF -DCTAMP_INSTALL=OFF -DBUILD_SHARED_LIBS=OFF >/dev/null
# Only the fuzz targets and the libraries they link (not motion, tamp or the tools).
nice cmake --build "$build" -j"$jobs" --target "${targets[@]}"

# ---- corpora: seeds are copied in at run time, the shared files are never committed.
seed() {  # seed TARGET FILE...
  local dir=$build/corpus/$1
  shift
  mkdir -p "$dir"
  local f
  for f in "$@"; do
    [ -f "$f" ] || continue
    cp "$f" "$dir/seed-$(echo "$f" | md5sum | cut -c1-12)-$(basename "$f")"
  done
}
shopt -s nullglob globstar
if [ ! -d "$ipc" ]; then echo "ctamp fuzz: $ipc not found: seeding without the IPC benchmarks" >&2; fi
seed fuzz_pddl_domain "$ipc"/*/domain.pddl pddl/**/domain.pddl fuzz/seeds/pddl_domain/*
problems=()
for f in "$ipc"/*/*.pddl pddl/**/*.pddl; do
  [ "$(basename "$f")" = domain.pddl ] || problems+=("$f")
done
seed fuzz_pddl_problem "${problems[@]}" fuzz/seeds/pddl_problem/*
seed fuzz_plan fuzz/seeds/plan/*
seed fuzz_scene examples/**/*.yaml fuzz/seeds/scene/*
seed fuzz_urdf examples/robots/**/*.urdf fuzz/seeds/urdf/*

# ---- run
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
failed=()
for t in "${targets[@]}"; do
  crashes=$build/crashes/$t
  mkdir -p "$crashes"
  args=(-max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1
        -artifact_prefix="$crashes/")
  case $t in
    fuzz_pddl_domain|fuzz_pddl_problem|fuzz_plan) args+=(-dict="$root/fuzz/pddl.dict") ;;
    fuzz_scene) args+=(-dict="$root/fuzz/scene.dict") ;;
    fuzz_urdf) args+=(-dict="$root/fuzz/urdf.dict") ;;
  esac
  echo "ctamp fuzz: $t for ${seconds}s"
  log=$build/logs/$t.log
  mkdir -p "$(dirname "$log")"
  if nice "$build/fuzz/$t" "${args[@]}" "$build/corpus/$t" >"$log" 2>&1; then
    grep -E '^stat::(number_of_executed_units|average_exec_per_sec)' "$log" | sed "s/^/  /" || true
  else
    echo "ctamp fuzz: $t FAILED; log: $log" >&2
    grep -E 'ERROR: |SUMMARY: |==[0-9]+==|Test unit written to|artifact_prefix|deadly signal|Timeout|out-of-memory' \
      "$log" | head -20 >&2 || true
    sed -n 's/.*Test unit written to \(.*\)$/\1/p' "$log" | while read -r a; do
      echo "  crash input: $a (reproduce: $build/fuzz/$t $a)" >&2
    done
    failed+=("$t")
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "ctamp fuzz: findings in ${failed[*]}" >&2
  exit 1
fi
echo "ctamp fuzz: no findings in ${targets[*]} (${seconds}s each)"
