# Perception for the execution monitor in simulation. Detection is the noisy SimDetector; the
# masks inside the boxes come from the simulator (the "GT masks" ablation), chosen when the
# colour segmentation had no self filter: with the arm in a table's box it took the arm's pixels
# for the table and the table grew towards the robot. Segmentation now leaves the robot's pixels
# (Frame.body) out, but the monitor's runs have not been measured with the colour segmentation.
segmentation:
  mode: gt_masks
temporal:
  batch: 10
