map:
  file: room.ply
  scale: 1.0
  up_axis: z
camera:
  intrinsics: [320, 240, 262.5, 262.5, 159.5, 119.5]
  T_body_cam:
    xyz: [0.1, 0, 0.2]
    quaternion_wxyz: [0.5, -0.5, 0.5, -0.5]
init:
  mode: pose
  pose: [1, 2, 1.5, 1, 0, 0, 0]
  height: [1.2]
lcm:
  channels:
    kinect_frame: CAM
