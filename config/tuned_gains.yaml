# Frozen default gains of every law, written by `pkblc-study tune` (tuning.yaml).
# Do not edit by hand: rerun the tuning. The log is docs/tuning_log.md.
gains:
  pkblc:
    k_x0: 4.242640687119286
    k_x1: 1.0
    k_y: 25.0
    k_theta0: 4.756828460010884
    k_theta1: 2.0
  lqr:
    q_x: 23.78414230005442
    q_y: 84.08964152537145
    q_theta: 0.125
    r_v: 1.0
    r_omega: 1.0
    v_floor: 0.05
  sliding_mode:
    k_0: 3.0
    q_1: 1.5
    p_1: 0.05
    phi_1: 0.05
    q_2: 1.5
    p_2: 0.2
    phi_2: 0.1
  pid:
    k_px: 4.242640687119286
    k_ix: 0.15
    k_dx: 0.0
    k_py: 8.485281374238571
    k_iy: 0.03125
    k_ptheta: 1.7677669529663689
    k_dtheta: 0.00625
    i_max: 0.5
    tau_d: 0.1
  pure_pursuit:
    initial_search: clock
    k_s: 3.0
    k_i: 1.0
    i_max: 0.5
    lookahead: 0.4242640687119285
  adaptive_pure_pursuit:
    initial_search: clock
    k_s: 3.0
    k_i: 1.0
    i_max: 0.5
    lookahead_0: 0.3
    k_v: 0.5
    lookahead_min: 0.15
    lookahead_max: 0.5
  stanley:
    initial_search: clock
    k_e: 1.0
    k_soft: 0.11892071150027211
    k_delta: 0.75
    k_ff: 1.0
    k_s: 3.0
    k_i: 1.0
    i_max: 0.5
  mpc_grid:
    n_v: 11
    n_omega: 21
    v_span: 0.47568284600108846
    omega_span: 2.8284271247461903
    grid_power: 2.0
    horizon: 10
    w_pos: 1.0
    w_theta: 0.01681792830507429
    w_v: 0.002
    w_omega: 0.002
  pure_pursuit_classic:
    initial_search: clock
    lookahead: 0.4242640687119285
  adaptive_pure_pursuit_classic:
    initial_search: clock
    lookahead_0: 0.3
    k_v: 0.5
    lookahead_min: 0.15
    lookahead_max: 0.5
  stanley_classic:
    initial_search: clock
    k_e: 1.0
    k_soft: 0.11892071150027211
    k_delta: 0.75
    k_ff: 1.0
  pkblc_i:
    k_x0: 4.242640687119286
    k_x1: 1.0
    k_y: 25.0
    k_theta0: 4.756828460010884
    k_theta1: 2.0
    k_iv: 3.0
    k_iw: 0.2
    u_v_max: 0.3
    u_w_max: 0.5
  mppi:
    samples: 1000
    horizon: 30
    std_v: 0.2
    std_omega: 0.4
    temperature: 1.0
    gamma: 0.015
    w_pos: 200.0
    w_theta: 2.0
    w_effort: 0.5
    w_smooth: 0.0005
    seed: 0
  nmpc:
    horizon: 20
    interval: 0.05
    w_pos: 50.0
    w_theta: 1.0
    w_v: 0.1
    w_omega: 0.02
    w_dv: 1.0
    w_domega: 3.0
    w_terminal: 100.0
    sqp_iterations: 1
    first_iterations: 10
