# A task run from pixels: the learned detector and the colour/feature segmentation
# (perception/learned), the camera's depth and pixel noise on. Other values: tasks/default.
robot_config: backend/sim
perception: perception/learned
seed: 0
robot_overrides:
  sim.layout.distractors_max: 0    # one object of each class, so names are unambiguous
  sim.layout.yaw_jitter_deg: 5.0   # the navigator stands off axis-aligned extents
  sim.camera_noise.enabled: true   # depth and pixel noise, depth lost at edges and on dark surfaces
world:
  batch_frames: 10
  # views become remembered objects by class and place (docs/monitor.md)
  association: {mode: nearest, expected_confidence: 0.2, expected_confidence_by_class: {person: 0.5}}
  max_detection_depression_deg: 52  # steeper below the camera, the learned detector misses items (docs/configs.md)
  far_view_range: 2.5  # m; a container seen from farther keeps a nearer view's extent (docs/monitor.md)
monitor:
  max_replans: 5
faults:
  inject: []
search_steps: 50
search_clearance: 0.05   # m the search policy's base moves keep from what is perceived
