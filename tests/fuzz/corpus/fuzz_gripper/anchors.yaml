name: "quoted \x41"
kind: parallel
tcp_offset: 1e-1
pad: &pad {width: .02, height: 0.03, thickness: 0.01}
palm: {width: +0.1, depth: 0.05, height: .inf}
max_aperture: 0.08
min_aperture: 0.0
finger_length: 0.05
closing: symmetric
