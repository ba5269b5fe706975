# A number that is not one: "field 'max_aperture': expected a number, got 'abc'".
name: bad-type
kind: parallel
palm: {width: 0.08, depth: 0.07, height: 0.09}
max_aperture: abc
finger_length: 0.06
pad: {width: 0.022, height: 0.0375, thickness: 0.008}
