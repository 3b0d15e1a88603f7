# Task 1 (PushGrasp-v0), SAC, named configuration "residual-mixed": push_sac-residual.yaml trained
# on a mix of the paper's cubic scenes and piles of 10 household-like objects (scenes: mixed,
# even odds; a pile's target is fully / partially visible or hidden with equal odds), so that
# the correction also learns from the piles that the cubic scenes never show. Everything else
# as push_sac-residual.yaml: crop state + the rule's proposal, actor starting at the zero action
# (the rule's push), 1000 steps of uniform exploration, critic-only until step 2000, 0.2 * mean(a^2)
# per push, jaw-checked grasp decision. Training evaluations draw mixed scenes too (seeds 1e6+).
env_id: pushgraspthrow/PushGrasp-v0
algo: sac
total_timesteps: 4000
seed: 0
env_kwargs: {state: crop, action: residual, action_penalty: 0.2, jaw_check: true, scenes: mixed, sim: full}  # the full arm, as its policies were trained (sim: fast trains faster)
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
