# Task 2 (Throw-v0), DDPG with domain randomisation of the release latency (issue #35): the paper
# configuration's (throw_ddpg.yaml), but every training episode's gripper release latency is drawn
# from the robustness suite's default latency perturbation (0-100 ms, against the nominal 0-50 ms),
# where the paper-configuration DDPG lost 10.7 points (its throws fell 19-33 cm short).
env_id: pushgraspthrow/Throw-v0
env_kwargs: {perturbations: latency}
algo: ddpg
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