tuning:
  config: config/tuning.yaml
  train:
    trajectories: circle,figure_eight
    scenarios: ideal,noise
    trials: 4
    seed: 1
  search:
    budget_factor: 1.5
    initial_step: 2.0
    min_step: 1.1
    max_evaluations: 150
    probe: 0.1
    min_improvement: 0.001
  reference_energy:
    circle: 4.934802180544679
    figure_eight: 7.062867199956529
  objective: min mean RMSE over the training runs s.t. mean E_u <= budget_factor x E_ref for every training
    (trajectory, scenario)
  laws:
    pkblc:
      law: pkblc
      tuned:
      - k_x0
      - k_x1
      - k_y
      - k_theta0
      - k_theta1
      start:
        k_x0: 1.5
        k_x1: 1.0
        k_y: 25.0
        k_theta0: 8.0
        k_theta1: 2.0
      start_rmse: 0.02172611729861047
      start_excess: 0.0
      start_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.02319999023666623
        energy: 5.425306473467591
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.02345702522199471
        energy: 6.571888544254211
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.020044497507211927
        energy: 7.7997184176125565
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.020202956228569012
        energy: 8.988873147691326
        budget: 10.594300799934794
      final:
        k_x0: 4.242640687119286
        k_x1: 1.0
        k_y: 25.0
        k_theta0: 4.756828460010884
        k_theta1: 2.0
      final_rmse: 0.019673634073384787
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.021176007682583146
        energy: 5.604577904303063
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.021743115639426405
        energy: 6.938187021764122
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.017591780557459996
        energy: 8.010338920279978
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.018183632414069596
        energy: 9.398737304811135
        budget: 10.594300799934794
      evaluations: 46
      stopped: min_step
      moves:
      - evaluation: 3
        gain: k_x0
        from: 1.5
        to: 3.0
        step: 2.0
        rmse: 0.02066853310574944
        excess: 0.0
      - evaluation: 9
        gain: k_theta0
        from: 8.0
        to: 4.0
        step: 2.0
        rmse: 0.01983290799072631
        excess: 0.0
      - evaluation: 20
        gain: k_x0
        from: 3.0
        to: 4.242640687119286
        step: 1.4142135623730951
        rmse: 0.019712885225536565
        excess: 0.0
      - evaluation: 37
        gain: k_theta0
        from: 4.0
        to: 4.756828460010884
        step: 1.189207115002721
        rmse: 0.019673634073384787
        excess: 0.0
    lqr:
      law: lqr
      tuned:
      - q_x
      - q_y
      - q_theta
      - r_omega
      start:
        q_x: 20.0
        q_y: 50.0
        q_theta: 0.5
        r_v: 1.0
        r_omega: 1.0
        v_floor: 0.05
      start_rmse: 0.022386870931758923
      start_excess: 0.0
      start_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.023145706390158415
        energy: 5.4510821555108375
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.02372833104943914
        energy: 6.5999982710482765
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.02104690624854638
        energy: 7.577621602072586
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.021626540038891758
        energy: 8.759344567966876
        budget: 10.594300799934794
      final:
        q_x: 23.78414230005442
        q_y: 84.08964152537145
        q_theta: 0.125
        r_v: 1.0
        r_omega: 1.0
        v_floor: 0.05
      final_rmse: 0.020572980254924208
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.02118252229517715
        energy: 5.652052255868331
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.021883187399116308
        energy: 7.39269154776823
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.019237349084419552
        energy: 7.735150077799613
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.019988862240983826
        energy: 9.52809839230658
        budget: 10.594300799934794
      evaluations: 48
      stopped: min_step
      moves:
      - evaluation: 7
        gain: q_theta
        from: 0.5
        to: 0.25
        step: 2.0
        rmse: 0.022298458126980072
        excess: 0.0
      - evaluation: 14
        gain: q_theta
        from: 0.25
        to: 0.125
        step: 2.0
        rmse: 0.022254960807593434
        excess: 0.0
      - evaluation: 25
        gain: q_y
        from: 50.0
        to: 70.71067811865476
        step: 1.4142135623730951
        rmse: 0.021121806515424828
        excess: 0.0
      - evaluation: 36
        gain: q_y
        from: 70.71067811865476
        to: 84.08964152537145
        step: 1.189207115002721
        rmse: 0.020596276837301034
        excess: 0.0
      - evaluation: 42
        gain: q_x
        from: 20.0
        to: 23.78414230005442
        step: 1.189207115002721
        rmse: 0.020572980254924208
        excess: 0.0
    sliding_mode:
      law: sliding_mode
      tuned:
      - k_0
      - q_1
      - p_1
      - q_2
      - p_2
      start:
        k_0: 3.0
        q_1: 1.5
        p_1: 0.05
        phi_1: 0.05
        q_2: 1.5
        p_2: 0.2
        phi_2: 0.1
      start_rmse: 0.0246614406383102
      start_excess: 0.0
      start_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.025576305985475688
        energy: 5.282866768696817
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.02601516608915455
        energy: 7.251500439044474
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.02330600478826634
        energy: 7.471022453648766
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.023748285690344217
        energy: 9.473165763450098
        budget: 10.594300799934794
      final:
        k_0: 3.0
        q_1: 1.5
        p_1: 0.05
        phi_1: 0.05
        q_2: 1.5
        p_2: 0.2
        phi_2: 0.1
      final_rmse: 0.0246614406383102
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.025576305985475688
        energy: 5.282866768696817
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.02601516608915455
        energy: 7.251500439044474
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.02330600478826634
        energy: 7.471022453648766
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.023748285690344217
        energy: 9.473165763450098
        budget: 10.594300799934794
      evaluations: 31
      stopped: min_step
      moves: []
    pid:
      law: pid
      tuned:
      - k_px
      - k_ix
      - k_py
      - k_iy
      - k_ptheta
      - k_dtheta
      start:
        k_px: 1.5
        k_ix: 0.3
        k_dx: 0.0
        k_py: 6.0
        k_iy: 0.5
        k_ptheta: 2.5
        k_dtheta: 0.05
        i_max: 0.5
        tau_d: 0.1
      start_rmse: 0.024942262855255262
      start_excess: 0.0
      start_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.02605817303089363
        energy: 5.308420500186531
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.026238157447850033
        energy: 6.0735070621360725
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.023651731757660326
        energy: 7.472547826693578
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.02382098918461706
        energy: 8.258210175177757
        budget: 10.594300799934794
      final:
        k_px: 4.242640687119286
        k_ix: 0.15
        k_dx: 0.0
        k_py: 8.485281374238571
        k_iy: 0.03125
        k_ptheta: 1.7677669529663689
        k_dtheta: 0.00625
        i_max: 0.5
        tau_d: 0.1
      final_rmse: 0.020215505281688848
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.020667522912437206
        energy: 5.657535195462753
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.021243152683999754
        energy: 7.172809639318546
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.019220219984601782
        energy: 7.840219050736028
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.019731125545716655
        energy: 9.40153436947545
        budget: 10.594300799934794
      evaluations: 93
      stopped: min_step
      moves:
      - evaluation: 3
        gain: k_px
        from: 1.5
        to: 3.0
        step: 2.0
        rmse: 0.024215315321160856
        excess: 0.0
      - evaluation: 9
        gain: k_iy
        from: 0.5
        to: 0.25
        step: 2.0
        rmse: 0.024035601507067857
        excess: 0.0
      - evaluation: 11
        gain: k_ptheta
        from: 2.5
        to: 1.25
        step: 2.0
        rmse: 0.023454347848386042
        excess: 0.0
      - evaluation: 13
        gain: k_dtheta
        from: 0.05
        to: 0.025
        step: 2.0
        rmse: 0.02328449001412259
        excess: 0.0
      - evaluation: 17
        gain: k_ix
        from: 0.3
        to: 0.15
        step: 2.0
        rmse: 0.02325334673753714
        excess: 0.0
      - evaluation: 21
        gain: k_iy
        from: 0.25
        to: 0.125
        step: 2.0
        rmse: 0.023084898452293886
        excess: 0.0
      - evaluation: 25
        gain: k_dtheta
        from: 0.025
        to: 0.0125
        step: 2.0
        rmse: 0.02300290464273435
        excess: 0.0
      - evaluation: 33
        gain: k_iy
        from: 0.125
        to: 0.0625
        step: 2.0
        rmse: 0.022923801384072878
        excess: 0.0
      - evaluation: 37
        gain: k_dtheta
        from: 0.0125
        to: 0.00625
        step: 2.0
        rmse: 0.022883451034279655
        excess: 0.0
      - evaluation: 45
        gain: k_iy
        from: 0.0625
        to: 0.03125
        step: 2.0
        rmse: 0.022849065658312618
        excess: 0.0
      - evaluation: 62
        gain: k_py
        from: 6.0
        to: 8.485281374238571
        step: 1.4142135623730951
        rmse: 0.020705445568557822
        excess: 0.0
      - evaluation: 66
        gain: k_ptheta
        from: 1.25
        to: 1.7677669529663689
        step: 1.4142135623730951
        rmse: 0.020324508286910462
        excess: 0.0
      - evaluation: 70
        gain: k_px
        from: 3.0
        to: 4.242640687119286
        step: 1.4142135623730951
        rmse: 0.020215505281688848
        excess: 0.0
    mpc_grid:
      law: mpc_grid
      tuned:
      - v_span
      - omega_span
      - w_theta
      - w_v
      - w_omega
      start:
        n_v: 11
        n_omega: 21
        v_span: 0.4
        omega_span: 2.0
        grid_power: 2.0
        horizon: 10
        w_pos: 1.0
        w_theta: 0.02
        w_v: 0.002
        w_omega: 0.002
      start_rmse: 0.026276942342277104
      start_excess: 0.0
      start_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.029207049711430698
        energy: 5.450632837534801
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.03055263928249604
        energy: 7.193755761755559
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.022210144260581294
        energy: 7.7552786242863325
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.02313793611460038
        energy: 9.471894173625502
        budget: 10.594300799934794
      final:
        n_v: 11
        n_omega: 21
        v_span: 0.47568284600108846
        omega_span: 2.8284271247461903
        grid_power: 2.0
        horizon: 10
        w_pos: 1.0
        w_theta: 0.01681792830507429
        w_v: 0.002
        w_omega: 0.002
      final_rmse: 0.02396379630000455
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.026581509499786618
        energy: 5.57883346657452
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.02784091199475226
        energy: 7.381818671149343
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.020164443761765974
        energy: 7.900619191990376
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.021268319943713362
        energy: 9.634356828053068
        budget: 10.594300799934794
      evaluations: 39
      stopped: min_step
      moves:
      - evaluation: 15
        gain: omega_span
        from: 2.0
        to: 2.8284271247461903
        step: 1.4142135623730951
        rmse: 0.026146610166429246
        excess: 0.0
      - evaluation: 26
        gain: v_span
        from: 0.4
        to: 0.47568284600108846
        step: 1.189207115002721
        rmse: 0.02611012793755811
        excess: 0.0
      - evaluation: 30
        gain: w_theta
        from: 0.02
        to: 0.01681792830507429
        step: 1.189207115002721
        rmse: 0.02396379630000455
        excess: 0.0
    pure_pursuit_classic:
      law: pure_pursuit
      tuned:
      - lookahead
      start:
        initial_search: clock
        lookahead: 0.3
      start_rmse: 0.08328860059463147
      start_excess: 0.0
      start_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.09991065030995776
        energy: 5.280539473376911
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.09970128897123252
        energy: 6.217533728329231
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.06605821120877746
        energy: 7.4460823529811435
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.0674842518885582
        energy: 8.471529157496787
        budget: 10.594300799934794
      final:
        initial_search: clock
        lookahead: 0.4242640687119285
      final_rmse: 0.06858036653015845
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.0851218565755518
        energy: 5.083197769240314
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.08487842704459508
        energy: 5.356142860504831
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.052598059632133314
        energy: 7.172464759418197
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.051723122868353615
        energy: 7.5242596978275245
        budget: 10.594300799934794
      evaluations: 8
      stopped: min_step
      moves:
      - evaluation: 5
        gain: lookahead
        from: 0.3
        to: 0.4242640687119285
        step: 1.4142135623730951
        rmse: 0.06858036653015845
        excess: 0.0
    adaptive_pure_pursuit_classic:
      law: adaptive_pure_pursuit
      tuned:
      - lookahead_0
      - k_v
      - lookahead_max
      start:
        initial_search: clock
        lookahead_0: 0.15
        k_v: 0.5
        lookahead_min: 0.15
        lookahead_max: 1.0
      start_rmse: 0.0837652122438265
      start_excess: 0.0
      start_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.09899140983239067
        energy: 5.263289800766428
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.09876927433217544
        energy: 6.12469824731841
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.06807895074193712
        energy: 7.2951601103225485
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.0692212140688028
        energy: 8.169958040340799
        budget: 10.594300799934794
      final:
        initial_search: clock
        lookahead_0: 0.3
        k_v: 0.5
        lookahead_min: 0.15
        lookahead_max: 0.5
      final_rmse: 0.06829126776376544
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.08158908782080386
        energy: 5.054410399983401
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.08136284903908297
        energy: 5.2650764454961525
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.0558002206708261
        energy: 7.093423481970862
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.05441291352434885
        energy: 7.3415674723401505
        budget: 10.594300799934794
      evaluations: 24
      stopped: min_step
      moves:
      - evaluation: 3
        gain: lookahead_0
        from: 0.15
        to: 0.3
        step: 2.0
        rmse: 0.06844674649547441
        excess: 0.0
      - evaluation: 7
        gain: lookahead_max
        from: 1.0
        to: 0.5
        step: 2.0
        rmse: 0.06829126776376544
        excess: 0.0
    stanley_classic:
      law: stanley
      tuned:
      - k_e
      - k_soft
      - k_delta
      start:
        initial_search: clock
        k_e: 1.0
        k_soft: 0.1
        k_delta: 3.0
        k_ff: 1.0
      start_rmse: 0.08712678757682121
      start_excess: 0.0
      start_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.08880058990039384
        energy: 5.3174466516315855
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.08797846361807635
        energy: 6.350391855582911
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.08714823881298293
        energy: 7.305721548258832
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.08457985797583177
        energy: 8.696532624667142
        budget: 10.594300799934794
      final:
        initial_search: clock
        k_e: 1.0
        k_soft: 0.11892071150027211
        k_delta: 0.75
        k_ff: 1.0
      final_rmse: 0.08115435306100983
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.07917560120529522
        energy: 4.992933740451782
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.07824864817357301
        energy: 5.050509021642383
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.08432854773661977
        energy: 7.062845331473342
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.08286461512855131
        energy: 7.14583259190264
        budget: 10.594300799934794
      evaluations: 35
      stopped: min_step
      moves:
      - evaluation: 5
        gain: k_soft
        from: 0.1
        to: 0.2
        step: 2.0
        rmse: 0.08518247503443192
        excess: 0.0
      - evaluation: 7
        gain: k_delta
        from: 3.0
        to: 1.5
        step: 2.0
        rmse: 0.08309277971194305
        excess: 0.0
      - evaluation: 12
        gain: k_delta
        from: 1.5
        to: 0.75
        step: 2.0
        rmse: 0.08213430607614242
        excess: 0.0
      - evaluation: 16
        gain: k_soft
        from: 0.2
        to: 0.1
        step: 2.0
        rmse: 0.08127856153674667
        excess: 0.0
      - evaluation: 30
        gain: k_soft
        from: 0.1
        to: 0.11892071150027211
        step: 1.189207115002721
        rmse: 0.08115435306100983
        excess: 0.0
