name: franka-hand
kind: parallel
tcp_offset: 0.0374
palm: {width: 0.204, depth: 0.0633, height: 0.0919}
max_aperture: 0.08
min_aperture: 0.0
finger_length: 0.0463
link_width: 0.021
closing: symmetric
pad: {width: 0.018, height: 0.018, thickness: 0.011}
force: 70
close_speed: 0.05
