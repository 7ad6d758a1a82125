# Perception for the execution monitor in simulation. Detection is the noisy SimDetector; the
# masks inside the boxes come from the simulator (the "GT masks" ablation), chosen when the
# colour segmentation had no self filter: with the arm in a table's box it took the arm's pixels
# for the table and the table grew towards the robot. Segmentation now leaves the robot's pixels
# (Frame.body) out. Measured on 22 seeded task runs (`vigil experiment tasks --runs 2`, one fault
# each), the colour segmentation (`--set perception=perception/default`) completed 20 and these
# GT masks 21, the same runs but one (a spanner put away after a drop): too few runs to switch.
segmentation:
  mode: gt_masks
temporal:
  batch: 10
