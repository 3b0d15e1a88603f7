# Task 1 (PushGrasp-v0), SAC, named configuration "residual": residual policy learning on the
# perception-only singulation rule (pushing/singulation.py). The policy sees the crop state (16x16
# target-centred windows of grasp map and heightmap + the paper's 11 numbers) plus the rule's
# proposed push (528 floats) and outputs a bounded correction of it (the zero action is the
# rule's push). The first 1000 steps explore uniformly over the correction range (so that the
# critic sees all of it before the actor follows it), the actor starts at the zero action and
# only the critic learns until step 2000, and each push costs 0.2 * mean(a^2) (the correction
# stays small unless it pays). The grasp decision checks that the jaws come down clear
# (jaw_check, as in every evaluation).
# The paper's hyperparameters except 2 gradient steps per env step (env steps cost ~0.2-0.4 s
# on this CPU, a gradient step ~5 ms). See envs/push_grasp.py.
env_id: pushgraspthrow/PushGrasp-v0
algo: sac
total_timesteps: 6000
seed: 0
env_kwargs: {state: crop, action: residual, action_penalty: 0.2, jaw_check: true, sim: full}  # the full arm, as its policies were trained (sim: fast trains faster)
learning_rate: 3.0e-4
batch_size: 256
gamma: 0.99
buffer_size: 100000
tau: 0.005
train_freq: 1
gradient_steps: 2
target_update_interval: 1
learning_starts: 1000
net_arch: [256, 256]
action_noise_sigma: 0.1
eval_every: 1000
eval_episodes: 30
success_threshold: 0.9
checkpoint_every: 500
torch_threads: 1
actor_init: zero
actor_warmup: 2000
