# Three 30 mm pads cannot close to a 5 mm radius: they overlap in the closed position.
name: bad-overlap
kind: radial
palm: {width: 0.1, depth: 0.1, height: 0.1}
finger_count: 3
open_radius: 0.06
closed_radius: 0.005
finger_length: 0.07
pad: {width: 0.03, height: 0.04, thickness: 0.01}
