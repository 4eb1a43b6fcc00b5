# The protocol's tuning procedure (v3, pkblc_ros/study/tuning.py):
# `pkblc-study tune config/tuning.yaml --apply-defaults`. Minimum mean RMSE on the training subset,
# subject to mean E_u <= 1.5 x E_ref per training trajectory and scenario (E_ref: the energy of the
# command that executes the reference on those runs, slip included); CMA-ES in log-gain space
# from each law's documented starting gains (`start` below, with the remaining Params defaults).
# Its output is the Params defaults, tuned_gains.yaml and the controller.yaml law sections.
study: study_paper.yaml      # robot, loop, trajectories, scenarios, metrics (its gains are not used)
train:
  trajectories: circle,figure_eight
  scenarios: ideal,noise,noise_slip
  trials: 4
  seed: 1                    # training draws differ from the study's (seed 0)
search:
  budget_factor: 1.5
  evaluations: 97            # gain sets per law: the start and 12 generations (the fixed budget)
  popsize: 8                 # one generation = one batch through the study executor
  sigma0: 0.5                # initial CMA-ES step in log-gain units (a factor of 1.65)
  seed: 1
laws:                        # which gains are tuned; the rest keep their documented values
  pkblc:
    tune: [k_x0, k_x1, k_y, k_theta0, k_theta1]
    start: {k_x0: 1.5, k_x1: 1.0, k_y: 25.0, k_theta0: 8.0, k_theta1: 2.0}
  lqr:                       # r_v fixes the scale of the quadratic cost; v_floor is structural
    tune: [q_x, q_y, q_theta, r_omega]
    start: {q_x: 20.0, q_y: 50.0, q_theta: 0.5, r_omega: 1.0}
  sliding_mode:              # boundary layers phi_1, phi_2 fixed (they set the chattering)
    tune: [k_0, q_1, p_1, q_2, p_2]
    start: {k_0: 3.0, q_1: 1.5, p_1: 0.05, q_2: 1.5, p_2: 0.2}
  pid:                       # i_max, tau_d structural; k_dx stays 0 (the kinematic PID)
    tune: [k_px, k_ix, k_py, k_iy, k_ptheta, k_dtheta]
    start: {k_px: 1.5, k_ix: 0.3, k_py: 6.0, k_iy: 0.5, k_ptheta: 2.5, k_dtheta: 0.05}
  pure_pursuit:
    tune: [k_s, k_i, lookahead]
    start: {k_s: 1.0, k_i: 0.1, lookahead: 0.3}
  adaptive_pure_pursuit:
    tune: [k_s, k_i, lookahead_0, k_v, lookahead_max]
    start: {k_s: 1.0, k_i: 0.1, lookahead_0: 0.15, k_v: 0.5, lookahead_max: 1.0}
  stanley:
    tune: [k_s, k_i, k_e, k_soft, k_delta]
    start: {k_s: 1.0, k_i: 0.1, k_e: 1.0, k_soft: 0.1, k_delta: 3.0}
  mpc_grid:                  # w_pos fixes the cost scale; grid sizes and horizon structural
    tune: [v_span, omega_span, w_theta, w_v, w_omega]
    start: {v_span: 0.4, omega_span: 2.0, w_theta: 0.02, w_v: 0.002, w_omega: 0.002}
  pure_pursuit_classic:      # the classic laws keep no time; frozen at the v2 tuning's gains
    hand_set: the gains of the v2 tuning (ideal and noise), kept so that these rows reproduce
      the v2 study's numbers beside the paper's
  adaptive_pure_pursuit_classic:
    hand_set: the gains of the v2 tuning (ideal and noise), kept so that these rows reproduce
      the v2 study's numbers beside the paper's
  stanley_classic:
    hand_set: the gains of the v2 tuning (ideal and noise), kept so that these rows reproduce
      the v2 study's numbers beside the paper's
  pkblc_i:                   # from P-KBLC's documented start, small integral gains
    tune: [k_x0, k_x1, k_y, k_theta0, k_theta1, k_iv, k_iw]
    start: {k_x0: 1.5, k_x1: 1.0, k_y: 25.0, k_theta0: 8.0, k_theta1: 2.0, k_iv: 0.3, k_iw: 0.05}
  mppi:                      # 1 000 samples x 30 steps per robot-step: out of the budget
    hand_set: Nav2's default sampling and the documented critic weights (one evaluation costs
      minutes)
  nmpc:                      # one solve per robot-step (N robots = N solves): out of the budget
    hand_set: the documented weights (one evaluation costs minutes)
output:
  gains: tuned_gains.yaml
  log: ../docs/tuning_log.md
