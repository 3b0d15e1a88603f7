# Issue #32's throughput bar with the learner's updates overlapping the env steps and the learner on a CPU
# of its own (pin_cpus: the env subprocesses share the others, so an env step never preempts a gradient
# step); otherwise throughput_paper_sac_overlap.yaml. A 2-env fast training run of the paper's configuration
# (SB3's MlpPolicy, 2 x 256 ReLU on the flat 2511-number state, batch 256, one gradient step per env step),
# measured by benchmarks/training_throughput.py from its TensorBoard log. Not a run to learn from.
#   pgt train push --config benchmarks/configs/throughput_paper_sac_pinned.yaml --out RUN --no-progress
env_id: pushgraspthrow/PushGrasp-v0
algo: sac
total_timesteps: 5000
seed: 0
env_kwargs: {state: paper, action: paper, sim: fast, jaw_check: true, grasp_threshold: 0.1, beta: network}
policy: MlpPolicy
features: flat
net_arch: [256, 256]
learning_rate: 3.0e-4
batch_size: 256
gamma: 0.99
buffer_size: 100000
tau: 0.005
train_freq: 1
gradient_steps: -1
learning_starts: 1000
ent_coef: auto_0.1
bootstrap_truncation: false
n_envs: 2
torch_threads: 1
eval_every: 100000
eval_episodes: 2
checkpoint_every: 100000
overlap_updates: true
pin_cpus: true
