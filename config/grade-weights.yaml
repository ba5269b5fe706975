# graspmap grade weights (docs/measures.md, "Grade").
# grade = alignment_min * (1 - centroid_distance) * sum_k w_k * normalised(measure_k) / sum_k w_k,
# every normalised measure in [0,1] (the worst finger's alignment and the contacts' nearness to
# the centroid gate the weighted mean).
# These are the defaults compiled into the library (GradeWeights::defaults()); a measure left
# out of a weights file gets weight 0. Weights must be finite and >= 0, at least one > 0.
weights:
  alignment_mean: 0.05
  alignment_min: 0.15
  friction_cone: 0.0       # a requirement of every kept grasp (compute --keep-outside-friction-cone)
  centroid_distance: 0.40
  polygon_area: 0.20
  polygon_shape: 0.10
  support: 0.10
  force_closure: 0.0
  epsilon_l1: 0.0
  epsilon_linf: 0.0
  gws_volume_l1: 0.0
  min_singular_value: 0.0
  isotropy: 0.0
  push: 0.0                # gates the grade instead (docs/measures.md, "Grade")
  friction_load: 0.0       # gates the grade instead
