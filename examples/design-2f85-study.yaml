# The worked study of docs/design.md ("Worked study"): the Robotiq 2F-85's aperture over
# 60-110 mm and its finger length over three values (15 designs) on the 10 shared YCB objects,
# with the physics success of a seeded sample of each map's top 10 % cells.
#   scripts/design_study.py --update      (runs graspmap design on this file, then the Spearman check)
# Paths are relative to this file: the shared data lies beside the project (../shared/data).
base: robotiq-2f85
sweep:
  max_aperture: [0.06, 0.07, 0.085, 0.10, 0.11]
  finger_length: [0.045, 0.0594, 0.08]       # 0.0594: the real finger
objects:   # the scan (*_visual.obj, else *_converted.ply) and its collision model: CoACD hulls, else the mesh's hull
  - {path: ../../shared/data/objects/002_master_chef_can/002_master_chef_can_converted.ply, collision: convex-hull}
  - {path: ../../shared/data/objects/003_cracker_box/cracker_box_visual.obj, collision: ../../shared/data/objects/003_cracker_box/collision_hulls}
  - {path: ../../shared/data/objects/004_sugar_box/004_sugar_box_converted.ply, collision: convex-hull}
  - {path: ../../shared/data/objects/005_tomato_soup_can/tomato_soup_can_visual.obj, collision: ../../shared/data/objects/005_tomato_soup_can/collision_hulls}
  - {path: ../../shared/data/objects/006_mustard_bottle/mustard_bottle_visual.obj, collision: ../../shared/data/objects/006_mustard_bottle/collision_hulls}
  - {path: ../../shared/data/objects/010_potted_meat_can/010_potted_meat_can_converted.ply, collision: convex-hull}
  - {path: ../../shared/data/objects/011_banana/banana_visual.obj, collision: ../../shared/data/objects/011_banana/collision_hulls}
  - {path: ../../shared/data/objects/024_bowl/bowl_visual.obj, collision: ../../shared/data/objects/024_bowl/collision_hulls}
  - {path: ../../shared/data/objects/035_power_drill/power_drill_visual.obj, collision: ../../shared/data/objects/035_power_drill/collision_hulls}
  - {path: ../../shared/data/objects/055_baseball/baseball_visual.obj, collision: ../../shared/data/objects/055_baseball/collision_hulls}
map:                                         # compute's defaults, stated
  resolution: 0.005
  orientations: 88
  points: 5000
metrics: {grade: 0.5, k: 10, top: 100}
physics:                                     # validate's protocol, the gripper's drive, on the table
  trials: 20                                 # cells per (design, object), uniform from its top 10 %
  seed: 1
  table: true
