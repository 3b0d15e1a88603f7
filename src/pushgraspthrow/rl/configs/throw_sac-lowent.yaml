# Task 2 (Throw-v0), SAC with a small fixed entropy coefficient instead of the learned one: a
# named variant of throw_sac.yaml (the paper configuration), reported beside it. Everything else
# is the paper's (Table I).
env_id: pushgraspthrow/Throw-v0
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
ent_coef: 0.005
