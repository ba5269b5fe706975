name: robotiq-2f85
kind: parallel
tcp_offset: 0.055
palm: {width: 0.0848, depth: 0.075, height: 0.094}
max_aperture: 0.085
min_aperture: 0.0
finger_length: 0.0594
link_width: 0.022
closing: symmetric
pad: {width: 0.022, height: 0.0375, thickness: 0.008}
force: 235
close_speed: 0.15
