# The visual-search recipe for a small CPU budget: double DQN with a dueling head, 3-step
# returns, random-shift augmentation, soft target updates, and policy.pt an average of the
# online weights. Why each value: docs/experiments.md, "The search recipe".
env:
  episode_steps: 50
  target_sampling: {mode: adaptive, smoothing: 0.05, floor: 0.05}
  mental_map: {history: 15, size: 64}
  view_memory: {enabled: true, heading_bins: 12}
  reward: {scale: 1.0, power: 2.0, penalty: -0.002, threshold: 0.1}  # the paper's, rescaled
  detector: {backend: sim, score_threshold: 0.1}  # training runs the simulated detector
qnet:
  dueling: true
train:
  total_steps: 200000
  time_budget_s: 3600
  frames_per_batch: 100
  workers: 2
  replay_size: 100000
  learning_starts: 1000
  batch_size: 32
  updates_per_step: 0.2
  n_steps: 3
  double_dqn: true
  loss: smooth_l1
  lr: 0.00025
  gamma: 0.97
  target_update: soft
  target_tau: 0.01
  eps_fraction: 0.2
  eps_end: 0.05
  random_shift: 4
  checkpoint_every: 8000
  export: average  # policy.pt: an exponential average of the online weights
  average_tau: 0.001
  threads: 2
