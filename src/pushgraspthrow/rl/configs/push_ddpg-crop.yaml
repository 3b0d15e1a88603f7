# Task 1 (PushGrasp-v0), DDPG, named configuration "crop": the paper's hyperparameters, with a
# compact state (16x16 target-centred windows of the grasp map and heightmap + the paper's 11
# numbers: 523 floats) and push starts placed relative to the target, to make training
# affordable on a 2-core CPU. See envs/push_grasp.py.
env_id: pushgraspthrow/PushGrasp-v0
algo: ddpg
total_timesteps: 20000
seed: 0
env_kwargs: {state: crop, action: target, sim: full}  # the full arm, as its policies were trained (sim: fast trains faster)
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
