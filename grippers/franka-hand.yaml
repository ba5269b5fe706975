# Franka Emika (Panda / FR3) hand, as a graspmap gripper model (docs/gripper.md).
# Units: metres. Wrist frame: origin at the palm centre on the palm face, z = approach,
# x = closing direction of finger 1 (docs/conventions.md).
#
# Sources (MuJoCo Menagerie model, /work/shared/data/grippers/franka_hand/hand.xml and its
# assets, in metres; the "hand" body frame is the robot flange, z = approach, fingers slide
# along y):
#  - max_aperture 0.08: Franka datasheet, 80 mm stroke; the XML's finger slide joints have
#    range 0..0.04 each (2 x 40 mm). The rubber pads (finger_1.obj) reach y = -0.0001 in the
#    finger frame, i.e. they meet at joint 0: min_aperture 0.
#  - pad 0.018 x 0.018 x 0.011: finger_1.obj (rubber fingertip) extent
#    17.9 (x) x 10.9 (y) x 17.8 (z) mm, at finger z 0.0361..0.0539.
#    (The collision box fingertip_pad_collision_1 is 17 x 8 x 17 mm.)
#  - palm 0.204 x 0.0633 x 0.0919: hand.stl (collision mesh) bounds x [-0.0316, 0.0316],
#    y [-0.104, 0.1004], z [-0.0259, 0.066]; its 0.204 m side lies along the finger motion,
#    so it is the palm's width (x). The palm face is hand.stl's top, flange z = 0.066.
#  - finger_length 0.0463: finger bodies at flange z = 0.0584, finger_0.obj tip at finger
#    z = 0.0539: tip at 0.1123, minus the palm face 0.066.
#  - link_width 0.021: finger_0.obj x extent 21 mm.
#  - tcp_offset 0.0374: Franka's documented TCP at 0.1034 m from the flange, minus 0.066
#    (it coincides with the pad centre, 0.0463 - 0.018/2 = 0.0373).
#  - closing symmetric: the XML couples finger_joint1 = finger_joint2.
#  - force 70: Franka Hand data sheet, continuous grasping force 70 N (maximum 140 N, short).
#  - close_speed 0.05: the data sheet's maximum gripper speed, about 0.1 m/s of aperture,
#    i.e. 0.05 m/s per finger.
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
