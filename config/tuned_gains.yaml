# Frozen default gains of every law, written by `pkblc-study tune` (tuning.yaml).
# Do not edit by hand: rerun the tuning. The log is docs/tuning_log.md.
gains:
  pkblc:
    k_x0: 5.792410289964888
    k_x1: 2.89914643718792
    k_y: 25.580199972045648
    k_theta0: 4.841334332331899
    k_theta1: 1.6820188242449008
  lqr:
    q_x: 30.171319063248706
    q_y: 33.4042843338304
    q_theta: 0.686414941108622
    r_v: 1.0
    r_omega: 0.41032517613845265
    v_floor: 0.05
  sliding_mode:
    k_0: 4.142795305300394
    q_1: 3.160312270993042
    p_1: 0.04559390358518164
    phi_1: 0.05
    q_2: 1.754479584594346
    p_2: 0.07312680239913776
    phi_2: 0.1
  pid:
    k_px: 3.1196771850537477
    k_ix: 0.2565371154673223
    k_dx: 0.0
    k_py: 8.92955805827776
    k_iy: 0.15852518316609074
    k_ptheta: 2.0284534746036074
    k_dtheta: 0.07054967543584546
    i_max: 0.5
    tau_d: 0.1
  pure_pursuit:
    initial_search: clock
    k_s: 5.889608393850865
    k_i: 0.10581345055025151
    i_max: 0.5
    lookahead: 0.30311908216624334
  adaptive_pure_pursuit:
    initial_search: clock
    k_s: 2.7020156450456114
    k_i: 0.10807347093705465
    i_max: 0.5
    lookahead_0: 0.12030164881602493
    k_v: 0.46912797507846354
    lookahead_min: 0.15
    lookahead_max: 1.6095032589462168
  stanley:
    initial_search: clock
    k_e: 1.854683417747981
    k_soft: 0.0942735579744754
    k_delta: 2.2141979303907084
    k_ff: 1.0
    k_s: 2.241122844619301
    k_i: 0.21913011222819523
    i_max: 0.5
  mpc_grid:
    n_v: 11
    n_omega: 21
    v_span: 0.42416648653080913
    omega_span: 2.2445188432592302
    grid_power: 2.0
    horizon: 10
    w_pos: 1.0
    w_theta: 0.006055704919169596
    w_v: 0.004334930858049988
    w_omega: 0.0031672296557783953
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
    k_x0: 3.26522752539274
    k_x1: 0.19078948759887085
    k_y: 29.00693659529346
    k_theta0: 6.407702444392145
    k_theta1: 1.7673199876951502
    k_iv: 0.9039597073055672
    k_iw: 0.1382289397457113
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
    scenarios: ideal,noise,noise_slip
    trials: 4
    seed: 1
  search:
    budget_factor: 1.5
    evaluations: 97
    popsize: 8
    sigma0: 0.5
    seed: 1
  reference_energy:
    circle: 4.934802180544679
    figure_eight: 7.062867199956529
  objective: min mean RMSE over the training runs s.t. mean E_u <= budget_factor x E_ref for every training
    (trajectory, scenario), E_ref the energy of the command that executes the reference on those runs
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
      start_rmse: 0.02911719832710033
      start_excess: 0.0
      start_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.02319999023666623
        energy: 5.425306473467591
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise
        rmse: 0.02345702522199471
        energy: 6.571888544254211
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.04630894531369962
        energy: 8.581696138853744
        budget: 10.47409535597786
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
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.041489775454460476
        energy: 11.179481920170272
        budget: 14.090728735651862
      final:
        k_x0: 5.792410289964888
        k_x1: 2.89914643718792
        k_y: 25.580199972045648
        k_theta0: 4.841334332331899
        k_theta1: 1.6820188242449008
      final_rmse: 0.020897539851414414
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.021074838313630814
        energy: 5.653107524639291
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise
        rmse: 0.0218156591126833
        energy: 7.313165648808573
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.025349510459847676
        energy: 9.39851887046203
        budget: 10.47409535597786
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.017385123443810487
        energy: 8.074733511636834
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.018213769427345514
        energy: 9.790350094095007
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.02154633835116868
        energy: 12.152266605349954
        budget: 14.090728735651862
      evaluations: 97
      generations:
      - generation: 1
        evaluations: 9
        best_rmse: 0.02413843053125338
        best_excess: 0.0
        so_far_rmse: 0.02413843053125338
        so_far_excess: 0.0
      - generation: 2
        evaluations: 17
        best_rmse: 0.02235535649183444
        best_excess: 0.0
        so_far_rmse: 0.02235535649183444
        so_far_excess: 0.0
      - generation: 3
        evaluations: 25
        best_rmse: 0.02126040784610549
        best_excess: 0.0
        so_far_rmse: 0.02126040784610549
        so_far_excess: 0.0
      - generation: 4
        evaluations: 33
        best_rmse: 0.021288203125066952
        best_excess: 0.0
        so_far_rmse: 0.02126040784610549
        so_far_excess: 0.0
      - generation: 5
        evaluations: 41
        best_rmse: 0.02433423207176456
        best_excess: 0.0
        so_far_rmse: 0.02126040784610549
        so_far_excess: 0.0
      - generation: 6
        evaluations: 49
        best_rmse: 0.02377931333045169
        best_excess: 0.0
        so_far_rmse: 0.02126040784610549
        so_far_excess: 0.0
      - generation: 7
        evaluations: 57
        best_rmse: 0.02171020886366116
        best_excess: 0.0
        so_far_rmse: 0.02126040784610549
        so_far_excess: 0.0
      - generation: 8
        evaluations: 65
        best_rmse: 0.021171406290015644
        best_excess: 0.0
        so_far_rmse: 0.021171406290015644
        so_far_excess: 0.0
      - generation: 9
        evaluations: 73
        best_rmse: 0.02190156601966664
        best_excess: 0.0
        so_far_rmse: 0.021171406290015644
        so_far_excess: 0.0
      - generation: 10
        evaluations: 81
        best_rmse: 0.022216834419165638
        best_excess: 0.0
        so_far_rmse: 0.021171406290015644
        so_far_excess: 0.0
      - generation: 11
        evaluations: 89
        best_rmse: 0.0219627827135942
        best_excess: 0.0
        so_far_rmse: 0.021171406290015644
        so_far_excess: 0.0
      - generation: 12
        evaluations: 97
        best_rmse: 0.020897539851414414
        best_excess: 0.0
        so_far_rmse: 0.020897539851414414
        so_far_excess: 0.0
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
      start_rmse: 0.02418653725601257
      start_excess: 0.0
      start_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.023145706390158415
        energy: 5.4510821555108375
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise
        rmse: 0.02372833104943914
        energy: 6.5999982710482765
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.028940945510358973
        energy: 8.64828731604949
        budget: 10.47409535597786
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
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.02663079429868076
        energy: 11.04048722451753
        budget: 14.090728735651862
      final:
        q_x: 30.171319063248706
        q_y: 33.4042843338304
        q_theta: 0.686414941108622
        r_v: 1.0
        r_omega: 0.41032517613845265
        v_floor: 0.05
      final_rmse: 0.022105651652498958
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.02129059950431746
        energy: 5.574233314696869
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise
        rmse: 0.021989842115506274
        energy: 7.37735485010719
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.025915849650491846
        energy: 9.445578011711536
        budget: 10.47409535597786
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.019572552768642892
        energy: 7.708323688433433
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.020212428446477686
        energy: 9.523035392274167
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.02365263742955756
        energy: 11.827732457002078
        budget: 14.090728735651862
      evaluations: 97
      generations:
      - generation: 1
        evaluations: 9
        best_rmse: 0.022624163715201262
        best_excess: 0.0
        so_far_rmse: 0.022624163715201262
        so_far_excess: 0.0
      - generation: 2
        evaluations: 17
        best_rmse: 0.022465104801590762
        best_excess: 0.0
        so_far_rmse: 0.022465104801590762
        so_far_excess: 0.0
      - generation: 3
        evaluations: 25
        best_rmse: 0.0222732671125899
        best_excess: 0.0
        so_far_rmse: 0.0222732671125899
        so_far_excess: 0.0
      - generation: 4
        evaluations: 33
        best_rmse: 0.022105651652498958
        best_excess: 0.0
        so_far_rmse: 0.022105651652498958
        so_far_excess: 0.0
      - generation: 5
        evaluations: 41
        best_rmse: 0.022146121122137097
        best_excess: 0.0
        so_far_rmse: 0.022105651652498958
        so_far_excess: 0.0
      - generation: 6
        evaluations: 49
        best_rmse: 0.022516628474745542
        best_excess: 0.0
        so_far_rmse: 0.022105651652498958
        so_far_excess: 0.0
      - generation: 7
        evaluations: 57
        best_rmse: 0.022288951445379766
        best_excess: 0.0
        so_far_rmse: 0.022105651652498958
        so_far_excess: 0.0
      - generation: 8
        evaluations: 65
        best_rmse: 0.02267306823154815
        best_excess: 0.0
        so_far_rmse: 0.022105651652498958
        so_far_excess: 0.0
      - generation: 9
        evaluations: 73
        best_rmse: 0.022270319911110403
        best_excess: 0.0
        so_far_rmse: 0.022105651652498958
        so_far_excess: 0.0
      - generation: 10
        evaluations: 81
        best_rmse: 0.0221452737954658
        best_excess: 0.0
        so_far_rmse: 0.022105651652498958
        so_far_excess: 0.0
      - generation: 11
        evaluations: 89
        best_rmse: 0.022273462028089247
        best_excess: 0.0
        so_far_rmse: 0.022105651652498958
        so_far_excess: 0.0
      - generation: 12
        evaluations: 97
        best_rmse: 0.0223868847387089
        best_excess: 0.0
        so_far_rmse: 0.022105651652498958
        so_far_excess: 0.0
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
      start_rmse: 0.028028737720492636
      start_excess: 0.0
      start_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.025576305985475688
        energy: 5.282866768696817
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise
        rmse: 0.02601516608915455
        energy: 7.251500439044474
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.03691509631093675
        energy: 9.237698777756997
        budget: 10.47409535597786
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
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.03261156745877827
        energy: 11.659116917994911
        budget: 14.090728735651862
      final:
        k_0: 4.142795305300394
        q_1: 3.160312270993042
        p_1: 0.04559390358518164
        phi_1: 0.05
        q_2: 1.754479584594346
        p_2: 0.07312680239913776
        phi_2: 0.1
      final_rmse: 0.02459615564304572
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.0237028577477545
        energy: 5.402028171925465
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise
        rmse: 0.024264472500683847
        energy: 7.36487568831122
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.029260392051685114
        energy: 9.38970360827733
        budget: 10.47409535597786
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.021800850569271533
        energy: 7.577035030117413
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.02234097311835188
        energy: 9.58254101487041
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.026207387870527413
        energy: 11.83926012825684
        budget: 14.090728735651862
      evaluations: 97
      generations:
      - generation: 1
        evaluations: 9
        best_rmse: 0.02886247003154591
        best_excess: 0.0
        so_far_rmse: 0.028028737720492636
        so_far_excess: 0.0
      - generation: 2
        evaluations: 17
        best_rmse: 0.030787647188115653
        best_excess: 0.0
        so_far_rmse: 0.028028737720492636
        so_far_excess: 0.0
      - generation: 3
        evaluations: 25
        best_rmse: 0.03242953442878212
        best_excess: 0.0
        so_far_rmse: 0.028028737720492636
        so_far_excess: 0.0
      - generation: 4
        evaluations: 33
        best_rmse: 0.03081342920853038
        best_excess: 0.0
        so_far_rmse: 0.028028737720492636
        so_far_excess: 0.0
      - generation: 5
        evaluations: 41
        best_rmse: 0.029468364439955482
        best_excess: 0.0
        so_far_rmse: 0.028028737720492636
        so_far_excess: 0.0
      - generation: 6
        evaluations: 49
        best_rmse: 0.028967098640650477
        best_excess: 0.0
        so_far_rmse: 0.028028737720492636
        so_far_excess: 0.0
      - generation: 7
        evaluations: 57
        best_rmse: 0.027499420393569157
        best_excess: 0.0
        so_far_rmse: 0.027499420393569157
        so_far_excess: 0.0
      - generation: 8
        evaluations: 65
        best_rmse: 0.026851136297423642
        best_excess: 0.0
        so_far_rmse: 0.026851136297423642
        so_far_excess: 0.0
      - generation: 9
        evaluations: 73
        best_rmse: 0.02459615564304572
        best_excess: 0.0
        so_far_rmse: 0.02459615564304572
        so_far_excess: 0.0
      - generation: 10
        evaluations: 81
        best_rmse: 0.02819979604347142
        best_excess: 0.0
        so_far_rmse: 0.02459615564304572
        so_far_excess: 0.0
      - generation: 11
        evaluations: 89
        best_rmse: 0.02525844438471654
        best_excess: 0.0
        so_far_rmse: 0.02459615564304572
        so_far_excess: 0.0
      - generation: 12
        evaluations: 97
        best_rmse: 0.02518511633982636
        best_excess: 0.0
        so_far_rmse: 0.02459615564304572
        so_far_excess: 0.0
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
      start_rmse: 0.026381142640082306
      start_excess: 0.0
      start_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.02605817303089363
        energy: 5.308420500186531
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise
        rmse: 0.026238157447850033
        energy: 6.0735070621360725
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.029632721054888893
        energy: 8.122920936034216
        budget: 10.47409535597786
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
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.02888508336458391
        energy: 10.609983339248071
        budget: 14.090728735651862
      final:
        k_px: 3.1196771850537477
        k_ix: 0.2565371154673223
        k_dx: 0.0
        k_py: 8.92955805827776
        k_iy: 0.15852518316609074
        k_ptheta: 2.0284534746036074
        k_dtheta: 0.07054967543584546
        i_max: 0.5
        tau_d: 0.1
      final_rmse: 0.021263369688632586
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.0209203653956405
        energy: 5.610790055777132
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise
        rmse: 0.02135056142210113
        energy: 7.180708288807384
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.023735246638479524
        energy: 9.2691448107058
        budget: 10.47409535597786
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.019404070601112055
        energy: 7.789301337215726
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.019778309151370195
        energy: 9.400739730350338
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.02239166492309212
        energy: 11.755543581892514
        budget: 14.090728735651862
      evaluations: 97
      generations:
      - generation: 1
        evaluations: 9
        best_rmse: 0.025599678379381225
        best_excess: 0.0
        so_far_rmse: 0.025599678379381225
        so_far_excess: 0.0
      - generation: 2
        evaluations: 17
        best_rmse: 0.025726589698424257
        best_excess: 0.0
        so_far_rmse: 0.025599678379381225
        so_far_excess: 0.0
      - generation: 3
        evaluations: 25
        best_rmse: 0.02253066891146059
        best_excess: 0.0
        so_far_rmse: 0.02253066891146059
        so_far_excess: 0.0
      - generation: 4
        evaluations: 33
        best_rmse: 0.021263369688632586
        best_excess: 0.0
        so_far_rmse: 0.021263369688632586
        so_far_excess: 0.0
      - generation: 5
        evaluations: 41
        best_rmse: 0.021512672333672423
        best_excess: 0.0
        so_far_rmse: 0.021263369688632586
        so_far_excess: 0.0
      - generation: 6
        evaluations: 49
        best_rmse: 0.022064065410009104
        best_excess: 0.0
        so_far_rmse: 0.021263369688632586
        so_far_excess: 0.0
      - generation: 7
        evaluations: 57
        best_rmse: 0.022099447067817978
        best_excess: 0.0
        so_far_rmse: 0.021263369688632586
        so_far_excess: 0.0
      - generation: 8
        evaluations: 65
        best_rmse: 0.021698286231436114
        best_excess: 0.0
        so_far_rmse: 0.021263369688632586
        so_far_excess: 0.0
      - generation: 9
        evaluations: 73
        best_rmse: 0.023346703645894765
        best_excess: 0.0
        so_far_rmse: 0.021263369688632586
        so_far_excess: 0.0
      - generation: 10
        evaluations: 81
        best_rmse: 0.02326037523816407
        best_excess: 0.0
        so_far_rmse: 0.021263369688632586
        so_far_excess: 0.0
      - generation: 11
        evaluations: 89
        best_rmse: 0.022698177978544964
        best_excess: 0.0
        so_far_rmse: 0.021263369688632586
        so_far_excess: 0.0
      - generation: 12
        evaluations: 97
        best_rmse: 0.022273735775597464
        best_excess: 0.0
        so_far_rmse: 0.021263369688632586
        so_far_excess: 0.0
    pure_pursuit:
      law: pure_pursuit
      tuned:
      - k_s
      - k_i
      - lookahead
      start:
        initial_search: clock
        k_s: 1.0
        k_i: 0.1
        i_max: 0.5
        lookahead: 0.3
      start_rmse: 0.030101528507527352
      start_excess: 0.0
      start_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.025685657918441112
        energy: 5.403240104222487
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise
        rmse: 0.025884447838797946
        energy: 6.429471989715733
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.04209574568217498
        energy: 8.884290301589788
        budget: 10.47409535597786
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.02478839445239229
        energy: 7.5530222780387835
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.024901488959454904
        energy: 8.704609188845337
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.03725343619390289
        energy: 11.318441295871473
        budget: 14.090728735651862
      final:
        initial_search: clock
        k_s: 5.889608393850865
        k_i: 0.10581345055025151
        i_max: 0.5
        lookahead: 0.30311908216624334
      final_rmse: 0.022464501452449607
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.022261338307192322
        energy: 5.509567017211102
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise
        rmse: 0.02296756036895641
        energy: 7.259729335203201
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.025132337472769394
        energy: 9.758625609618063
        budget: 10.47409535597786
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.02039270300526222
        energy: 7.729450707920192
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.02117578738814769
        energy: 10.061554026645869
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.022857282172369618
        energy: 12.722940747926287
        budget: 14.090728735651862
      evaluations: 97
      generations:
      - generation: 1
        evaluations: 9
        best_rmse: 0.027418927160659048
        best_excess: 0.0
        so_far_rmse: 0.027418927160659048
        so_far_excess: 0.0
      - generation: 2
        evaluations: 17
        best_rmse: 0.02283357565789161
        best_excess: 0.0
        so_far_rmse: 0.02283357565789161
        so_far_excess: 0.0
      - generation: 3
        evaluations: 25
        best_rmse: 0.02335100675632183
        best_excess: 0.0
        so_far_rmse: 0.02283357565789161
        so_far_excess: 0.0
      - generation: 4
        evaluations: 33
        best_rmse: 0.022505668036601662
        best_excess: 0.0
        so_far_rmse: 0.022505668036601662
        so_far_excess: 0.0
      - generation: 5
        evaluations: 41
        best_rmse: 0.022464501452449607
        best_excess: 0.0
        so_far_rmse: 0.022464501452449607
        so_far_excess: 0.0
      - generation: 6
        evaluations: 49
        best_rmse: 0.024605838369155957
        best_excess: 0.0
        so_far_rmse: 0.022464501452449607
        so_far_excess: 0.0
      - generation: 7
        evaluations: 57
        best_rmse: 0.0231720228487028
        best_excess: 0.0
        so_far_rmse: 0.022464501452449607
        so_far_excess: 0.0
      - generation: 8
        evaluations: 65
        best_rmse: 0.02247087285794208
        best_excess: 0.0
        so_far_rmse: 0.022464501452449607
        so_far_excess: 0.0
      - generation: 9
        evaluations: 73
        best_rmse: 0.023513386167267062
        best_excess: 0.0
        so_far_rmse: 0.022464501452449607
        so_far_excess: 0.0
      - generation: 10
        evaluations: 81
        best_rmse: 0.023155940576065775
        best_excess: 0.0
        so_far_rmse: 0.022464501452449607
        so_far_excess: 0.0
      - generation: 11
        evaluations: 89
        best_rmse: 0.02249014276279503
        best_excess: 0.0
        so_far_rmse: 0.022464501452449607
        so_far_excess: 0.0
      - generation: 12
        evaluations: 97
        best_rmse: 0.022719654779893936
        best_excess: 0.0
        so_far_rmse: 0.022464501452449607
        so_far_excess: 0.0
    adaptive_pure_pursuit:
      law: adaptive_pure_pursuit
      tuned:
      - k_s
      - k_i
      - lookahead_0
      - k_v
      - lookahead_max
      start:
        initial_search: clock
        k_s: 1.0
        k_i: 0.1
        i_max: 0.5
        lookahead_0: 0.15
        k_v: 0.5
        lookahead_min: 0.15
        lookahead_max: 1.0
      start_rmse: 0.031225337044410176
      start_excess: 0.0
      start_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.02645353907961364
        energy: 5.318851906054284
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise
        rmse: 0.026658542328669002
        energy: 6.261062803658787
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.042688420329562285
        energy: 8.260364526336197
        budget: 10.47409535597786
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.026342038433807297
        energy: 7.36742756645537
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.02642987498185237
        energy: 8.284719532289271
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.038779607112956464
        energy: 10.459521293013417
        budget: 14.090728735651862
      final:
        initial_search: clock
        k_s: 2.7020156450456114
        k_i: 0.10807347093705465
        i_max: 0.5
        lookahead_0: 0.12030164881602493
        k_v: 0.46912797507846354
        lookahead_min: 0.15
        lookahead_max: 1.6095032589462168
      final_rmse: 0.025059113676676025
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.023668147305677605
        energy: 5.39060637264841
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise
        rmse: 0.02397737696206099
        energy: 7.233073419082723
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.029291492185731304
        energy: 9.17458278143971
        budget: 10.47409535597786
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.022665665397973826
        energy: 7.4687688826510135
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.02295447046007162
        energy: 9.316425826283261
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.0277975297485408
        energy: 11.439492207913013
        budget: 14.090728735651862
      evaluations: 97
      generations:
      - generation: 1
        evaluations: 9
        best_rmse: 0.02686286581693545
        best_excess: 0.0
        so_far_rmse: 0.02686286581693545
        so_far_excess: 0.0
      - generation: 2
        evaluations: 17
        best_rmse: 0.027307265270703134
        best_excess: 0.0
        so_far_rmse: 0.02686286581693545
        so_far_excess: 0.0
      - generation: 3
        evaluations: 25
        best_rmse: 0.028609382382671144
        best_excess: 0.0
        so_far_rmse: 0.02686286581693545
        so_far_excess: 0.0
      - generation: 4
        evaluations: 33
        best_rmse: 0.025059113676676025
        best_excess: 0.0
        so_far_rmse: 0.025059113676676025
        so_far_excess: 0.0
      - generation: 5
        evaluations: 41
        best_rmse: 0.026075339799222053
        best_excess: 0.0
        so_far_rmse: 0.025059113676676025
        so_far_excess: 0.0
      - generation: 6
        evaluations: 49
        best_rmse: 0.02638256337328183
        best_excess: 0.0
        so_far_rmse: 0.025059113676676025
        so_far_excess: 0.0
      - generation: 7
        evaluations: 57
        best_rmse: 0.027423114382774103
        best_excess: 0.0
        so_far_rmse: 0.025059113676676025
        so_far_excess: 0.0
      - generation: 8
        evaluations: 65
        best_rmse: 0.026624285873459913
        best_excess: 0.0
        so_far_rmse: 0.025059113676676025
        so_far_excess: 0.0
      - generation: 9
        evaluations: 73
        best_rmse: 0.026406574544264805
        best_excess: 0.0
        so_far_rmse: 0.025059113676676025
        so_far_excess: 0.0
      - generation: 10
        evaluations: 81
        best_rmse: 0.025244860219863052
        best_excess: 0.0
        so_far_rmse: 0.025059113676676025
        so_far_excess: 0.0
      - generation: 11
        evaluations: 89
        best_rmse: 0.02509577549651662
        best_excess: 0.0
        so_far_rmse: 0.025059113676676025
        so_far_excess: 0.0
      - generation: 12
        evaluations: 97
        best_rmse: 0.025292955937074688
        best_excess: 0.0
        so_far_rmse: 0.025059113676676025
        so_far_excess: 0.0
    stanley:
      law: stanley
      tuned:
      - k_s
      - k_i
      - k_e
      - k_soft
      - k_delta
      start:
        initial_search: clock
        k_e: 1.0
        k_soft: 0.1
        k_delta: 3.0
        k_ff: 1.0
        k_s: 1.0
        k_i: 0.1
        i_max: 0.5
      start_rmse: 0.031311254626839265
      start_excess: 0.0
      start_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.02655996584294052
        energy: 5.376811495216346
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise
        rmse: 0.02676644213429931
        energy: 6.408998922989842
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.04252944619467565
        energy: 8.219793813384156
        budget: 10.47409535597786
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.02657212529175727
        energy: 7.445425492666203
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.026694356710569994
        energy: 8.742570719929274
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.038745191586792856
        energy: 10.75649458031672
        budget: 14.090728735651862
      final:
        initial_search: clock
        k_e: 1.854683417747981
        k_soft: 0.0942735579744754
        k_delta: 2.2141979303907084
        k_ff: 1.0
        k_s: 2.241122844619301
        k_i: 0.21913011222819523
        i_max: 0.5
      final_rmse: 0.023960421310765794
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.022547319693301746
        energy: 5.54539242181148
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise
        rmse: 0.022869516853799243
        energy: 7.372307253828848
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.027019519927891686
        energy: 9.024119505460433
        budget: 10.47409535597786
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.022102086320006844
        energy: 7.58644021775685
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.022377702599836347
        energy: 9.770716652728082
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.026846382469758907
        energy: 11.575069827096836
        budget: 14.090728735651862
      evaluations: 97
      generations:
      - generation: 1
        evaluations: 9
        best_rmse: 0.03349336233663674
        best_excess: 0.0
        so_far_rmse: 0.031311254626839265
        so_far_excess: 0.0
      - generation: 2
        evaluations: 17
        best_rmse: 0.03193651805219462
        best_excess: 0.0
        so_far_rmse: 0.031311254626839265
        so_far_excess: 0.0
      - generation: 3
        evaluations: 25
        best_rmse: 0.0327027709560693
        best_excess: 0.0
        so_far_rmse: 0.031311254626839265
        so_far_excess: 0.0
      - generation: 4
        evaluations: 33
        best_rmse: 0.03036537401262501
        best_excess: 0.0
        so_far_rmse: 0.03036537401262501
        so_far_excess: 0.0
      - generation: 5
        evaluations: 41
        best_rmse: 0.026844450558839782
        best_excess: 0.0
        so_far_rmse: 0.026844450558839782
        so_far_excess: 0.0
      - generation: 6
        evaluations: 49
        best_rmse: 0.026633848623959566
        best_excess: 0.0
        so_far_rmse: 0.026633848623959566
        so_far_excess: 0.0
      - generation: 7
        evaluations: 57
        best_rmse: 0.02496761318966273
        best_excess: 0.0
        so_far_rmse: 0.02496761318966273
        so_far_excess: 0.0
      - generation: 8
        evaluations: 65
        best_rmse: 0.024113755721244367
        best_excess: 0.0
        so_far_rmse: 0.024113755721244367
        so_far_excess: 0.0
      - generation: 9
        evaluations: 73
        best_rmse: 0.024819299330474918
        best_excess: 0.0
        so_far_rmse: 0.024113755721244367
        so_far_excess: 0.0
      - generation: 10
        evaluations: 81
        best_rmse: 0.024549968839435027
        best_excess: 0.0
        so_far_rmse: 0.024113755721244367
        so_far_excess: 0.0
      - generation: 11
        evaluations: 89
        best_rmse: 0.024977977278965155
        best_excess: 0.0
        so_far_rmse: 0.024113755721244367
        so_far_excess: 0.0
      - generation: 12
        evaluations: 97
        best_rmse: 0.023960421310765794
        best_excess: 0.0
        so_far_rmse: 0.023960421310765794
        so_far_excess: 0.0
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
      start_rmse: 0.026535650314557097
      start_excess: 0.0
      start_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.029207049711430698
        energy: 5.450632837534801
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise
        rmse: 0.03055263928249604
        energy: 7.193755761755559
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.03029232170023626
        energy: 9.352297678045026
        budget: 10.47409535597786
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
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.023813810817997903
        energy: 11.900936804447134
        budget: 14.090728735651862
      final:
        n_v: 11
        n_omega: 21
        v_span: 0.42416648653080913
        omega_span: 2.2445188432592302
        grid_power: 2.0
        horizon: 10
        w_pos: 1.0
        w_theta: 0.006055704919169596
        w_v: 0.004334930858049988
        w_omega: 0.0031672296557783953
      final_rmse: 0.019625566588797827
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.01945259042670192
        energy: 5.8143261990883275
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise
        rmse: 0.020380590671609872
        energy: 7.374585072782179
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.022934107289603066
        energy: 9.749682190889018
        budget: 10.47409535597786
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.01675223946314249
        energy: 8.193309506148347
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.017793028130136144
        energy: 9.75237024160628
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.020440843551593472
        energy: 12.402856973263829
        budget: 14.090728735651862
      evaluations: 97
      generations:
      - generation: 1
        evaluations: 9
        best_rmse: 0.02283688161383311
        best_excess: 0.0
        so_far_rmse: 0.02283688161383311
        so_far_excess: 0.0
      - generation: 2
        evaluations: 17
        best_rmse: 0.023419689787063974
        best_excess: 0.0
        so_far_rmse: 0.02283688161383311
        so_far_excess: 0.0
      - generation: 3
        evaluations: 25
        best_rmse: 0.021382317951944053
        best_excess: 0.0
        so_far_rmse: 0.021382317951944053
        so_far_excess: 0.0
      - generation: 4
        evaluations: 33
        best_rmse: 0.021358337561590307
        best_excess: 0.0
        so_far_rmse: 0.021358337561590307
        so_far_excess: 0.0
      - generation: 5
        evaluations: 41
        best_rmse: 0.02248153857410209
        best_excess: 0.0
        so_far_rmse: 0.021358337561590307
        so_far_excess: 0.0
      - generation: 6
        evaluations: 49
        best_rmse: 0.02052990638580061
        best_excess: 0.0
        so_far_rmse: 0.02052990638580061
        so_far_excess: 0.0
      - generation: 7
        evaluations: 57
        best_rmse: 0.02132590053539551
        best_excess: 0.0
        so_far_rmse: 0.02052990638580061
        so_far_excess: 0.0
      - generation: 8
        evaluations: 65
        best_rmse: 0.020113293258435933
        best_excess: 0.0
        so_far_rmse: 0.020113293258435933
        so_far_excess: 0.0
      - generation: 9
        evaluations: 73
        best_rmse: 0.020451261249857227
        best_excess: 0.0
        so_far_rmse: 0.020113293258435933
        so_far_excess: 0.0
      - generation: 10
        evaluations: 81
        best_rmse: 0.020058884409056357
        best_excess: 0.0
        so_far_rmse: 0.020058884409056357
        so_far_excess: 0.0
      - generation: 11
        evaluations: 89
        best_rmse: 0.019625566588797827
        best_excess: 0.0
        so_far_rmse: 0.019625566588797827
        so_far_excess: 0.0
      - generation: 12
        evaluations: 97
        best_rmse: 0.019928799234939745
        best_excess: 0.0
        so_far_rmse: 0.019625566588797827
        so_far_excess: 0.0
    pure_pursuit_classic:
      law: pure_pursuit_classic
      hand_set: the gains of the v2 tuning (ideal and noise), kept so that these rows reproduce the v2
        study's numbers beside the paper's
      tuned: []
      start:
        initial_search: clock
        lookahead: 0.4242640687119285
      final:
        initial_search: clock
        lookahead: 0.4242640687119285
      evaluations: 0
    adaptive_pure_pursuit_classic:
      law: adaptive_pure_pursuit_classic
      hand_set: the gains of the v2 tuning (ideal and noise), kept so that these rows reproduce the v2
        study's numbers beside the paper's
      tuned: []
      start:
        initial_search: clock
        lookahead_0: 0.3
        k_v: 0.5
        lookahead_min: 0.15
        lookahead_max: 0.5
      final:
        initial_search: clock
        lookahead_0: 0.3
        k_v: 0.5
        lookahead_min: 0.15
        lookahead_max: 0.5
      evaluations: 0
    stanley_classic:
      law: stanley_classic
      hand_set: the gains of the v2 tuning (ideal and noise), kept so that these rows reproduce the v2
        study's numbers beside the paper's
      tuned: []
      start:
        initial_search: clock
        k_e: 1.0
        k_soft: 0.11892071150027211
        k_delta: 0.75
        k_ff: 1.0
      final:
        initial_search: clock
        k_e: 1.0
        k_soft: 0.11892071150027211
        k_delta: 0.75
        k_ff: 1.0
      evaluations: 0
    pkblc_i:
      law: pkblc_i
      tuned:
      - k_x0
      - k_x1
      - k_y
      - k_theta0
      - k_theta1
      - k_iv
      - k_iw
      start:
        k_x0: 1.5
        k_x1: 1.0
        k_y: 25.0
        k_theta0: 8.0
        k_theta1: 2.0
        k_iv: 0.3
        k_iw: 0.05
        u_v_max: 0.3
        u_w_max: 0.5
      start_rmse: 0.022917612547143622
      start_excess: 0.0
      start_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.02284153634862497
        energy: 5.458389140392371
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise
        rmse: 0.023082837695179156
        energy: 6.6028557400644425
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.02620490163693795
        energy: 8.659202490213978
        budget: 10.47409535597786
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.019943217437315162
        energy: 7.82811155264982
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.020114871096349532
        energy: 9.015760910686733
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.025318311068454977
        energy: 11.413807489676358
        budget: 14.090728735651862
      final:
        k_x0: 3.26522752539274
        k_x1: 0.19078948759887085
        k_y: 29.00693659529346
        k_theta0: 6.407702444392145
        k_theta1: 1.7673199876951502
        k_iv: 0.9039597073055672
        k_iw: 0.1382289397457113
        u_v_max: 0.3
        u_w_max: 0.5
      final_rmse: 0.019311802204784647
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.01992864178178309
        energy: 5.7854869891098035
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise
        rmse: 0.0204534389024822
        energy: 7.37658658673621
        budget: 7.402203270817017
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.02160151243277875
        energy: 9.503023686913384
        budget: 10.47409535597786
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.01705549892336869
        energy: 8.13597306269639
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.017564196545349582
        energy: 9.793646384306781
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.019267524642945573
        energy: 12.200715105201748
        budget: 14.090728735651862
      evaluations: 97
      generations:
      - generation: 1
        evaluations: 9
        best_rmse: 0.021390800359534046
        best_excess: 0.0
        so_far_rmse: 0.021390800359534046
        so_far_excess: 0.0
      - generation: 2
        evaluations: 17
        best_rmse: 0.02119971486663907
        best_excess: 0.0
        so_far_rmse: 0.02119971486663907
        so_far_excess: 0.0
      - generation: 3
        evaluations: 25
        best_rmse: 0.020909104553396816
        best_excess: 0.0
        so_far_rmse: 0.020909104553396816
        so_far_excess: 0.0
      - generation: 4
        evaluations: 33
        best_rmse: 0.01975439813213223
        best_excess: 0.0
        so_far_rmse: 0.01975439813213223
        so_far_excess: 0.0
      - generation: 5
        evaluations: 41
        best_rmse: 0.02008751188827126
        best_excess: 0.0
        so_far_rmse: 0.01975439813213223
        so_far_excess: 0.0
      - generation: 6
        evaluations: 49
        best_rmse: 0.020024123907185398
        best_excess: 0.0
        so_far_rmse: 0.01975439813213223
        so_far_excess: 0.0
      - generation: 7
        evaluations: 57
        best_rmse: 0.01955609430370525
        best_excess: 0.0
        so_far_rmse: 0.01955609430370525
        so_far_excess: 0.0
      - generation: 8
        evaluations: 65
        best_rmse: 0.02018187164185855
        best_excess: 0.0
        so_far_rmse: 0.01955609430370525
        so_far_excess: 0.0
      - generation: 9
        evaluations: 73
        best_rmse: 0.01983696833346164
        best_excess: 0.0
        so_far_rmse: 0.01955609430370525
        so_far_excess: 0.0
      - generation: 10
        evaluations: 81
        best_rmse: 0.01951185093183572
        best_excess: 0.0
        so_far_rmse: 0.01951185093183572
        so_far_excess: 0.0
      - generation: 11
        evaluations: 89
        best_rmse: 0.020271285009346215
        best_excess: 0.0
        so_far_rmse: 0.01951185093183572
        so_far_excess: 0.0
      - generation: 12
        evaluations: 97
        best_rmse: 0.019311802204784647
        best_excess: 0.0
        so_far_rmse: 0.019311802204784647
        so_far_excess: 0.0
    mppi:
      law: mppi
      hand_set: Nav2's default sampling and the documented critic weights (one evaluation costs minutes)
      tuned: []
      start:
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
      final:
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
      evaluations: 0
    nmpc:
      law: nmpc
      hand_set: the documented weights (one evaluation costs minutes)
      tuned: []
      start:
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
      final:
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
      evaluations: 0
