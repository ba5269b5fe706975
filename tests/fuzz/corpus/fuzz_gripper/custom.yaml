name: test-custom
kind: custom
closing: independent
palm:
  width: 0.02
  depth: 0.02
  height: 0.01
fingers:
  - base: [-0.05, 0, 0.1]
    direction: [2, 0, 0]
    travel: 0.03
    finger_length: 0.13
    link_width: 0.01
    pad: &pad {width: 0.02, height: 0.04, thickness: 0.01}
  - base: [0.05, 0, 0.1]
    direction: [-1, 0, 0]
    travel: 0.03
    pad: *pad
