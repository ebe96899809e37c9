odometry:
  - {channel: POSE_BODY, type: pose, trans_per_metre: 0.05, max_speed: 3}
  - channel: KINECT_REL_ODOMETRY
