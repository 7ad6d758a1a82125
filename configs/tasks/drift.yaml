# A task run with drifting odometry: tasks/default (the simulated detector, GT masks) plus wheel
# slip and heading error, and the lab's four walls as the floor plan the world model
# re-localises the base against (each batch, and after each of a search's base moves).
robot_config: backend/sim
perception: perception/monitor
seed: 0
robot_overrides:
  sim.layout.distractors_max: 0    # one object of each class, so names are unambiguous
  sim.layout.yaw_jitter_deg: 5.0   # the navigator stands off axis-aligned extents
  sim.camera_noise.enabled: true   # depth and pixel noise, depth lost at edges and on dark surfaces
  sim.odometry_drift.enabled: true # wheel slip, heading error per metre, a random walk of the heading
world:
  batch_frames: 10
  floor_plan:                      # the lab's walls (sim.layout.room_size 6 m, centred on the origin)
    walls: [[3.0, -3.0, 3.0, 3.0], [3.0, 3.0, -3.0, 3.0], [-3.0, 3.0, -3.0, -3.0], [-3.0, -3.0, 3.0, -3.0]]
monitor:
  max_replans: 5
faults:
  inject: []
search_steps: 50
search_clearance: 0.05   # m the search policy's base moves keep from what is perceived
