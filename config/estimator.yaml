# estimator parameters: the core's EKF over ROS (odom + imu + fix -> odometry/filtered). plant.*
# default to the plant of the named realistic scenario; pkblc-bringup passes every plant key.
estimator:
  ros__parameters:
    # a realistic scenario of config/study_realistic.yaml: its plant keys are the defaults of
    # plant.*
    scenario: realistic_ekf
    dt: 0.02  # odometry step: stamps are multiples of it [s] (> 0.0)
    odom_frame: odom  # frame of the estimate
    base_frame: base_link  # child frame of the estimate
