# Perception with the learned detector (Faster R-CNN on the camera's pixels), at the operating
# point chosen on 200 tuning scenes; the measurements: docs/configs.md. Every other value is the
# default of perception/pipeline.py, as in default.yaml.
backbone_weight: 0.1  # backbone features' weight beside colour in segmentation
detector:
  backend: learned
  score_threshold: 0.05  # the floor of the box head's own score filter
localisation:
  # largest side (m) a located object of each class may have (docs/configs.md)
  max_size: {cup: 0.16, spray_bottle: 0.37, hammer: 0.49, screwdriver: 0.35, spanner: 0.42, brush: 0.48,
             toolbox: 1.0}
  min_size: {person: 0.25, toolbox: 0.15}  # least largest side (m): below every true view (docs/configs.md)
  max_width: {person: 1.0}  # largest horizontal side (m): a person's extent is at most 0.83 m across
temporal:
  min_confidence: 0.05  # batch confidence from which a track is kept
relations:
  found_confidence: 0.2
  blocker_confidence: 0.2  # a neighbour weaker than this does not keep an object from being Free
occlusion:
  border_px: 6  # a learned box stops short of the hidden end: look 6 pixels past a mask
