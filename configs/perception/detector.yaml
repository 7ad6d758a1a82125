# Learned detector (Faster R-CNN, MobileNetV3-Large FPN, no pretrained weights) trained on
# domain-randomised renders of the lab. Defaults in perception/detector_training.py.
backend: backend/sim
model:
  score_threshold: 0.3
  fpn_levels: 4           # stride-8 features for the small tools of L
  fpn_channels: 128       # half torchvision's width: the stride-8 level costs less than two levels did
  anchors_per_level: true # 16 px anchors on the stride-8 map, 256 px on the pooled one
  norm: group             # batch norm at 4 images a batch stalled training from random weights
renders:            # training layouts; 20% of them (whole layouts) are the validation split
  first_seed: 1000
  layouts: 500
  views_per_layout: 8
  held_fraction: 0.1
holdout:            # unseen seeds, for the reported mAP@0.5
  first_seed: 50000
  layouts: 30
  views_per_layout: 8
train:
  iterations: 20000    # an upper bound: the time budget ends the run and drives the decay
  time_budget_s: 3600
  batch_size: 4
  learning_rate: 0.001
  warmup: 200
  checkpoint_every: 50
