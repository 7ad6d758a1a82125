# The paper's hyper-parameters: replay memory 1000, learning after 160 steps, batch 32,
# an update every 4 steps, 15-frame mental maps, 50-step episodes, epsilon 1 -> 0.1 over
# the first half of training. The paper trained for more than 4M steps.
env:
  episode_steps: 50
  mental_map: {history: 15, size: 84, target_salience: false}
qnet:
  dueling: false
train:
  total_steps: 4000000
  replay_size: 1000
  learning_starts: 160
  batch_size: 32
  updates_per_step: 0.25
  eps_start: 1.0
  eps_end: 0.1
  eps_fraction: 0.5
