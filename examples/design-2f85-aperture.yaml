# A gripper design study (docs/design.md): the Robotiq 2F-85 at three apertures and two finger
# lengths, next to the Franka hand, on the bundled tomato soup can.
#   build/graspmap design examples/design-2f85-aperture.yaml -o design-out/
# Paths are relative to this file; units are SI (metres, kilograms).
grippers:                    # shipped names or gripper files
  - franka-hand
base: robotiq-2f85           # a gripper whose fields are swept
sweep:                       # gripper YAML key paths (docs/gripper.md): lists of values
  max_aperture: [0.06, 0.085, 0.11]
  finger_length: [0.0594, 0.08]
combine: product             # every combination (6 designs); zip pairs the lists instead
objects:
  - path: 005_tomato_soup_can.obj   # files or globs ("scans/*.ply") of meshes and clouds
    support: auto                   # as compute --support: auto, none, z=H, plane=a,b,c,d
    mass: 0.349                     # kg (default: map.object_mass, else density x hull volume)
map:                         # compute's map settings, by their field names (docs/cli.md)
  resolution: 0.005
  orientations: 88
  points: 5000               # points sampled from a mesh (compute --points)
metrics:
  grade: 0.5                 # a good cell has grade >= 0.5
  k: 10                      # an object is covered with >= 10 good cells
  top: 100                   # epsilon_top: mean epsilon_l1 over the 100 best cells
