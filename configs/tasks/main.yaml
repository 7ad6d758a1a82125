# The README's main job: the paper's example task with the spray bottle slipping from the
# gripper on the way to the person. Other values come from configs/tasks/default.yaml's
# defaults in monitor/runner.py.
robot_config: backend/sim
perception: perception/monitor
seed: 0
robot_overrides:
  sim.layout.distractors_max: 0
  sim.layout.yaw_jitter_deg: 5.0   # the navigator stands off axis-aligned extents
  sim.camera_noise.enabled: true   # depth and pixel noise, depth lost at edges and on dark surfaces
faults:
  inject: [drop]
