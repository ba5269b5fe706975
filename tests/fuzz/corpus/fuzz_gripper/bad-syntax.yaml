# An unterminated flow sequence (line 5): the parser reports the syntax error at line 6,
# where it finds the next key instead of the closing bracket.
name: bad-syntax
kind: parallel
palm: [0.08, 0.07, 0.09
max_aperture: 0.085
finger_length: 0.06
