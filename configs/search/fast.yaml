# A recipe for a small CPU budget, after the data-efficient DQN literature: double DQN with
# a dueling head, 3-step returns, a larger replay, more updates per step, random-shift
# augmentation and soft target updates. Mental maps draw the searched class salient (brighter
# with its score) above the other classes, at 64x64 (a third of the update cost of 84x84 here);
# the view memory tells the policy where it has looked and glimpsed the target. Training draws
# the targets it finds least more often (evaluation always draws uniformly). Two collector
# workers; the learner on two threads (here 47 ms an update against 68 ms on one, measured
# alone, and 42 ms on two since the maps are converted once; the shipped policy was trained
# on one, as torchrl's collector set it then). Training ends at 200k steps or after an hour,
# whichever comes first: the shipped policy's run took 40.9 min, its first minutes sharing the
# cores with an evaluation (31.6 min the run before; 88.7 min on a slow day, 36 steps a second
# against 108). 200k steps at 0.2 updates a step beat 160k
# at 0.25 (the same 40k updates over more data); 0.3 (60k updates, 1.6 h on a slow day) fell
# to 89.6%. A target-sampling floor of 0.05 (0.2 before) and a success bonus of 0.5 each gave
# the same success as without them (92.0% and 91.9% against 92.4%, within a point); the
# floor is kept, for its SPL and steps. gamma 0.99 instead of 0.97 fell to 86.0%.
env:
  episode_steps: 50
  target_sampling: {mode: adaptive, smoothing: 0.05, floor: 0.05}
  mental_map: {history: 15, size: 64}
  view_memory: {enabled: true, heading_bins: 12}
  # the paper's reward scaled by 1/50 (penalty -0.002): DQN learns far better with rewards of
  # order one (Mnih et al. clipped theirs to [-1, 1]). score**2 instead of the paper's score**5:
  # a small tool seen at 0.35 is worth 0.005 a step with the fifth power, too little to learn
  # to approach it beside furniture at 0.9 (0.59); the square gives 0.12 against 0.81. Paid
  # from a score of 0.1 (the SimDetector's floor) instead of the paper's 0.3: a small tool 3 m
  # away shows a few pixels at 0.1-0.3, and paying for those glimpses teaches the policy to
  # close in on them (92.0% -> 94.3% on the same held-out steps; the score itself, power 1,
  # with the same threshold: 92.5%; adding a success bonus of 0.5: 92.9%)
  reward: {scale: 1.0, power: 2.0, penalty: -0.002, threshold: 0.1}
  # training runs the simulated detector; the learned one reports from its floor of 0.1 too
  detector: {backend: sim, score_threshold: 0.1}
qnet:
  conv: paper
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
  # policy.pt holds an exponential average of the online weights over about 1000 updates
  # (5000 steps), a steadier greedy policy than the last weights. On the same 10000 held-out
  # steps, in the shipped run: 93.7% online, 94.7% target network (tau 0.01, about 100
  # updates), 96.3% average; the target network beat the online one in all four earlier runs
  # too (94.3 -> 95.1, 92.5 -> 94.0, 92.5 -> 93.9, 92.9 -> 94.2%)
  export: average
  average_tau: 0.001
  threads: 2
