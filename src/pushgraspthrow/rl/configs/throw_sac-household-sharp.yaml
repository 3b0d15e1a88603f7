# Task 2 beyond the paper (issue #39), sac, a sharper policy: the entropy coefficient learned from 0.01 and
# the target entropy -8 (SB3: 1.0 and -dim(action) = -4, a standard deviation of ~0.09 per action dimension of
# [-1, 1] before the tanh; -8: ~0.03), so that the mean SAC is evaluated at is the best throw, not the best
# under its own spread. Otherwise throw_sac-household.yaml: household objects (sponges, blocks, cans, balls from
# the piles' ranges) held where the grasp landed (up to 1 cm off centre, turned up to 15 deg), and the informed
# state: the paper's 10 numbers and what the robot measured of the held object (its seen footprint and height,
# the grasp's offset on it, the jaw opening; Throw-v0's docstring). Training starts each episode from one of 128
# objects grasped once (object_pool: a grasp costs ~0.3 s, a throw ~0.07 s); pgt eval task2 throws fresh ones.
# The shipped policies/throw_sac-household.* (RESULTS.md, issue #39).
env_id: pushgraspthrow/Throw-v0
env_kwargs: {objects: household, grasp_offset: 0.01, grasp_turn_deg: 15, state: informed, object_pool: 128}
algo: sac
total_timesteps: 15000
ent_coef: auto_0.01
target_entropy: -8.0
seed: 0
learning_rate: 3.0e-4
batch_size: 256
gamma: 0.99
buffer_size: 100000
tau: 0.005
train_freq: 1
gradient_steps: 1
target_update_interval: 1
learning_starts: 256
net_arch: [256, 256]
action_noise_sigma: 0.1
eval_every: 1000
eval_episodes: 100
success_threshold: 0.95
checkpoint_every: 1000
torch_threads: 1
