# Perception pipeline: segmentation inside the box, the batch-of-10 rule, 3D localisation and
# the thresholds of the predicates of L. Every value has a default in perception/pipeline.py.
detector:
  backend: sim        # sim | learned (the trained Faster R-CNN; see learned.yaml)
segmentation:
  mode: full          # full | bb | gt_masks | no_depth
  clusters: 8
  depth_margin: 0.08  # m beyond the depth range of the mask still kept
aliases:            # a movable's box or mask mostly inside another movable's at its depth: one object twice
  inside: 0.75
  mask_inside: 0.5
  depth_margin: 0.1
temporal:
  batch: 10
  match_iou: 0.3
localisation:
  trim: 0.03              # quantile at each end of every axis beyond which points may be outliers
  outlier_fraction: 0.15  # those farther beyond it than this fraction of the span between the quantiles
  outlier_distance: 0.01  # plus this (m) are cut
relations:
  close_distance: 0.35    # m; also the robot's CloseTo, from its base (docs/configs.md)
  free_clearance: 0.05
  free_band: 0.3          # of the height: neighbours no taller stay below where the hand closes
  grasp_radius: 0.04
  on_tolerance: 0.05
  inside_height: 0.15
  front_margin: 0.05
  side_margin: 0.1
  holding_distance: 0.1
  found_confidence: 0.3
