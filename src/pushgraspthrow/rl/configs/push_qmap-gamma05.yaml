# The push-value map as push_qmap.yaml, but gamma 0.5 instead of 0.8 (issue #34). With gamma 0.8 and the
# network's beta a push that raises the network's rating to 0.97 without clearing the jaw check is worth
# 0.46 + 0.8 x 1.0 = 1.26 against 1.0 for a push that frees the target at once, and a push that changes
# nothing 0.7: the values of one-push and two-push plans overlap, and the map makes 1.45-1.58 pushes an
# episode on its development episodes (the rule 1.07 on task1). With gamma 0.5 the same plans are worth 0.96
# and 0.4 against 1.0: freeing the target now is worth the most unless a push raises the rating above 0.97,
# and a push that sets up the next one's grasp still earns half of it (multi-step credit). The reward is the
# paper's, unchanged (push_qmap-beta_grasp.yaml changes the reward instead).
env_id: pushgraspthrow/PushGrasp-v0
algo: qmap
policy: qmap
total_timesteps: 30000
seed: 0
env_kwargs: {state: candidates, action: candidates, scenes: training-walls, sim: fast, jaw_check: true,
             grasp_threshold: 0.1, beta: network,
             drags: true}
learning_rate: 3.0e-4
batch_size: 32
gamma: 0.5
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
