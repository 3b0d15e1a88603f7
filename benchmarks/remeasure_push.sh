#!/usr/bin/env bash
# Re-measure every push-suite record that RESULTS.md's Task 1 and Task 3 tables are built from (the rule,
# the shipped SAC and DDPG, the training seeds, random) on this machine, in two lanes of one core each,
# then rebuild the tables with `pgt report`. A change to the rule, the grasp check or the envs changes
# every one of these records, and records made on another machine do not replay here (RESULTS.md, top),
# so they are re-measured together, on one machine.
#
# Usage: benchmarks/remeasure_push.sh [LOGDIR]      (from the repository root, with `pgt` on PATH)
#        RAY=auto benchmarks/remeasure_push.sh      (every evaluation's episodes as tasks on a running Ray cluster)
# The training seeds' weights are not in the repository: the script trains any that is missing under $SEEDS
# from its recorded config (seed 0 of the mixed SAC took 68 min on one core; the others 20-40 min).
# 2 h 5 min on the project's 2-core AMD EPYC machine (2026-12-17, results/remeasure_log.txt, the last command
# started by hand on the core that came free), before the mixed-scene SAC seeds were added; by the measured
# times of every command (the log's end: those seeds' 830-921 s per suite) the lanes now take ~9,800 s and
# ~10,200 s, so ~2 h 50 min unattended. Each finished
# command leaves LOGDIR/<name>.done (its wall clock and command line); rerunning the script skips those, so an
# interrupted run resumes.
set -euo pipefail
LOG=${1:-runs/remeasure}
T=results/task1/training_seeds   # each seed's config, curve and meta (with its weights' policy_sha256)
SEEDS=${SEEDS:-runs/training_seeds}  # the seeds' weights; a missing one is trained again from T's config
mkdir -p "$LOG"
# the combined runs below write one summary per suite (shipped_seed<S>.json): drop the per-policy ones
rm -f results/{task1,piles,cubic,task3}/{heuristic,sac,ddpg}_seed{0,100}.json
rm -f results/{task1,piles}/seeds/*/summary.json  # `pgt report` reads the seeds' JSONL; no summary is rewritten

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

rebuild() {  # rebuild CORE NAME: train seed NAME again where its weights are missing (same config, same weights)
    local core=$1 name=$2
    [ -f "$SEEDS/$name/model.zip" ] && return 0
    flock "$LOG/$name.lock" sh -c "[ -f '$SEEDS/$name/model.zip' ] || taskset -c $core pgt train push \
        --config '$T/$name/config.yaml' --out '$SEEDS/$name' --no-progress > '$LOG/train_$name.log' 2>&1"
}

seed() {  # seed CORE SUITE ALGO CONFIG T: a training seed's policy on SUITE
    local core=$1 suite=$2 algo=$3 config=$4 t=$5
    rebuild "$core" "push_${config}_seed$t"
    run "$core" "${suite}_${config}_seed$t" "$suite" --algo "$algo" --policy "$algo=$SEEDS/push_${config}_seed$t/model.zip" \
        --episodes 100 --out "results/$suite/seeds/${config}_seed$t"
}

lane_a() {
    run 0 task1 task1 --algo heuristic,sac,ddpg --episodes 100 --out results/task1 --json results/task1/shipped_seed0.json
    for t in 0 1 2; do seed 0 piles sac sac-residual "$t"; seed 0 piles sac sac-residual-mixed "$t"; done
    seed 0 task1 sac sac-residual 0
    run 0 task3 task3 --algo sac,ddpg,heuristic --episodes 100 --out results/task3 --json results/task3/shipped_seed0.json
    run 0 cubic cubic --algo heuristic,sac,ddpg --episodes 100 --out results/cubic --json results/cubic/shipped_seed0.json
    run 0 cubic_random cubic --algo random --episodes 40 --out results/cubic --json results/cubic/random_seed0.json
    run 0 task1_random task1 --algo random --episodes 40 --out results/task1 --json results/task1/random_seed0.json
}

lane_b() {
    run 1 piles piles --algo heuristic,sac,ddpg --episodes 100 --out results/piles --json results/piles/shipped_seed0.json
    run 1 piles_random piles --algo random --episodes 40 --out results/piles --json results/piles/random_seed0.json
    for t in 1 2; do seed 1 task1 sac sac-residual "$t"; done
    for t in 0 1 2; do seed 1 task1 sac sac-residual-mixed "$t"; done
    for t in 1 2; do seed 1 task1 ddpg ddpg-residual "$t"; seed 1 piles ddpg ddpg-residual "$t"; done
    run 1 task3_100 task3 --algo sac,ddpg,heuristic --episodes 100 --seed 100 --out results/task3 \
        --json results/task3/shipped_seed100.json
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
