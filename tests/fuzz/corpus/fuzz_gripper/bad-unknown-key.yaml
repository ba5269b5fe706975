# A misspelt pad field (line 9): "unknown key 'pad.widht'".
name: bad-unknown-key
kind: parallel
palm: {width: 0.08, depth: 0.07, height: 0.09}
max_aperture: 0.085
finger_length: 0.06
pad:
  height: 0.0375
  widht: 0.022
  thickness: 0.008
