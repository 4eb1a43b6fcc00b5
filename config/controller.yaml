# controller parameters: the node, the robot limits and every law's default gains.
# Only the section of the selected `law` is declared; the others are ignored.
# Written from the params dataclasses by `python -m pkblc_ros.ros.param_files`; edit those
# (test/ros/test_config_files.py checks this file is what it writes).
controller:
  ros__parameters:
    law: pkblc  # tracking law (see pkblc_ros.core.laws.LAW_NAMES)
    # realtime: one command per period of rate_hz from the latest odometry; lockstep: compute on
    # each odometry message (one of 'realtime', 'lockstep')
    mode: realtime
    rate_hz: 50.0  # real-time control rate [Hz] (> 0.0)
    dt: 0.02  # control period given to the law in lock-step mode [s] (> 0.0)
    # zero command when the latest odometry is older than this (by arrival) [s] (> 0.0)
    odom_timeout: 0.25
    # zero command when the reference path is older than this (by arrival); 0 = a path never goes
    # stale (a built-in trajectory never does) [s] (>= 0.0)
    reference_timeout: 0.0
    # publish geometry_msgs/TwistStamped (ros2_control Jazzy diff_drive_controller) instead of
    # Twist
    enable_stamped_cmd_vel: false
    publish_wheel_speeds: false  # also publish wheel_speeds [left, right] rad/s
    # expected frame of the odometry (and of the reference when the odometry names none)
    odom_frame: odom
    base_frame: base_link  # frame of the robot (TwistStamped header)
    # real time: phase-lock the control period to the odometry (the step is due just after a
    # message arrives; one step per period whatever the odometry does)
    odom_trigger: true
    warn_period: 2.0  # minimum time between repeated warnings [s] (> 0.0)
    # at exit, write every ~/tracking row of the run and the counters to this JSON file (empty =
    # none; for finite runs: the rows are kept in memory, 120 bytes a command)
    report_path: ''
    max_path_poses: 200000  # reject reference paths with more poses (> 1)
    # stamps: the poses' stamps (strictly increasing); profile: a velocity profile along the
    # geometry; auto: the stamps when they increase, else a profile (one of 'auto', 'stamps',
    # 'profile')
    path_timing: auto
    path_speed: 0.5  # cruise speed of a profiled (untimed) path [m/s] (> 0.0)
    # speed change of a profiled path when robot.accel_v is 0 (off) [m/s^2] (> 0.0)
    path_accel: 0.5
    # reject: a path in another frame than the odometry is rejected; ignore: taken as is (one of
    # 'reject', 'ignore')
    frame_policy: reject
    # odometry time going back by more than this resets the controller (smaller steps back are
    # dropped) [s] (> 0.0)
    time_jump_threshold: 1.0
    # warn when the odometry is this far outside the span of a new path [s] (> 0.0)
    clock_offset_warning: 3.0
    # after the path's end, the robot is at the goal within this distance of its last pose [m] (>
    # 0.0)
    goal_tolerance: 0.05
    # a core trajectory as the reference instead of reference/path (its shape: the parameters
    # named after it), evaluated exactly at each odometry stamp; empty = reference/path (one of
    # '', 'circle', 'ellipse', 'figure_eight', 'sine', 'line')
    trajectory: ''
    # time 0 of trajectory: zero (time 0, the sim time of a lock-step run) or first_odom (the
    # stamp of the first odometry) (one of 'zero', 'first_odom')
    trajectory_start: zero
    # take reference/path in a helper process and read it from a pipe (the take of a large plan
    # would stall the control loop); false: in this process
    path_receiver: true
    # after the path's end, stop converging onto its last pose after this long [s] (>= 0.0)
    end_timeout: 10.0
    # durability of the path subscription: transient_local (a latched reference published before
    # the controller started still arrives) or volatile (a planner's plan topic, e.g. Nav2's,
    # which a transient-local reader does not match) (one of 'transient_local', 'volatile')
    path_durability: transient_local
    # configure and activate at start-up; false: stay unconfigured until ~/change_state (a
    # lifecycle manager)
    autostart: true
    local_plan_horizon: 2.0  # ~/local_plan: how far ahead of the reference time [s] (> 0.0)
    # time between ~/local_plan messages (built only while it has a subscriber) [s] (> 0.0)
    local_plan_period: 0.2
    diagnostics:
      period: 1.0  # time between /diagnostics messages [s] (> 0.0)
      hardware_id: ''  # hardware_id of every status; empty = the node's namespace, else its name
      odom_rate_warn: 10.0  # WARN when odometry arrives slower than this; 0 = never [Hz] (>= 0.0)
      # WARN when the latest odometry is older than this (ERROR beyond odom_timeout, where the
      # command is zero) [s] (> 0.0)
      odom_age_warn: 0.1
      # WARN when at least this share of a period's commands were saturated (> 0.0 and <= 1.0)
      saturation_warn: 0.5
      # WARN when at least this share of a period's commands were rate-limited (> 0.0 and <= 1.0)
      rate_limit_warn: 0.5
      error_warn: 0.25  # WARN when a period's largest position error exceeds this [m] (> 0.0)
      error_error: 1.0  # ERROR when a period's largest position error exceeds this [m] (> 0.0)
    robot:
      wheel_radius: 0.05  # wheel radius r [m] (> 0.0)
      wheel_separation: 0.3  # distance between the wheels L [m] (> 0.0)
      v_max: 1.0  # limit on |v| [m/s] (> 0.0)
      omega_max: 2.5  # limit on |omega| [rad/s] (> 0.0)
      wheel_speed_max: 25.0  # limit on each |wheel speed| [rad/s] (> 0.0)
      accel_v: 0.0  # limit on |dv/dt| of the command (0 = off) [m/s^2] (>= 0.0)
      accel_omega: 0.0  # limit on |domega/dt| of the command (0 = off) [rad/s^2] (>= 0.0)
    pkblc:
      # longitudinal gain at zero error, k_x(0); v += k_x e_x (sec. IV eq. 1, 4.2) [1/s] (> 0.0)
      k_x0: 5.792410289964888
      # slope of the scheduled longitudinal gain, k_x = k_x0 + k_x1 |e_x| (sec. 4.2); 0 = nominal
      # law [1/(m s)] (>= 0.0)
      k_x1: 2.89914643718792
      # lateral gain (constant, sec. 4.2: gamma_y); omega += v_d k_y e_y [1/m^2] (> 0.0)
      k_y: 25.580199972045648
      # heading gain at zero error; omega += v_d k_theta sin(e_theta) [1/m] (> 0.0)
      k_theta0: 4.841334332331899
      # slope of the scheduled heading gain, k_theta = k_theta0 + k_theta1 |e_theta| (sec. 4.2); 0
      # = nominal law [1/(m rad)] (>= 0.0)
      k_theta1: 1.6820188242449008
    lqr:
      q_x: 30.171319063248706  # state weight Q[0, 0] on the longitudinal error e_x [1/m^2] (> 0.0)
      q_y: 33.4042843338304  # state weight Q[1, 1] on the lateral error e_y [1/m^2] (> 0.0)
      # state weight Q[2, 2] on the heading error e_theta [1/rad^2] (> 0.0)
      q_theta: 0.686414941108622
      r_v: 1.0  # input weight R[0, 0] on u1 = v_d cos e_theta - v [s^2/m^2] (> 0.0)
      # input weight R[1, 1] on u2 = omega_d - omega [s^2/rad^2] (> 0.0)
      r_omega: 0.41032517613845265
      # floor on v_d in the linearisation, v_lin = max(v_d, v_floor), so (A, B) stays controllable
      # [m/s] (> 0.0)
      v_floor: 0.05
    sliding_mode:
      # lateral slope of the surface s_2 = e_theta + arctan(k_0 e_y) [1/m] (> 0.0)
      k_0: 4.142795305300394
      # proportional reaching gain on s_1 = e_x (v += q_1 s_1) [1/s] (>= 0.0)
      q_1: 3.160312270993042
      p_1: 0.04559390358518164  # switching gain on s_1 (v += p_1 sat(s_1 / phi_1)) [m/s] (>= 0.0)
      phi_1: 0.05  # boundary-layer width of s_1 [m] (> 0.0)
      q_2: 1.754479584594346  # proportional reaching gain on s_2 (omega += q_2 s_2) [1/s] (>= 0.0)
      # switching gain on s_2 (omega += p_2 sat(s_2 / phi_2)) [rad/s] (>= 0.0)
      p_2: 0.07312680239913776
      phi_2: 0.1  # boundary-layer width of s_2 [rad] (> 0.0)
    pid:
      k_px: 3.1196771850537477  # proportional gain on e_x (v += k_px e_x) [1/s] (>= 0.0)
      k_ix: 0.2565371154673223  # integral gain on e_x (v += k_ix I_x) [1/s^2] (>= 0.0)
      k_dx: 0.0  # derivative gain on e_x (v += k_dx D_x) [1] (>= 0.0)
      k_py: 8.92955805827776  # proportional gain on e_y (omega += k_py e_y) [rad/(m s)] (>= 0.0)
      k_iy: 0.15852518316609074  # integral gain on e_y (omega += k_iy I_y) [rad/(m s^2)] (>= 0.0)
      # proportional gain on e_theta (omega += k_ptheta e_theta) [1/s] (>= 0.0)
      k_ptheta: 2.0284534746036074
      # derivative gain on e_theta (omega += k_dtheta D_theta) [1] (>= 0.0)
      k_dtheta: 0.07054967543584546
      i_max: 0.5  # clamp on each integrator |I| [m s] (> 0.0)
      # time constant of the derivative low-pass filter; 0 = raw difference [s] (>= 0.0)
      tau_d: 0.1
    pure_pursuit:
      # first-step closest point: "clock" = window search around the reference point at t,
      # "global" = nearest point of the whole path (one of 'clock', 'global')
      initial_search: clock
      # along-track lag gain, v = v_c + k_s ds + k_i I, ds = s_clock - s_c [1/s] (>= 0.0)
      k_s: 5.889608393850865
      # integral gain on the along-track lag, v += k_i I, I = integral of ds dt [1/s^2] (>= 0.0)
      k_i: 0.10581345055025151
      i_max: 0.5  # clamp on the lag integrator |I| [m s] (> 0.0)
      # lookahead distance L_d along the path from the closest point [m] (> 0.0)
      lookahead: 0.30311908216624334
    adaptive_pure_pursuit:
      # first-step closest point: "clock" = window search around the reference point at t,
      # "global" = nearest point of the whole path (one of 'clock', 'global')
      initial_search: clock
      # along-track lag gain, v = v_c + k_s ds + k_i I, ds = s_clock - s_c [1/s] (>= 0.0)
      k_s: 2.7020156450456114
      # integral gain on the along-track lag, v += k_i I, I = integral of ds dt [1/s^2] (>= 0.0)
      k_i: 0.10807347093705465
      i_max: 0.5  # clamp on the lag integrator |I| [m s] (> 0.0)
      # lookahead at zero speed L_0 (L_d = L_0 + k_v |v|, clipped) [m] (>= 0.0)
      lookahead_0: 0.12030164881602493
      k_v: 0.46912797507846354  # lookahead per unit speed (L_d = L_0 + k_v |v|) [s] (>= 0.0)
      lookahead_min: 0.15  # lower clip L_min of the lookahead [m] (> 0.0)
      lookahead_max: 1.6095032589462168  # upper clip L_max of the lookahead [m] (> 0.0)
    stanley:
      # first-step closest point: "clock" = window search around the reference point at t,
      # "global" = nearest point of the whole path (one of 'clock', 'global')
      initial_search: clock
      k_e: 1.854683417747981  # cross-track gain k in arctan(k e / (k_soft + v)) [1/s] (>= 0.0)
      # softening speed k_soft in arctan(k e / (k_soft + v)) (keeps the term bounded at low speed)
      # [m/s] (> 0.0)
      k_soft: 0.0942735579744754
      k_delta: 2.2141979303907084  # heading-rate gain, omega += k_delta delta [1/s] (> 0.0)
      # weight of the path-curvature feedforward omega += k_ff v kappa_c (1 = Hoffmann
      # steady-state yaw, 0 = none) [1] (>= 0.0)
      k_ff: 1.0
      # along-track lag gain, v = v_c + k_s ds + k_i I, ds = s_clock - s_c [1/s] (>= 0.0)
      k_s: 2.241122844619301
      # integral gain on the along-track lag, v += k_i I, I = integral of ds dt [1/s^2] (>= 0.0)
      k_i: 0.21913011222819523
      i_max: 0.5  # clamp on the lag integrator |I| [m s] (> 0.0)
    mpc_grid:
      n_v: 11  # number of speed candidates (odd: the centre is v_d) (>= 1)
      n_omega: 21  # number of turn-rate candidates (odd: the centre is omega_d) (>= 1)
      v_span: 0.42416648653080913  # half-width of the speed grid around v_d [m/s] (> 0.0)
      # half-width of the turn-rate grid around omega_d [rad/s] (> 0.0)
      omega_span: 2.2445188432592302
      # grid spacing exponent g(u) = sign(u)|u|^p (1 = uniform, > 1 = denser near the feedforward)
      # [1] (>= 1.0)
      grid_power: 2.0
      horizon: 10  # prediction horizon H in control periods (>= 1)
      # weight of the squared position error to the timed reference, summed over the horizon
      # [1/m^2] (> 0.0)
      w_pos: 1.0
      # weight of the heading error 2 (1 - cos e_theta), summed over the horizon [1] (>= 0.0)
      w_theta: 0.006055704919169596
      w_v: 0.004334930858049988  # effort weight on (v - v_d)^2 [s^2/m^2] (>= 0.0)
      w_omega: 0.0031672296557783953  # effort weight on (omega - omega_d)^2 [s^2/rad^2] (>= 0.0)
    pure_pursuit_classic:
      # first-step closest point: "clock" = window search around the reference point at t,
      # "global" = nearest point of the whole path (one of 'clock', 'global')
      initial_search: clock
      # lookahead distance L_d along the path from the closest point [m] (> 0.0)
      lookahead: 0.4242640687119285
    adaptive_pure_pursuit_classic:
      # first-step closest point: "clock" = window search around the reference point at t,
      # "global" = nearest point of the whole path (one of 'clock', 'global')
      initial_search: clock
      lookahead_0: 0.3  # lookahead at zero speed L_0 (L_d = L_0 + k_v |v|, clipped) [m] (>= 0.0)
      k_v: 0.5  # lookahead per unit speed (L_d = L_0 + k_v |v|) [s] (>= 0.0)
      lookahead_min: 0.15  # lower clip L_min of the lookahead [m] (> 0.0)
      lookahead_max: 0.5  # upper clip L_max of the lookahead [m] (> 0.0)
    stanley_classic:
      # first-step closest point: "clock" = window search around the reference point at t,
      # "global" = nearest point of the whole path (one of 'clock', 'global')
      initial_search: clock
      k_e: 1.0  # cross-track gain k in arctan(k e / (k_soft + v)) [1/s] (>= 0.0)
      # softening speed k_soft in arctan(k e / (k_soft + v)) (keeps the term bounded at low speed)
      # [m/s] (> 0.0)
      k_soft: 0.11892071150027211
      k_delta: 0.75  # heading-rate gain, omega += k_delta delta [1/s] (> 0.0)
      # weight of the path-curvature feedforward omega += k_ff v kappa_c (1 = Hoffmann
      # steady-state yaw, 0 = none) [1] (>= 0.0)
      k_ff: 1.0
    pkblc_i:
      k_x0: 3.26522752539274  # longitudinal gain at zero error, k_x(0); v += k_x e_x [1/s] (> 0.0)
      # slope of the scheduled longitudinal gain, k_x = k_x0 + k_x1 |e_x| [1/(m s)] (>= 0.0)
      k_x1: 0.19078948759887085
      k_y: 29.00693659529346  # lateral gain (constant); omega += v_d k_y e_y [1/m^2] (> 0.0)
      # heading gain at zero error; omega += v_d k_theta sin(e_theta) [1/m] (> 0.0)
      k_theta0: 6.407702444392145
      # slope of the scheduled heading gain, k_theta = k_theta0 + k_theta1 |e_theta| [1/(m rad)]
      # (>= 0.0)
      k_theta1: 1.7673199876951502
      # integral gain of the speed channel, v += k_iv z_v, z_v = integral of e_x dt [1/s^2] (>=
      # 0.0)
      k_iv: 0.9039597073055672
      # integral gain of the turn-rate channel, omega += k_iw z_w, z_w = integral of (k_y e_y +
      # k_theta sin e_theta) dt [1/(m s)] (>= 0.0)
      k_iw: 0.1382289397457113
      u_v_max: 0.3  # clamp on the speed integral contribution |k_iv z_v| [m/s] (> 0.0)
      u_w_max: 0.5  # clamp on the turn-rate integral contribution |k_iw z_w| [rad/s] (> 0.0)
    mppi:
      samples: 1000  # sampled control sequences K (Nav2 batch_size) (> 0)
      # prediction horizon H in control periods (Nav2 time_steps, with model_dt = the control
      # period) (> 0)
      horizon: 30
      std_v: 0.2  # sampling standard deviation of v (Nav2 vx_std) [m/s] (> 0.0)
      std_omega: 0.4  # sampling standard deviation of omega (Nav2 wz_std) [rad/s] (> 0.0)
      # softmax temperature of the sample weights exp(-(S - min S) / temperature) (Nav2: 0.3) [1]
      # (> 0.0)
      temperature: 1.0
      # weight of the control cost gamma (u . eps) / std^2 (Williams et al. 2018; Nav2 gamma) [1]
      # (>= 0.0)
      gamma: 0.015
      # weight of the squared position error to the timed reference, summed over the horizon
      # [1/m^2] (>= 0.0)
      w_pos: 200.0
      # weight of the heading error 1 - cos(theta - theta_d), summed over the horizon [1] (>= 0.0)
      w_theta: 2.0
      # weight of (v - v_d)^2 + (omega - omega_d)^2, summed over the horizon [s^2/m^2] (>= 0.0)
      w_effort: 0.5
      # weight of the squared command rate |U_j - U_{j-1}|^2 / dt, summed over the horizon
      # [s^3/m^2] (>= 0.0)
      w_smooth: 0.0005
      seed: 0  # seed of the sampling noise (the stream is keyed by (seed, call counter)) (>= 0)
    nmpc:
      horizon: 20  # shooting intervals H (> 0)
      interval: 0.05  # length h of a shooting interval (horizon H h) [s] (> 0.0)
      w_pos: 50.0  # weight of the squared position error at each node [1/m^2] (>= 0.0)
      # weight of the heading error 2 (1 - cos(theta - theta_d)) at each node [1] (>= 0.0)
      w_theta: 1.0
      w_v: 0.1  # weight of (v - v_d)^2 at each node [s^2/m^2] (>= 0.0)
      w_omega: 0.02  # weight of (omega - omega_d)^2 at each node [s^2/rad^2] (>= 0.0)
      w_dv: 1.0  # weight of the speed change (v_k - v_{k-1})^2 [s^2/m^2] (>= 0.0)
      # weight of the turn-rate change (omega_k - omega_{k-1})^2 [s^2/rad^2] (>= 0.0)
      w_domega: 3.0
      w_terminal: 100.0  # weight of the terminal position and heading error [1/m^2] (>= 0.0)
      sqp_iterations: 1  # SQP iterations per control step (1 = real-time iteration) (> 0)
      first_iterations: 10  # SQP iterations of the first (cold) solve (> 0)
