# kinematic_sim parameters (docs/protocol.md defaults). scenario.* and plant.* override the named
# scenario's; <trajectory>.* shape the trajectory (its name also keys the random streams).
# Written from the params dataclasses by `python -m pkblc_ros.ros.param_files`; edit those
# (test/ros/test_config_files.py checks this file is what it writes).
kinematic_sim:
  ros__parameters:
    # realtime: timer at rate_hz; lockstep: wait for the command of each step (one of 'realtime',
    # 'lockstep')
    mode: realtime
    # trajectory name: seed key, initial pose and length (one of 'circle', 'ellipse',
    # 'figure_eight', 'sine', 'line')
    trajectory: figure_eight
    # disturbance scenario, or a realistic one of config/study_realistic.yaml (its plant and rate
    # limits the defaults of plant.* and robot.*) (one of 'ideal', 'noise', 'noise_slip',
    # 'latency', 'actuation', 'encoder_slip', 'realistic', 'realistic_ekf')
    scenario: ideal
    seed: 0  # base seed of the disturbance streams (>= 0)
    trial: 0  # trial index (stream key) (>= 0)
    dt: 0.02  # model step (lock-step; real time uses 1 / rate_hz) [s] (> 0.0)
    rate_hz: 50.0  # real-time step rate [Hz] (> 0.0)
    steps: 0  # number of steps; 0 = round(trajectory length / dt) (>= 0)
    use_clock: false  # publish /clock (sim time) at every step
    wait_for_subscribers: 1  # odometry subscribers to wait for before step 0 (>= 0)
    wait_for_truth_subscribers: 0  # ground_truth/odom subscribers to wait for before step 0 (>= 0)
    # imu and fix subscribers (each) to wait for before step 0 (an estimator) (>= 0)
    wait_for_sensor_subscribers: 0
    # before step 0, also wait until these files exist (separated by ':'; a recorder's
    # matched_file: its subscriptions have matched this node's publishers)
    wait_for_file: ''
    # command input: Twist or TwistStamped on cmd_vel, or Float64MultiArray [left, right] rad/s on
    # wheel_speeds (one of 'twist', 'twist_stamped', 'wheel_speeds')
    cmd_input: twist
    # real time: stop the robot when the last command is older than this [s] (> 0.0)
    cmd_timeout: 0.5
    # lock-step: send the odometry of a step again when its command has not come within this [s]
    # (> 0.0)
    resend_timeout: 0.25
    # 'x,y,theta' (m, m, rad); empty = the reference pose at t=0 displaced by the initial offsets
    initial_pose: ''
    initial_dx: -0.1  # initial offset along the reference heading [m]
    initial_dy: 0.15  # initial offset left of the reference [m]
    initial_dtheta: 0.15  # initial heading offset [rad]
    # real time: announce step 0 (odometry stamped 1 s ahead) to a reference that starts on the
    # first odometry, wait for its path, take step 0 at its first stamp
    sync_to_reference: false
    odom_frame: odom  # frame of the odometry pose
    base_frame: base_link  # child frame of the odometry
    fix_frame: map  # frame of the absolute fix
    exit_on_end: false  # exit when the last step is done
    report_path: ''  # JSON report written at the end (empty = none)
    robot:
      wheel_radius: 0.05  # wheel radius r [m] (> 0.0)
      wheel_separation: 0.3  # distance between the wheels L [m] (> 0.0)
      v_max: 1.0  # limit on |v| [m/s] (> 0.0)
      omega_max: 2.5  # limit on |omega| [rad/s] (> 0.0)
      wheel_speed_max: 25.0  # limit on each |wheel speed| [rad/s] (> 0.0)
      accel_v: 0.0  # limit on |dv/dt| of the command (0 = off) [m/s^2] (>= 0.0)
      accel_omega: 0.0  # limit on |domega/dt| of the command (0 = off) [rad/s^2] (>= 0.0)
