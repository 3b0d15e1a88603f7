#!/usr/bin/env bash
# Re-measure every push-suite record that RESULTS.md's Task 1 and Task 3 tables are built from (the shipped
# SAC and DDPG, learned from scratch in the paper's MDP; the rule; random) on this machine, in two lanes of
# one core each, then rebuild the tables with `pgt report`.
# A change to the rule, the grasp check, the scenes or the envs changes every one of these records, and
# records made on another machine do not replay here (RESULTS.md, top), so they are re-measured together.
#
# Usage: benchmarks/remeasure_push.sh [LOGDIR]      (from the repository root, with `pgt` on PATH)
#        RAY=auto benchmarks/remeasure_push.sh      (every evaluation's episodes as tasks on a running Ray cluster)
# The episode counts are issue #33's: 100 a task1 scene, 100 a piles class, 200 Task 3 episodes, 100 cubic
# (random: 40).
# Each finished command leaves LOGDIR/<name>.done (its wall clock and command line); rerunning the script skips
# those, so an interrupted run resumes, and a .done written by hand keeps a record that is still valid
# (results/remeasure_log.txt says which were kept on the last run). Wall clocks: results/remeasure_log.txt.
set -euo pipefail
LOG=${1:-runs/remeasure}
mkdir -p "$LOG"

run() {  # run CORE NAME ARGS...: `pgt eval ARGS` pinned to CORE, once
    local core=$1 name=$2 start=$SECONDS
    shift 2
    [ -f "$LOG/$name.done" ] && return 0
    if [ -n "${RAY:-}" ]; then  # RAY=auto (a running cluster) or RAY=local: the episodes as Ray tasks
        pgt eval "$@" --ray "$RAY" > "$LOG/$name.log" 2>&1
    else
        taskset -c "$core" pgt eval "$@" > "$LOG/$name.log" 2>&1
    fi
    echo "$((SECONDS - start)) s: pgt eval $*" > "$LOG/$name.done"
}

shipped() {  # shipped CORE SUITE ALGO EPISODES: a shipped (or baseline) policy on SUITE, its own summary
    run "$1" "${2}_$3" "$2" --algo "$3" --episodes "$4" --out "results/$2" --json "results/$2/${3}_seed0.json"
}

lane_a() {
    shipped 0 task1 sac 100
    shipped 0 piles sac 100
    shipped 0 task3 sac 200
    shipped 0 cubic sac 100
    shipped 0 task3 heuristic 200
    shipped 0 task1 heuristic 100
    shipped 0 task1 random 40
    shipped 0 piles random 40
}

lane_b() {
    shipped 1 task1 ddpg 100
    shipped 1 piles ddpg 100
    shipped 1 task3 ddpg 200
    shipped 1 cubic ddpg 100
    shipped 1 cubic heuristic 100
    shipped 1 cubic random 40
    shipped 1 piles heuristic 100
}

lane_a & a=$!
lane_b & b=$!
failed=0
wait "$a" || failed=1  # wait for both lanes before judging either
wait "$b" || failed=1
if [ "$failed" = 1 ]; then
    echo "a lane failed (its last command's log in $LOG); rerun to resume" >&2
    exit 1
fi
pgt report
cat "$LOG"/*.done
