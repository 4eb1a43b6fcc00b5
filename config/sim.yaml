# kinematic_sim parameters (docs/protocol.md defaults). scenario.* override the named scenario;
# <trajectory>.* shape the trajectory (its name also keys the random streams).
kinematic_sim:
  ros__parameters:
    # realtime: timer at rate_hz; lockstep: wait for the command of each step (one of 'realtime',
    # 'lockstep')
    mode: realtime
    # trajectory name: seed key, initial pose and length (one of 'circle', 'ellipse',
    # 'figure_eight', 'sine', 'line')
    trajectory: figure_eight
    scenario: ideal  # disturbance scenario (one of 'ideal', 'noise', 'noise_slip')
    seed: 0  # base seed of the disturbance streams (>= 0)
    trial: 0  # trial index (stream key) (>= 0)
    dt: 0.02  # model step (lock-step; real time uses 1 / rate_hz) [s] (> 0.0)
    rate_hz: 50.0  # real-time step rate [Hz] (> 0.0)
    steps: 0  # number of steps; 0 = round(trajectory length / dt) (>= 0)
    use_clock: false  # publish /clock (sim time) at every step
    wait_for_subscribers: 1  # odometry subscribers to wait for before step 0 (>= 0)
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
    # real time: wait for reference/path and take step 0 at its first stamp (odometry stamps =
    # that origin + k dt)
    sync_to_reference: false
    odom_frame: odom  # frame of the odometry pose
    base_frame: base_link  # child frame of the odometry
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
