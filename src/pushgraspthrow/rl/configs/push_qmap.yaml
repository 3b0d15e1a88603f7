# Task 1 (PushGrasp-v0), the learned push-value map (beyond the paper; issue #34): double DQN (rl/qmap.py)
# from scratch over 12288 dense candidates around the target (pushing/candidates.py: 16 directions x
# 3 kinds (a push over the table, a sweep over the target's top, a drag) x 16 x 16 start points 1.6 cm
# apart, 10 cm long), chosen on a target-centred image (heights, target mask, grasp quality, workspace,
# push budget). No rule anywhere: no rule proposals, labels or demonstrations; online, from the robot's
# own pushes, epsilon-greedy.
# Scenes: the paper's cubic scenes and piles together, even odds, 30% of the cubic targets against a wall
# or in a corner (scenes: training-walls; piles settled in the fast simulator and kept in whatever
# visibility class they settle into: 0.8 s a reset against 4 s).
# The grasp decision as every evaluation's (jaw check, 0.1); the paper's reward with the network's beta.
# gamma 0.8: a push that sets up the next one's grasp is worth 0.8 of the grasp (multi-step credit),
# while the 5-push budget, which the image shows, ends every return (bootstrap_truncation: false).
# The shipped push_qmap is this run stopped at 12,130 of its 30,000 steps (RESULTS.md, issue #34).
# push_qmap-straight.yaml: the first shipped map's, straight pushes and sweeps only (8192 candidates).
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
