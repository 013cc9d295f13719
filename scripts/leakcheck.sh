#!/usr/bin/env bash
# Leak check of the command-line tools: runs ctamp-validate, ctamp-task and ctamp-plan of a
# sanitizer build (-DCTAMP_SANITIZE=ON: ASan with LeakSanitizer, UBSan) over IPC benchmarks,
# the examples, and malformed inputs and bad options made from them. Every run must end with
# its expected exit status (docs/errors.md) and without any sanitizer report; a leak, a
# sanitizer report, a hang or another exit status fails the check.
#   bash scripts/leakcheck.sh BUILD_DIR [validate|task|plan ...]   (default: all three)
# Environment: CTAMP_IPC_DIR (default $CTAMP_SHARED_DIR/benchmarks/ipc, CTAMP_SHARED_DIR defaulting
# to ../shared), CTAMP_LEAKCHECK_TIMEOUT (seconds per run, 600), CTAMP_LEAKCHECK_KEEP=1
# keeps the logs (the folder is printed).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
if [ $# -lt 1 ]; then
  echo "usage: bash scripts/leakcheck.sh BUILD_DIR [validate|task|plan ...]" >&2
  exit 2
fi
build=$(cd "$1" && pwd)
shift
groups=("$@")
[ ${#groups[@]} -gt 0 ] || groups=(validate task plan)
if ! grep -q '^CTAMP_SANITIZE:BOOL=ON$' "$build/CMakeCache.txt" 2>/dev/null; then
  echo "ctamp leakcheck: $build is not a sanitizer build (configure it with -DCTAMP_SANITIZE=ON)" >&2
  exit 2
fi
if [ -n "${CTAMP_SHARED_DIR:-}" ]; then shared=$CTAMP_SHARED_DIR; else shared=$root/../shared; fi
ipc=${CTAMP_IPC_DIR:-$shared/benchmarks/ipc}
apps=$build/apps
data=$root/tests/data/fuzz_regressions

# exitcode=86: a sanitizer exit cannot pass for an expected status (ctamp-validate's 1 is
# ASan's default). The logs are searched for reports as well.
export ASAN_OPTIONS=detect_leaks=1:exitcode=86:halt_on_error=1:abort_on_error=0:symbolize=1
export LSAN_OPTIONS=exitcode=86:report_objects=1
export UBSAN_OPTIONS=exitcode=86:print_stacktrace=1:halt_on_error=1
limit=${CTAMP_LEAKCHECK_TIMEOUT:-600}   # seconds per run before it counts as a hang

work=$(mktemp -d "${TMPDIR:-/tmp}/ctamp-leakcheck.XXXXXX")
if [ "${CTAMP_LEAKCHECK_KEEP:-0}" = 1 ]; then
  trap 'echo "ctamp leakcheck: logs in $work"' EXIT
else
  trap 'rm -rf "$work"' EXIT
fi

runs=0
failures=()
sanitizer_re='ERROR: (AddressSanitizer|LeakSanitizer)|SUMMARY: (AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer)|runtime error:|WARNING: (AddressSanitizer|LeakSanitizer)'

# check NAME EXPECTED -- COMMAND...: EXPECTED is a comma-separated list of exit statuses.
check() {
  local name=$1 expect=$2
  shift 3
  local log=$work/$name.log rc=0 verdict=""
  local start=$SECONDS
  timeout -k 10 "$limit" "$@" >"$log" 2>&1 || rc=$?
  runs=$((runs + 1))
  if grep -qE "$sanitizer_re" "$log"; then
    verdict="sanitizer report"
  elif [ "$rc" = 124 ] || [ "$rc" = 137 ]; then
    verdict="no exit within ${limit}s"
  elif [[ ",$expect," != *",$rc,"* ]]; then
    verdict="exit status $rc, expected $expect"
  fi
  if [ -n "$verdict" ]; then
    echo "FAIL $name: $verdict ($((SECONDS - start))s): $*" >&2
    if [ "$verdict" = "sanitizer report" ]; then
      grep -E "$sanitizer_re|^    #[0-9]+ |Direct leak|Indirect leak" "$log" | head -60 >&2
    else
      tail -20 "$log" >&2
    fi
    failures+=("$name")
  else
    echo "ok   $name (exit $rc, $((SECONDS - start))s)"
  fi
}

# interrupt NAME EXPECTED AFTER -- COMMAND...: sends SIGINT after AFTER seconds (the tools stop
# their search and exit normally), then checks like check.
interrupt() {
  local name=$1 expect=$2 after=$3
  shift 4
  check "$name" "$expect" -- timeout --preserve-status -k 120 -s INT "$after" "$@"
}

need() {
  local tool
  for tool in "$@"; do
    if [ ! -x "$apps/$tool" ]; then
      echo "ctamp leakcheck: $apps/$tool is not built" >&2
      exit 2
    fi
  done
}
need_ipc() {
  if [ ! -f "$ipc/instances.tsv" ]; then
    echo "ctamp leakcheck: $ipc not found (put shared/ beside the checkout or set CTAMP_SHARED_DIR)" >&2
    exit 2
  fi
}

# Inputs written here: a solvable and an unsolvable toy task, malformed variants of real files.
cat >"$work/toy-domain.pddl" <<'EOF'
(define (domain toy) (:requirements :strips :typing :negative-preconditions)
  (:types room)
  (:predicates (at ?r - room) (door ?a ?b - room) (visited ?r - room))
  (:action go :parameters (?a ?b - room)
    :precondition (and (at ?a) (door ?a ?b) (not (visited ?b)))
    :effect (and (not (at ?a)) (at ?b) (visited ?b))))
EOF
cat >"$work/toy-unsolvable.pddl" <<'EOF'
(define (problem islands) (:domain toy)
  (:objects a b c d - room)
  (:init (at a) (visited a) (door a b) (door b a) (door c d) (door d c))
  (:goal (at d)))
EOF
cat >"$work/toy-wrong-domain.pddl" <<'EOF'
(define (problem p) (:domain not-toy) (:objects a - room) (:init (at a)) (:goal (at a)))
EOF
cat >"$work/toy-undeclared-object.pddl" <<'EOF'
(define (problem p) (:domain toy) (:objects a - room) (:init (at a) (door a zz)) (:goal (at a)))
EOF
# A problem for the domains of tests/data/fuzz_regressions/fuzz_pddl_domain (domain h).
cat >"$work/stub-problem-h.pddl" <<'EOF'
(define (problem p) (:domain h) (:init) (:goal (p c0)))
EOF
truncate_half() {  # truncate_half IN OUT: the first half of the bytes
  local n
  n=$(wc -c <"$1")
  head -c $((n / 2)) "$1" >"$2"
}

ipc_instances=(blocks/probBLOCKS-6-0.pddl gripper/prob01.pddl logistics/problogistics-6-0.pddl
               depot/pfile1.pddl driverlog/pfile1.pddl rovers/p01.pddl satellite/p01-pfile1.pddl
               miconic-simpleadl/s5-0.pddl elevators-sat08/p01.pddl transport-sat08/p01.pddl
               woodworking-sat08/p01.pddl visitall/problem12.pddl)

group_task() {
  need ctamp-task
  need_ipc
  local t=$apps/ctamp-task inst d p
  for inst in "${ipc_instances[@]}"; do
    d=$ipc/$(dirname "$inst")/domain.pddl
    p=$ipc/$inst
    check "task-${inst//\//-}" 0 -- "$t" "$d" "$p" --validate --plan-file "$work/plan-${inst//\//-}"
  done
  local bd=$ipc/blocks/domain.pddl bp=$ipc/blocks/probBLOCKS-6-0.pddl
  local gd=$ipc/gripper/domain.pddl gp=$ipc/gripper/prob01.pddl
  check task-mobile-manipulator 0 -- "$t" pddl/mobile_manipulator/domain.pddl pddl/mobile_manipulator/fetch_can.pddl --validate
  # The other searches and heuristics.
  check task-astar-lmcut 0 -- "$t" "$gd" "$gp" --search astar --validate
  check task-astar-max 0 -- "$t" "$bd" "$bp" --search astar --heuristic max --validate
  check task-wastar-add 0 -- "$t" "$bd" "$bp" --search wastar --heuristic add --weight 2 --validate
  check task-gbfs-nolandmarks 0 -- "$t" "$bd" "$bp" --search gbfs --no-landmarks --quiet
  check task-anytime 0,12 -- "$t" "$ipc/elevators-sat08/domain.pddl" "$ipc/elevators-sat08/p01.pddl" --search anytime --time-limit 5
  check task-blind 0 -- "$t" "$gd" "$gp" --search astar --heuristic blind
  # Unsolvable, limits, interruption.
  check task-unsolvable 10 -- "$t" "$work/toy-domain.pddl" "$work/toy-unsolvable.pddl"
  check task-unsolvable-astar 10 -- "$t" "$work/toy-domain.pddl" "$work/toy-unsolvable.pddl" --search astar
  check task-max-expansions 12 -- "$t" "$ipc/blocks/domain.pddl" "$ipc/blocks/probBLOCKS-10-0.pddl" --search astar --max-expansions 20
  check task-max-memory 12 -- "$t" "$ipc/visitall/domain.pddl" "$ipc/visitall/problem30.pddl" --search astar --heuristic blind --max-memory-mb 4
  interrupt task-sigint 0,12 3 -- "$t" "$ipc/blocks/domain.pddl" "$ipc/blocks/probBLOCKS-40-0.pddl" --search astar --heuristic blind
  # Malformed input and usage: exit 2.
  truncate_half "$bd" "$work/blocks-domain-half.pddl"
  truncate_half "$bp" "$work/blocks-problem-half.pddl"
  check task-truncated-domain 2 -- "$t" "$work/blocks-domain-half.pddl" "$bp"
  check task-truncated-problem 2 -- "$t" "$bd" "$work/blocks-problem-half.pddl"
  check task-problem-as-domain 2 -- "$t" "$bp" "$bp"
  check task-wrong-domain 2 -- "$t" "$work/toy-domain.pddl" "$work/toy-wrong-domain.pddl"
  check task-undeclared-object 2 -- "$t" "$work/toy-domain.pddl" "$work/toy-undeclared-object.pddl"
  check task-missing-file 2 -- "$t" "$work/no-such-domain.pddl" "$bp"
  check task-directory 2 -- "$t" "$bd" "$work"
  # A cost function value missing from :init (GroundingError). The grounding limits are not
  # exercised here: the default max_enumerations takes minutes under ASan (docs/robustness.md).
  sed 's/(= (drive-cost home table-front) 8)//' pddl/mobile_manipulator/fetch_can.pddl >"$work/missing-cost.pddl"
  check task-missing-cost 2 -- "$t" pddl/mobile_manipulator/domain.pddl "$work/missing-cost.pddl"
  check task-bad-search 2 -- "$t" "$bd" "$bp" --search nope
  check task-bad-weight 2 -- "$t" "$bd" "$bp" --weight 0.5
  check task-bad-costs 2 -- "$t" "$bd" "$bp" --costs free
  check task-unit-costs 0 -- "$t" "$bd" "$bp" --search wastar --costs unit --validate
  check task-no-arguments 2 -- "$t"
  check task-help 0 -- "$t" --help
}

group_validate() {
  need ctamp-validate ctamp-task
  need_ipc
  local v=$apps/ctamp-validate t=$apps/ctamp-task inst d p plan n
  for inst in "${ipc_instances[@]}"; do
    d=$ipc/$(dirname "$inst")/domain.pddl
    p=$ipc/$inst
    plan=$work/vplan-${inst//\//-}
    check "plan-for-validate-${inst//\//-}" 0 -- "$t" "$d" "$p" --quiet --plan-file "$plan"
    [ -s "$plan" ] || continue
    check "validate-${inst//\//-}" 0 -- "$v" "$d" "$p" "$plan"
    # Without its last action the plan misses the goal; without its first a precondition fails.
    n=$(grep -c '^(' "$plan")
    grep '^(' "$plan" | head -n $((n - 1)) >"$plan.nolast"
    grep '^(' "$plan" | tail -n +2 >"$plan.nofirst"
    check "validate-nolast-${inst//\//-}" 1 -- "$v" "$d" "$p" "$plan.nolast"
    check "validate-nofirst-${inst//\//-}" 1 -- "$v" "$d" "$p" "$plan.nofirst"
  done
  local bd=$ipc/blocks/domain.pddl bp=$ipc/blocks/probBLOCKS-6-0.pddl
  local bplan=$work/vplan-blocks-probBLOCKS-6-0.pddl
  printf '(pick-up b)\n(no-such-action a b)\n' >"$work/unknown-action.plan"
  printf '(pick-up b\n' >"$work/unclosed.plan"
  printf '0: (pick-up b) [1]\n1 (stack b a)\n' >"$work/bad-numbering.plan"
  printf '(pick-up nosuchblock)\n' >"$work/unknown-object.plan"
  truncate_half "$bd" "$work/blocks-domain-half.pddl"
  check validate-unknown-action 1,2 -- "$v" "$bd" "$bp" "$work/unknown-action.plan"
  check validate-unknown-object 1,2 -- "$v" "$bd" "$bp" "$work/unknown-object.plan"
  check validate-unclosed-step 2 -- "$v" "$bd" "$bp" "$work/unclosed.plan"
  check validate-bad-numbering 2 -- "$v" "$bd" "$bp" "$work/bad-numbering.plan"
  check validate-truncated-domain 2 -- "$v" "$work/blocks-domain-half.pddl" "$bp" "$bplan"
  check validate-wrong-domain 2 -- "$v" "$work/toy-domain.pddl" "$work/toy-wrong-domain.pddl" "$bplan"
  check validate-undeclared-object 2 -- "$v" "$work/toy-domain.pddl" "$work/toy-undeclared-object.pddl" "$bplan"
  check validate-missing-plan 2 -- "$v" "$bd" "$bp" "$work/no-such.plan"
  check validate-directory-plan 2 -- "$v" "$bd" "$bp" "$work"
  check validate-empty-plan 1 -- "$v" "$bd" "$bp" /dev/null
  local f
  for f in "$data"/fuzz_pddl_domain/*.pddl; do
    check "validate-fuzz-domain-$(basename "$f" .pddl)" 1 -- "$v" "$f" "$work/stub-problem-h.pddl" /dev/null
  done
  check validate-usage 2 -- "$v" "$bd" "$bp"
  check validate-help 0 -- "$v" --help
}

group_plan() {
  need ctamp-plan
  local pl=$apps/ctamp-plan s
  # Short budgets: solved or out of time, both must free everything. Few solves: a NAMO solve
  # takes 30-60 s of CPU under ASan, and the budget is not checked during base-pose sampling.
  check plan-blocked-only 0,12 -- "$pl" examples/namo/long_detour.yaml --mode blocked-only --time-limit 20
  check plan-table 0,12 -- "$pl" examples/cluttered_table/table.yaml --time-limit 10
  check plan-max-attempts 0,10,12 -- "$pl" examples/namo/all_blocked.yaml --max-attempts 2 --time-limit 20
  interrupt plan-sigint 0,12 5 -- "$pl" examples/namo/all_blocked.yaml --time-limit 300
  # Execution in the simulated world (monitoring, replanning) and the conditional plan.
  check plan-execute 0,12 -- "$pl" examples/namo/short_detour.yaml --execute --time-limit 20 \
    --out "$work/exec-out" --tree "$work/exec-out/tree.dot"
  # Malformed scenes (copies of short_detour.yaml with absolute paths and one fault each) and
  # usage: exit 2. The unmodified copy must load and plan.
  local base=$work/short_detour.yaml
  sed -e "s#\.\./robots/#$root/examples/robots/#" -e "s#\.\./\.\./pddl/#$root/pddl/#" \
    examples/namo/short_detour.yaml >"$base"
  check plan-copy-out-ktree 0,12 -- "$pl" "$base" --time-limit 20 --out "$work/plan-out" \
    --ktree "$work/plan-out/ktree.dot"
  sed 's/shape: box/shape: pyramid/' "$base" >"$work/bad-shape.yaml"
  sed 's/^task:/tusk:/' "$base" >"$work/bad-key.yaml"
  sed 's/(robot-at goal)/(robot-at nowhere/' "$base" >"$work/bad-goal.yaml"
  sed 's/(robot-at goal)/(robot-at nowhere)/' "$base" >"$work/unknown-location.yaml"
  sed 's#mobile_manipulator.urdf#missing.urdf#' "$base" >"$work/bad-urdf.yaml"
  sed 's#pose: \[0, 0, 0.251, 0\]#pose: [0, 0, 0.251]#' "$base" >"$work/short-pose.yaml"
  truncate_half "$base" "$work/half.yaml"
  for s in bad-shape bad-key bad-urdf short-pose half; do
    check "plan-$s" 2 -- "$pl" "$work/$s.yaml" --time-limit 20
  done
  # A goal that does not parse, or names a location the scene does not have, is bad input (2).
  check plan-bad-goal 2 -- "$pl" "$work/bad-goal.yaml" --time-limit 20
  check plan-unknown-location 2 -- "$pl" "$work/unknown-location.yaml" --time-limit 20
  for s in "$data"/fuzz_scene/*.yaml; do
    check "plan-fuzz-$(basename "$s" .yaml)" 2 -- "$pl" "$s"
  done
  printf 'faults: [ {\n' >"$work/bad-faults.yaml"
  check plan-bad-faults 2 -- "$pl" examples/namo/short_detour.yaml --execute --faults "$work/bad-faults.yaml"
  check plan-missing-faults 2 -- "$pl" examples/namo/short_detour.yaml --execute --faults "$work/no-such-faults.yaml"
  check plan-faults-without-execute 2 -- "$pl" examples/namo/short_detour.yaml --faults "$work/bad-faults.yaml"
  check plan-missing-scene 2 -- "$pl" "$work/no-such.yaml"
  check plan-bad-mode 2 -- "$pl" examples/namo/short_detour.yaml --mode nope
  check plan-bad-time-limit 2 -- "$pl" examples/namo/short_detour.yaml --time-limit -1
  check plan-help 0 -- "$pl" --help
}

for g in "${groups[@]}"; do
  case $g in
    validate|task|plan) "group_$g" ;;
    *) echo "ctamp leakcheck: unknown group '$g' (validate, task or plan)" >&2; exit 2 ;;
  esac
done
if [ ${#failures[@]} -gt 0 ]; then
  echo "ctamp leakcheck: ${#failures[@]} of $runs runs failed: ${failures[*]}" >&2
  exit 1
fi
echo "ctamp leakcheck: $runs runs of ${groups[*]}: no leak, no sanitizer report, expected exit statuses"
