# A three-finger radial hand with fingers 120 degrees apart, sized after the Kinova Jaco
# 3-finger hand (docs/gripper.md). It is an idealised model: each finger is a pad that moves
# straight toward the approach axis; the real Jaco's curling fingers sit at about 85, -51 and
# -129 degrees around its axis.
# Units: metres, radians. Wrist frame: origin at the palm centre on the palm face,
# z = approach, x = closing direction of finger 1 (docs/conventions.md).
#
# Sources (dm_control model, /work/shared/data/grippers/kinova_jaco_3finger/jaco_hand.xml and
# meshes_decimated/*.stl, in metres; the hand's mesh frame approaches along -z):
#  - palm 0.1054 x 0.0924 x 0.121: hand_3finger_main.stl bounds x [-0.0461, 0.0463],
#    y [-0.0508, 0.0546], z [-0.1209, 0]; the palm face is z = -0.1209. Finger 1 (the
#    Jaco's lone finger, on its +y side) closes along our +x, so its y extent is our width.
#  - finger_length 0.075: forward kinematics of the XML (knuckles at z = -0.115, proximal
#    phalanx 0.044 to the distal joint, distal mesh reaching x = 0.0437) put the fingertips at
#    z = -0.175 (open limit, 0.15 rad) to -0.196 (closed limit, 1.35 rad): 0.054..0.075 beyond
#    the palm face; the closed value is used.
#  - pad 0.02 x 0.044 x 0.01: finger_distal.stl cross-section 20.1 x 22.5 mm, length 43.7 mm
#    from the distal joint; thickness taken as half the mesh's 20 mm depth.
#  - open_radius 0.06: distal joints at radius 0.064 at the open limit, contact side of the
#    distal phalanx ~5 mm inside the finger axis. closed_radius 0.012: fingertips at radius
#    0.017 at the closed limit, minus the same ~5 mm.
#  - link_width 0.022: finger_proximal.stl is 23 mm wide.
#  - tcp_offset 0.072: the XML's "pinchsite" at z = -0.193, minus the palm face -0.1209.
#  - angles: default, equally spaced 0, 2pi/3, 4pi/3.
#  - force 40, close_speed 0.05: estimates of the same order as the Kinova 3-finger hands'
#    published grip force (tens of newtons) and closing time (about a second for the stroke);
#    not data-sheet values of this idealised model.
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
