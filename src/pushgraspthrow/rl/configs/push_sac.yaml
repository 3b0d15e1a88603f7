# Task 1 (PushGrasp-v0), SAC from scratch in the paper's MDP: the 2511-number state (50 x 50 grasp
# map + 11 numbers), the continuous push action anywhere in the workspace (action: paper, no rule
# inside), the paper's reward and terminals and its hyperparameters (Table I), for the paper's 100k
# env steps. Trained in the fast simulator (sim: fast: the gripper alone, checked against the full
# arm by benchmarks/bench_training_sim.py), one gradient step per env step (gradient_steps: -1).
# n_envs: 1 because SAC and DDPG train side by side, one core each; a run alone on 2 cores goes
# faster with n_envs: 2 (env steps in 2 subprocesses while the learner waits; BENCHMARKS.md).
# The grasp decision keeps the jaw check and the calibrated 0.1
# threshold of every evaluation (the paper's 0.7 is evaluated too: --grasp-threshold 0.7); the
# reward's beta and the state's quality numbers are the network's target quality (beta: network),
# as the paper's: the jaw-checked quality is 0 until the target is all but graspable, which left the
# improvement reward dead and those numbers 0 (RESULTS.md, issue #33, attempt 1).
# The networks read the state through features: push_cnn (rl/features.py: a small CNN on the grasp
# map, the 11 numbers in the action's units) before the paper's 2 x 256 ReLU layers: an MLP on the
# flat 2500-number map over-fits it and never relates the push start to the target (attempt 3:
# pushes drifted away from the target; RESULTS.md, issue #33, attempt 4). learning_starts: 5000
# uniform random pushes first, for a critic that has seen pushes at every place and direction.
# Replay buffer: 100k transitions, i.e. every transition of the run (the paper's 1e6 of 2511-number
# states would be ~20 GB, and never more than 100k fill it in a 100k-step run).
env_id: pushgraspthrow/PushGrasp-v0
algo: sac
total_timesteps: 100000
seed: 0
env_kwargs: {state: paper, action: paper, sim: fast, jaw_check: true, grasp_threshold: 0.1, beta: network,
             time_in_state: true, heightmap_in_state: true}
# The critic also reads how many of the 5 pushes were made (time_in_state; policy: paper_actor keeps the
# actor on the paper's 2511 numbers): the paper's state cannot tell the last push, whose return ends,
# from the first, so the 5-push end could not anchor the critic's values, and the greedy max inflated
# them (DDPG, attempt 4b: Q 1.2 on the buffer's own pushes whose returns average -0.09, at every push
# alike; RESULTS.md, issue #33, attempt 6).
# policy: paper_actor_relative: its critic also reads the push seen from the target (start minus target,
# direction against the line to it; rl/policies.py): on attempt 3's pushes that lifts the probe's AUC of
# "this push ends in a grasp" from 0.833 to 0.961 (RESULTS.md, issue #33, attempt 7); attempt 6's DDPG
# critic, without it, was nearly flat over a state's pushes and its actor ignored where the target was.
# heightmap_in_state: the critic also reads the heightmap (a second channel under the grasp map; the actor
# does not): a grasp is decided by the jaw check, on the heights, which the paper's grasp map does not show,
# and without them attempt 8's critic, not its actor, limited the policy (RESULTS.md, issue #33, cause 7).
# policy: push_frame (rl/policies.py): the critic also sees the heightmap and grasp map around the target
# turned into the push's frame with the push drawn in (what the push runs into is then a local pattern,
# the same wherever the target is), and reads the numbers, not the whole map, beside it; the actor reads
# the paper's 2511 numbers (+ the grasp map cropped around the target it reads) and its push start is
# anchored there (a zero output starts at the target). Attempt 9's critic ranked pushes no better with
# the heightmap, and attempt 8's best of 128 pushes by its critic made 32.7% where the rule's straight
# pushes make 74.5% (RESULTS.md, issue #33, attempt 10).
policy: push_frame
learning_rate: 3.0e-4
batch_size: 256
gamma: 0.99
buffer_size: 100000
tau: 0.005
train_freq: 1
gradient_steps: -1
target_update_interval: 1
learning_starts: 5000
net_arch: [256, 256]
features: push_cnn
# Hidden layers normalise before their ReLU (rl.features.NormReLU): without it the critic diverged once
# the actor grew greedy (critic loss 0.8 -> 7, Q far above any return, at 12-14k steps; DDPG's at 8-10k;
# RESULTS.md, issue #33, attempt 4).
layer_norm: true
action_noise_sigma: 0.1
# The entropy coefficient is learned (SB3's auto) from 0.1 instead of SB3's 1.0: from 1.0 the deterministic
# policy stayed at 0-6% until the coefficient had fallen below 0.1, 10k of the 100k steps (attempt 7).
ent_coef: auto_0.1
eval_every: 2000
eval_episodes: 50
success_threshold: 0.9
checkpoint_every: 5000
torch_threads: 1
n_envs: 1
# The paper ends an episode after 5 pushes: the return stops there (SB3 would bootstrap the time limit,
# and SAC's entropy bonus then outweighs the grasp's reward: RESULTS.md, issue #33, attempt 2).
bootstrap_truncation: false
