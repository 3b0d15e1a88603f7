#!/usr/bin/env bash
# Re-measure every push-suite record that RESULTS.md's Task 1 and Task 3 tables are built from (the shipped
# SAC, DDPG and push-value map, the rule, random; Task 1 at the paper's grasp threshold; Task 3 on piles) on
# this machine, one core per lane, each lane taking the next evaluation from one queue, then rebuild the
# tables with `pgt report`.
# A change to the rule, the grasp check, the scenes or the envs changes every one of these records, and
# records made on another machine do not replay here (RESULTS.md, top), so they are re-measured together.
#
# Usage: benchmarks/remeasure_push.sh [LOGDIR]      (from the repository root, with `pgt` on PATH)
#        CORES="1" benchmarks/remeasure_push.sh     (lanes on these cores only, default "0 1"; a second
#                                                    invocation on the same LOGDIR shares the queue)
#        RAY=auto benchmarks/remeasure_push.sh      (every evaluation's episodes as tasks on a running Ray cluster)
# The episode counts are issue #33's: 100 a task1 scene, 100 a piles class, 200 Task 3 episodes, 100 cubic
# (random: 40), 20 a task1 scene at the paper's threshold.
# Each finished command leaves LOGDIR/<name>.done (its wall clock and command line); rerunning the script skips
# those, so an interrupted run resumes, and a .done written by hand keeps a record that is still valid
# (results/remeasure_log.txt says which were kept on the last run). A lane claims a command with
# LOGDIR/<name>.claim (its invocation's pid); a claim whose invocation is gone is taken over.
# Wall clocks: results/remeasure_log.txt.
set -euo pipefail
LOG=${1:-runs/remeasure}
CORES=${CORES:-0 1}
mkdir -p "$LOG"

# The queue, longest first (so the lanes end together): NAME, then the `pgt eval` arguments.
QUEUE=(
    "task1_qmap      task1 --algo qmap --episodes 100"
    "task1_heuristic task1 --algo heuristic --episodes 100"
    "task1_ddpg      task1 --algo ddpg --episodes 100"
    "task1_sac       task1 --algo sac --episodes 100"
    "piles_heuristic piles --algo heuristic --episodes 100"
    "piles_sac       piles --algo sac --episodes 100"
    "piles_ddpg      piles --algo ddpg --episodes 100"
    "piles_qmap      piles --algo qmap --episodes 100"
    "task3-piles_heuristic task3-piles --algo heuristic --episodes 100"
    "task3-piles_qmap      task3-piles --algo qmap --episodes 100"
    "piles_random    piles --algo random --episodes 40"
    "task1_random    task1 --algo random --episodes 40"
    "task1-0.7_ddpg  task1 --algo ddpg --episodes 20 --grasp-threshold 0.7"
    "task1-0.7_sac   task1 --algo sac --episodes 20 --grasp-threshold 0.7"
    "task3_heuristic task3 --algo heuristic --episodes 200"
    "task3_sac       task3 --algo sac --episodes 200"
    "task3_ddpg      task3 --algo ddpg --episodes 200"
    "task3_qmap      task3 --algo qmap --episodes 200"
    "cubic_heuristic cubic --algo heuristic --episodes 100"
    "cubic_ddpg      cubic --algo ddpg --episodes 100"
    "cubic_sac       cubic --algo sac --episodes 100"
    "cubic_qmap      cubic --algo qmap --episodes 100"
    "cubic_random    cubic --algo random --episodes 40"
)

out_of() {  # out_of NAME SUITE ALGO: where a command's records and summary go
    local dir="results/$2"
    [[ $1 == task1-0.7_* ]] && dir="results/task1/grasp_threshold_0.7/paper_mdp"
    echo "--out $dir --json $dir/${3}_seed0.json"
}

claim() {  # claim NAME: true if this lane takes NAME (unclaimed, or the run that claimed it is gone; not done)
    local file="$LOG/$1.claim" owner
    if ! (set -o noclobber; echo "$$" > "$file") 2> /dev/null; then
        owner=$(cat "$file" 2> /dev/null || true)
        if [ -n "$owner" ] && kill -0 "$owner" 2> /dev/null; then return 1; fi
        echo "$$" > "$file"  # an interrupted run left it (a lane that failed in a live run keeps it)
    fi
    [ ! -f "$LOG/$1.done" ]  # its lane may have finished it and gone since this lane looked
}

lane() {  # lane CORE: run the queue's unfinished, unclaimed commands pinned to CORE; stop at a failure
    local core=$1 entry name args start
    for entry in "${QUEUE[@]}"; do
        read -r name args <<< "$entry"
        [ -f "$LOG/$name.done" ] && continue
        claim "$name" || continue
        read -r -a argv <<< "$args"
        read -r -a out <<< "$(out_of "$name" "${argv[0]}" "${argv[2]}")"
        start=$SECONDS
        if [ -n "${RAY:-}" ]; then  # RAY=auto (a running cluster) or RAY=local: the episodes as Ray tasks
            pgt eval "${argv[@]}" "${out[@]}" --ray "$RAY" > "$LOG/$name.log" 2>&1 || return 1
        else
            taskset -c "$core" pgt eval "${argv[@]}" "${out[@]}" > "$LOG/$name.log" 2>&1 || return 1
        fi
        echo "$((SECONDS - start)) s: pgt eval ${argv[*]} ${out[*]}" > "$LOG/$name.done"
    done
}

pids=()
for core in $CORES; do
    lane "$core" &
    pids+=($!)
done
failed=0
for pid in "${pids[@]}"; do wait "$pid" || failed=1; done  # every lane ends before judging any
if [ "$failed" = 1 ]; then
    echo "a lane failed (its last command's log in $LOG); rerun to resume" >&2
    exit 1
fi
for entry in "${QUEUE[@]}"; do  # another invocation's lanes may still be at work
    read -r name _ <<< "$entry"
    [ -f "$LOG/$name.done" ] || { echo "$name: still running in another invocation" >&2; exit 0; }
done
pgt report
cat "$LOG"/*.done
