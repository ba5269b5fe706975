name: radial-3f
kind: radial
tcp_offset: 0.072
palm: {width: 0.1054, depth: 0.0924, height: 0.121}
finger_count: 3
open_radius: 0.06
closed_radius: 0.012
finger_length: 0.075
link_width: 0.022
pad: {width: 0.02, height: 0.044, thickness: 0.01}
force: 40
close_speed: 0.05
