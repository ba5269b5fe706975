name: r2
kind: radial
palm: {width: 0.1, depth: 0.1, height: 0.05}
finger_count: 2
angles: [0, 3.14159]
open_radius: 0.05
closed_radius: 0.02
finger_length: 0.06
pad: {width: 0.02, height: 0.03, thickness: 0.01}
closing: independent
