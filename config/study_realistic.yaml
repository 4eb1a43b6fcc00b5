# The realistic-plant study (docs/protocol.md v3): the paper's robot, trajectories, laws and tuned
# gains under protocol v3's plant scenarios. Every plant value is a key here (scenarios.<name>.plant,
# the rate limits as scenarios.<name>.robot); with every key off a run is bit for bit a v2 run.
# `pkblc-study run config/study_realistic.yaml --out results/realistic --docs docs/realistic.md`
# runs it and prints Table 2 beside Table 1.
study:
  name: realistic
  seed: 0             # base seed of every noise / slip stream, keyed by (seed, trajectory, trial)
  trials: 8           # per (law, trajectory, scenario): 8 x 5 x 5 = 200 runs per law
  batch_rows: 256     # most robots per vectorised batch (memory bound; results do not depend on it)
  keep_trial: 0       # the trial whose full traces feed Figures 1-2 and the Rerun recording

robot:                # differential drive, limits applied the same way for every law
  wheel_radius: 0.05
  wheel_separation: 0.30
  v_max: 1.0
  omega_max: 2.5
  wheel_speed_max: 25.0

loop:
  dt: 0.02            # 50 Hz, zero-order hold, exact arc integration
  initial_dx: -0.10   # initial pose = reference pose at t = 0 displaced in its body frame
  initial_dy: 0.15
  initial_dtheta: 0.15

metrics:
  tolerance: 0.05     # m
  accept_fraction: 0.9  # OUR acceptance rule (the paper defines none)
  steady_after: 10.0  # s: steady-state RMSE over t >= 10 s, transient IAE over t < 10 s

trajectories:
  circle: {radius: 2.0, period: 40.0, duration: 40.0}
  ellipse: {a: 2.5, b: 1.5, period: 40.0, duration: 40.0}
  figure_eight: {amplitude: 2.0, period: 40.0, duration: 40.0}
  sine: {speed: 0.3, amplitude: 0.5, wavelength: 3.0, duration: 30.0}
  line: {speed: 0.3, heading: 0.5235987755982988, duration: 30.0}

scenarios:            # protocol v3 'Scenarios of study_realistic.yaml', all with v2's initial offset
  latency:            # noise + a 60 ms loop (40 ms sensing, 20 ms actuation), typical of a ROS 2 base
    base: noise
    plant: {sensing_delay: 0.04, actuation_delay: 0.02}
  actuation:          # noise + diff_drive_controller-style rate limits + first-order wheel lag
    base: noise
    robot: {accel_v: 1.0, accel_omega: 4.0}
    plant: {lag_tau: 0.08}
  encoder_slip:       # dead reckoning from 4096-tick encoders with calibration errors + v2's slip
    base: noise_slip
    noise: false      # the encoders' pose carries no white noise
    plant: {odometry: encoders, encoder_ticks: 4096, radius_error: 0.002, separation_error: 0.01}
  realistic:          # all of the above at once
    base: noise_slip
    noise: false
    robot: {accel_v: 1.0, accel_omega: 4.0}
    plant: {sensing_delay: 0.04, actuation_delay: 0.02, lag_tau: 0.08, odometry: encoders,
            encoder_ticks: 4096, radius_error: 0.002, separation_error: 0.01}
  realistic_ekf:      # realistic, the law fed by the EKF (encoders + gyro + the late 1 Hz fix)
    base: noise_slip
    noise: false
    robot: {accel_v: 1.0, accel_omega: 4.0}
    plant: {sensing_delay: 0.04, actuation_delay: 0.02, lag_tau: 0.08, odometry: encoders,
            encoder_ticks: 4096, radius_error: 0.002, separation_error: 0.01,
            gyro_sigma: 0.005, gyro_bias_sigma: 0.002, fix_period: 1.0, fix_sigma_xy: 0.03,
            fix_sigma_theta: 0.02, estimator: ekf}

# Frozen default gains: written by `pkblc-study tune` (config/tuning.yaml), see docs/tuning_log.md.
gains: tuned_gains.yaml

laws:                 # the paper's eight in its order, then the additions; gains from the file above
  pkblc: {}
  lqr: {}
  sliding_mode: {}
  pid: {}
  pure_pursuit: {}            # the geometric laws keep to the clock (speed loop on the lag)
  adaptive_pure_pursuit: {}
  stanley: {}
  mpc_grid: {}
  pure_pursuit_classic: {}    # the classic geometric laws, which keep no time
  adaptive_pure_pursuit_classic: {}
  stanley_classic: {}
  pkblc_i: {}                 # P-KBLC with integral action
  mppi: {trials: 1}           # sampling MPC (Nav2's MPPI) and solver NMPC: their cost per run puts
  nmpc: {trials: 1}           # them on the first trial only (the tables say so)

report:
  reference_law: pkblc      # paired comparisons: every law against P-KBLC
  bootstrap: 10000
  bootstrap_seed: 20260101
  confidence: 0.95
  figures: true
  rerun: true
  figure_trajectory: figure_eight
  figure_scenario: realistic_ekf
  table2: true              # the steady state (t >= metrics.steady_after) and the transient apart
  table1_from: ../docs/study.md   # the paper study's Table 1, shown beside Table 2
