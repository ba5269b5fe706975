# Robotiq 2F-85 adaptive parallel gripper, as a graspmap gripper model (docs/gripper.md).
# Units: metres. Wrist frame: origin at the palm centre on the palm face, z = approach,
# x = closing direction of finger 1 (docs/conventions.md).
#
# Sources (MuJoCo Menagerie model, /work/shared/data/grippers/robotiq_2f85/2f85.xml, meshes in mm
# scaled by 0.001; body positions are in the "base" body frame, whose z is the approach axis and
# whose y is the closing axis):
#  - max_aperture 0.085: Robotiq spec sheet stroke 85 mm. Check against the XML: right pad body
#    at y = 0.0132 + 0.055 - 0.0189 = 0.0493, its collision boxes (pad_box1/2) reach
#    y = -0.0026 - 0.004 = -0.0066 in the pad frame, so the pad faces are 2 x 0.0427 = 85.4 mm
#    apart when open. min_aperture 0: the pads meet when closed (spec: 0-85 mm).
#  - pad 0.022 x 0.0375 x 0.008: pad_box1 + pad_box2 half sizes (0.011, 0.004, 0.009375) each,
#    stacked along z (pad.stl extent 22 x 5 x 37.5 mm, + 1.6 mm silicone_pad.stl).
#  - palm 0.0848 x 0.075 x 0.094: base.stl bounds x [-37.5, 37.5], y [-42.4, 42.4],
#    z [-4, 90] mm; its 84.8 mm side lies along the closing axis, so it is the palm's width (x).
#    The palm face (wrist origin) is the top of base.stl, base z = 0.090.
#  - finger_length 0.0594: pad bottom at base z = 0.0609 + 0.0375 + 0.01352 = 0.11192
#    (spring_link + follower + pad body offsets), pad top = 0.11192 + 0.0375 = 0.14942;
#    0.14942 - 0.090 = 0.0594.
#  - link_width 0.022: follower.stl is 15 mm wide, coupler.stl 27 mm; the pad width is used.
#  - tcp_offset 0.055: the XML's "pinch" site at base z = 0.145, minus the palm face 0.090.
#  - closing symmetric: the two 4-bar linkages are coupled (equality joint1 = joint2).
#  - force 235: Robotiq 2F-85 data sheet, grip force 20-235 N (adjustable); the maximum, which
#    the gripper holds for as long as it grips.
#  - close_speed 0.15: the data sheet's closing speed 20-150 mm/s (adjustable), the maximum,
#    read as the speed of each finger.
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
