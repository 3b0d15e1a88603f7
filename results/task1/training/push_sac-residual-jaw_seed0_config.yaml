env_id: pushgraspthrow/PushGrasp-v0
algo: sac
total_timesteps: 4000
seed: 0
env_kwargs:
  state: crop
  action: residual
  action_penalty: 0.2
  jaw_check: true  # the default of PushGrasp-v0 when this run started (git c4244f5); explicit since
learning_rate: 0.0003
batch_size: 256
gamma: 0.99
buffer_size: 100000
tau: 0.005
train_freq: 1
gradient_steps: 2
target_update_interval: 1
learning_starts: 1000
net_arch:
- 256
- 256
action_noise_sigma: 0.1
ent_coef: auto
actor_init: zero
actor_warmup: 2000
eval_every: 1000
eval_episodes: 30
eval_seed: 1000000
success_threshold: 0.9
checkpoint_every: 500
torch_threads: 1
