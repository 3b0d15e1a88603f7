# Task 1 (PushGrasp-v0), SAC: the paper's MDP (2511-dim state: 50x50 grasp map + 11 numbers;
# push start anywhere in the workspace) and hyperparameters (Table I). The paper's 1e6 buffer of
# 2511-dim states is ~20 GB; 100k transitions (~2 GB) fit this machine. One env step is a push
# (or the final grasp) with perception and the grasp network: ~0.2 s on one core.
env_id: pushgraspthrow/PushGrasp-v0
algo: sac
total_timesteps: 20000
seed: 0
env_kwargs: {state: paper, action: paper}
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
eval_episodes: 30
success_threshold: 0.9
checkpoint_every: 500
torch_threads: 1
