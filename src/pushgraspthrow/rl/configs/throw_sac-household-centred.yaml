# Task 2 beyond the paper (issue #39), sac, as throw_sac-household.yaml but with the centred reward
# (Throw-v0 reward="centred": a throw in the basket earns 1 - 0.5 (d / r)^2, d its rest point's distance from
# the basket's centre, r the basket's half-size). With the paper's reward every throw in pays alike; of the
# household SACs' misses on 500 development throws, 22 of 28 (seed 0) and 13 of 26 (seed 1) rested within
# 2.5 cm past the rim: the hidden release latency's spread carries a throw aimed near the rim out.
env_id: pushgraspthrow/Throw-v0
env_kwargs: {objects: household, grasp_offset: 0.01, grasp_turn_deg: 15, state: informed, object_pool: 128,
             reward: centred}
algo: sac
total_timesteps: 15000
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
