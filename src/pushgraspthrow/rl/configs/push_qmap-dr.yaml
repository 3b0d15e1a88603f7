# The push-value map as push_qmap.yaml (the shipped map's configuration), trained with domain
# randomisation (issue #35): every training episode draws its own errors from the robustness suite's
# models at their default levels (perturb/__init__.py), all at once: push and grasp poses off by the
# arm's control error, object friction and mass and the table's friction scaled, structured-light depth
# noise, and neighbours of unseen shapes and colours. These are the perturbations under which the shipped
# map dropped most (piles: control 5.9, depth noise 2.9 points; task1: unseen objects 5, control and
# friction 3). The camera's pose and intrinsics are left out: the wall registration (perception/heightmap.py)
# already takes their drop to 0-1 points, and their corrections would cost every fast-simulator look.
env_id: pushgraspthrow/PushGrasp-v0
algo: qmap
policy: qmap
total_timesteps: 30000
seed: 0
env_kwargs: {state: candidates, action: candidates, scenes: training-walls, sim: fast, jaw_check: true,
             grasp_threshold: 0.1, beta: network,
             drags: true,
             perturbations: "control,friction,mass,table_friction,depth_noise,unseen_objects"}
learning_rate: 3.0e-4
batch_size: 32
gamma: 0.8
buffer_size: 20000
tau: 0.01
target_update_interval: 1
train_freq: 2
gradient_steps: 1
learning_starts: 500
exploration_fraction: 0.2
exploration_initial_eps: 1.0
exploration_final_eps: 0.05
qmap_width: 32
eval_every: 2000
eval_episodes: 50
success_threshold: 0.9
checkpoint_every: 1000
torch_threads: 1
n_envs: 1
bootstrap_truncation: false
