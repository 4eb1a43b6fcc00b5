# The paper's Monte Carlo study, made exact (docs/protocol.md v2). Every value is a key here;
# `pkblc-study run config/study_paper.yaml --out results/paper` runs it and prints Table 1.
study:
  name: paper
  seed: 0             # base seed of every noise / slip stream, keyed by (seed, trajectory, trial)
  trials: 8           # per (law, trajectory, scenario): 8 x 5 x 3 = 120 runs per law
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

trajectories:
  circle: {radius: 2.0, period: 40.0, duration: 40.0}
  ellipse: {a: 2.5, b: 1.5, period: 40.0, duration: 40.0}
  figure_eight: {amplitude: 2.0, period: 40.0, duration: 40.0}
  sine: {speed: 0.3, amplitude: 0.5, wavelength: 3.0, duration: 30.0}
  line: {speed: 0.3, heading: 0.5235987755982988, duration: 30.0}

scenarios:
  ideal: {noise: false, slip: false}
  noise: {noise: true, sigma_xy: 0.02, sigma_theta: 0.02, slip: false}
  noise_slip: {noise: true, sigma_xy: 0.02, sigma_theta: 0.02, slip: true, slip_low: 0.05,
               slip_high: 0.25, slip_jitter: 0.05, slip_max: 0.9}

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
  nmpc: {trials: 1}           # them on the first trial only (15 runs each; the tables say so)

report:
  reference_law: pkblc      # paired comparisons: every law against P-KBLC
  bootstrap: 10000
  bootstrap_seed: 20260101
  confidence: 0.95
  figures: true
  rerun: true
  figure_trajectory: figure_eight
  figure_scenario: noise_slip
  table2: true              # steady state (t >= 10 s) and transient (t < 10 s) apart (v3)
