# A task run in simulation: the robot, perception, the monitor and the faults injected.
# Every value has a default in monitor/runner.py (RunConfig) and the modules it names.
robot_config: backend/sim
perception: perception/monitor
seed: 0
robot_overrides:
  sim.layout.distractors_max: 0    # one object of each class, so names are unambiguous
  sim.layout.yaw_jitter_deg: 5.0   # the navigator stands off axis-aligned extents
  sim.camera_noise.enabled: true   # depth and pixel noise, depth lost at edges and on dark surfaces
world:
  batch_frames: 10
monitor:
  max_replans: 5
faults:
  inject: []
search_steps: 50
search_clearance: 0.05   # m the search policy's base moves keep from what is perceived
