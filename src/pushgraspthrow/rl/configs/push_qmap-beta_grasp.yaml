# The push-value map as push_qmap.yaml, but with the reward's beta the jaw-checked grasp quality the grasp
# decision uses (beta: grasp) instead of the network's rating (issue #34). With the network's beta a push that
# raises the network's rating without clearing the jaw check is paid up to 0.46 (the paper's improvement reward
# at beta 0.97), so a plan of two pushes is worth up to 0.46 + 0.8 = 1.26 against 1.0 for a push that frees the
# target at once: the map learned plans of two pushes (1.45-1.58 pushes an episode on 200 development episodes,
# `benchmarks/validate_push.py`, where the rule needs 1.07 on task1). With the jaw-checked beta no push is paid
# before the target can be grasped (the quality stays under the 0.1 threshold until then: at most ~1e-8), a push
# that changes nothing costs 0.1 as before, and gamma 0.8 makes one push worth more than two.
env_id: pushgraspthrow/PushGrasp-v0
algo: qmap
policy: qmap
total_timesteps: 30000
seed: 0
env_kwargs: {state: candidates, action: candidates, scenes: training-walls, sim: fast, jaw_check: true,
             grasp_threshold: 0.1, beta: grasp,
             drags: true}
learning_rate: 3.0e-4
batch_size: 32
gamma: 0.8
buffer_size: 20000
tau: 0.01
target_update_interval: 1
train_freq: 2
gradient_steps: 1
learning_starts: 500
exploration_fraction: 0.2
exploration_initial_eps: 1.0
exploration_final_eps: 0.05
qmap_width: 32
eval_every: 2000
eval_episodes: 50
success_threshold: 0.9
checkpoint_every: 1000
torch_threads: 1
n_envs: 1
bootstrap_truncation: false
