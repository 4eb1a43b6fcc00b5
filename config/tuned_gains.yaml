# Frozen default gains of every law, written by `pkblc-study tune` (tuning.yaml).
# Do not edit by hand: rerun the tuning. The log is docs/tuning_log.md.
gains:
  pkblc:
    k_x0: 4.661449386124997
    k_x1: 0.544901765208973
    k_y: 28.425942707760875
    k_theta0: 9.847892278368471
    k_theta1: 1.5591541488670255
  lqr:
    q_x: 21.739065694722626
    q_y: 41.24323463807556
    q_theta: 0.19375168831648076
    r_v: 1.0
    r_omega: 0.48997787125473335
    v_floor: 0.05
  sliding_mode:
    k_0: 2.218779028818247
    q_1: 3.0869304918800453
    p_1: 0.08242415984189837
    phi_1: 0.05
    q_2: 2.434547496088979
    p_2: 0.16095986309481025
    phi_2: 0.1
  pid:
    k_px: 2.4766668133797607
    k_ix: 0.12286837882715951
    k_dx: 0.0
    k_py: 9.544566799870015
    k_iy: 0.5474859582468407
    k_ptheta: 3.4518462363482967
    k_dtheta: 0.04202602547297839
    i_max: 0.5
    tau_d: 0.1
  pure_pursuit:
    initial_search: clock
    k_s: 3.032975556879362
    k_i: 0.051179058302327746
    i_max: 0.5
    lookahead: 0.2765694784131123
  adaptive_pure_pursuit:
    initial_search: clock
    k_s: 2.3475617720329223
    k_i: 0.3100363180489638
    i_max: 0.5
    lookahead_0: 0.18010479618964328
    k_v: 0.3451639991945566
    lookahead_min: 0.15
    lookahead_max: 1.5377615973002459
  stanley:
    initial_search: clock
    k_e: 1.0
    k_soft: 0.1
    k_delta: 3.0
    k_ff: 1.0
    k_s: 1.0
    k_i: 0.1
    i_max: 0.5
  mpc_grid:
    n_v: 11
    n_omega: 21
    v_span: 0.29972393264685404
    omega_span: 2.360818258650996
    grid_power: 2.0
    horizon: 10
    w_pos: 1.0
    w_theta: 0.008617358052979808
    w_v: 0.0014699690839763675
    w_omega: 0.0025585711269856697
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
    k_x0: 4.954842471468848
    k_x1: 0.8216149803900789
    k_y: 27.453242192757937
    k_theta0: 5.990433353213468
    k_theta1: 1.771456014574216
    k_iv: 0.1516704472986542
    k_iw: 0.01745610433117959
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
    budget_scenarios: ideal,noise
    evaluations: 31
    popsize: 6
    sigma0: 0.5
    seed: 1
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
      start_rmse: 0.02911719832710033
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
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.04630894531369962
        energy: 8.581696138853744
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
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.041489775454460476
        energy: 11.179481920170272
        budget: 10.594300799934794
      final:
        k_x0: 4.661449386124997
        k_x1: 0.544901765208973
        k_y: 28.425942707760875
        k_theta0: 9.847892278368471
        k_theta1: 1.5591541488670255
      final_rmse: 0.021792889623369657
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.02178140394079958
        energy: 5.516257689966622
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.022391884649019297
        energy: 7.340614527414932
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.026971116770489675
        energy: 9.397365761861522
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.01808721587210292
        energy: 7.9143886107954575
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.018672752993480098
        energy: 9.79663789130792
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.022852963514326377
        energy: 12.119757369235376
        budget: 10.594300799934794
      evaluations: 31
      generations:
      - generation: 1
        evaluations: 7
        best_rmse: 0.02413843053125338
        best_excess: 0.0
        so_far_rmse: 0.02413843053125338
        so_far_excess: 0.0
      - generation: 2
        evaluations: 13
        best_rmse: 0.02275611617622537
        best_excess: 0.0
        so_far_rmse: 0.02275611617622537
        so_far_excess: 0.0
      - generation: 3
        evaluations: 19
        best_rmse: 0.02191164718126683
        best_excess: 0.0
        so_far_rmse: 0.02191164718126683
        so_far_excess: 0.0
      - generation: 4
        evaluations: 25
        best_rmse: 0.021792889623369657
        best_excess: 0.0
        so_far_rmse: 0.021792889623369657
        so_far_excess: 0.0
      - generation: 5
        evaluations: 31
        best_rmse: 0.022070561458643865
        best_excess: 0.0
        so_far_rmse: 0.021792889623369657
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
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.02372833104943914
        energy: 6.5999982710482765
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.028940945510358973
        energy: 8.64828731604949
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
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.02663079429868076
        energy: 11.04048722451753
        budget: 10.594300799934794
      final:
        q_x: 21.739065694722626
        q_y: 41.24323463807556
        q_theta: 0.19375168831648076
        r_v: 1.0
        r_omega: 0.48997787125473335
        v_floor: 0.05
      final_rmse: 0.022095782221359096
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.02082178108606554
        energy: 5.61563492776491
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.021455655153915166
        energy: 7.324632705017958
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.026657051916154185
        energy: 9.396837556806666
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.019274554451959948
        energy: 7.728862089239205
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.01986680511378039
        energy: 9.44631086357253
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.024498845606279365
        energy: 11.746651377765218
        budget: 10.594300799934794
      evaluations: 31
      generations:
      - generation: 1
        evaluations: 7
        best_rmse: 0.022624163715201262
        best_excess: 0.0
        so_far_rmse: 0.022624163715201262
        so_far_excess: 0.0
      - generation: 2
        evaluations: 13
        best_rmse: 0.023578094948755526
        best_excess: 0.0
        so_far_rmse: 0.022624163715201262
        so_far_excess: 0.0
      - generation: 3
        evaluations: 19
        best_rmse: 0.022885417969572386
        best_excess: 0.0
        so_far_rmse: 0.022624163715201262
        so_far_excess: 0.0
      - generation: 4
        evaluations: 25
        best_rmse: 0.022710939288522396
        best_excess: 0.0
        so_far_rmse: 0.022624163715201262
        so_far_excess: 0.0
      - generation: 5
        evaluations: 31
        best_rmse: 0.022095782221359096
        best_excess: 0.0
        so_far_rmse: 0.022095782221359096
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
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.02601516608915455
        energy: 7.251500439044474
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.03691509631093675
        energy: 9.237698777756997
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
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.03261156745877827
        energy: 11.659116917994911
        budget: 10.594300799934794
      final:
        k_0: 2.218779028818247
        q_1: 3.0869304918800453
        p_1: 0.08242415984189837
        phi_1: 0.05
        q_2: 2.434547496088979
        p_2: 0.16095986309481025
        phi_2: 0.1
      final_rmse: 0.026530010158329755
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.026365387640752642
        energy: 5.312917457989
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.02692484676207203
        energy: 7.329942619055266
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.030619199931008444
        energy: 9.335179530495829
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.02378689732453769
        energy: 7.514422053656422
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.024359965513546217
        energy: 9.563499769841158
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.027123763778061496
        energy: 11.816085909910107
        budget: 10.594300799934794
      evaluations: 31
      generations:
      - generation: 1
        evaluations: 7
        best_rmse: 0.02886247003154591
        best_excess: 0.0
        so_far_rmse: 0.028028737720492636
        so_far_excess: 0.0
      - generation: 2
        evaluations: 13
        best_rmse: 0.027786037798600522
        best_excess: 0.0
        so_far_rmse: 0.027786037798600522
        so_far_excess: 0.0
      - generation: 3
        evaluations: 19
        best_rmse: 0.027083975745208173
        best_excess: 0.0
        so_far_rmse: 0.027083975745208173
        so_far_excess: 0.0
      - generation: 4
        evaluations: 25
        best_rmse: 0.026617335805834714
        best_excess: 0.0
        so_far_rmse: 0.026617335805834714
        so_far_excess: 0.0
      - generation: 5
        evaluations: 31
        best_rmse: 0.026530010158329755
        best_excess: 0.0
        so_far_rmse: 0.026530010158329755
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
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.026238157447850033
        energy: 6.0735070621360725
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.029632721054888893
        energy: 8.122920936034216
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
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.02888508336458391
        energy: 10.609983339248071
        budget: 10.594300799934794
      final:
        k_px: 2.4766668133797607
        k_ix: 0.12286837882715951
        k_dx: 0.0
        k_py: 9.544566799870015
        k_iy: 0.5474859582468407
        k_ptheta: 3.4518462363482967
        k_dtheta: 0.04202602547297839
        i_max: 0.5
        tau_d: 0.1
      final_rmse: 0.022813804336539317
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.02219564640233035
        energy: 5.531360482162995
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.022529782642071665
        energy: 7.372771930809122
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.027170509967914442
        energy: 9.444149466380857
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.020003012411678577
        energy: 7.699720868503687
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.02031063266188239
        energy: 9.587863114279667
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.024673241933358472
        energy: 11.898976778185322
        budget: 10.594300799934794
      evaluations: 31
      generations:
      - generation: 1
        evaluations: 7
        best_rmse: 0.025599678379381225
        best_excess: 0.0
        so_far_rmse: 0.025599678379381225
        so_far_excess: 0.0
      - generation: 2
        evaluations: 13
        best_rmse: 0.023413148386888637
        best_excess: 0.0
        so_far_rmse: 0.023413148386888637
        so_far_excess: 0.0
      - generation: 3
        evaluations: 19
        best_rmse: 0.023441184115781152
        best_excess: 0.0
        so_far_rmse: 0.023413148386888637
        so_far_excess: 0.0
      - generation: 4
        evaluations: 25
        best_rmse: 0.02352032337957917
        best_excess: 0.0
        so_far_rmse: 0.023413148386888637
        so_far_excess: 0.0
      - generation: 5
        evaluations: 31
        best_rmse: 0.022813804336539317
        best_excess: 0.0
        so_far_rmse: 0.022813804336539317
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
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.025884447838797946
        energy: 6.429471989715733
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.04209574568217498
        energy: 8.884290301589788
        budget: 7.402203270817019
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
        budget: 10.594300799934794
      final:
        initial_search: clock
        k_s: 3.032975556879362
        k_i: 0.051179058302327746
        i_max: 0.5
        lookahead: 0.2765694784131123
      final_rmse: 0.02362997127801322
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.02222983848510745
        energy: 5.547947602840264
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.02264463842399561
        energy: 7.100696522915464
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.02928329666257288
        energy: 9.750057099407798
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.02037914068060878
        energy: 7.771829643444905
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.020819885163409123
        energy: 9.569252853845335
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.026423028252385475
        energy: 12.364249109565257
        budget: 10.594300799934794
      evaluations: 31
      generations:
      - generation: 1
        evaluations: 7
        best_rmse: 0.027418927160659048
        best_excess: 0.0
        so_far_rmse: 0.027418927160659048
        so_far_excess: 0.0
      - generation: 2
        evaluations: 13
        best_rmse: 0.024288631383539688
        best_excess: 0.0
        so_far_rmse: 0.024288631383539688
        so_far_excess: 0.0
      - generation: 3
        evaluations: 19
        best_rmse: 0.02529430256808604
        best_excess: 0.0
        so_far_rmse: 0.024288631383539688
        so_far_excess: 0.0
      - generation: 4
        evaluations: 25
        best_rmse: 0.02362997127801322
        best_excess: 0.0
        so_far_rmse: 0.02362997127801322
        so_far_excess: 0.0
      - generation: 5
        evaluations: 31
        best_rmse: 0.023803750918817895
        best_excess: 0.0
        so_far_rmse: 0.02362997127801322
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
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.026658542328669002
        energy: 6.261062803658787
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.042688420329562285
        energy: 8.260364526336197
        budget: 7.402203270817019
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
        budget: 10.594300799934794
      final:
        initial_search: clock
        k_s: 2.3475617720329223
        k_i: 0.3100363180489638
        i_max: 0.5
        lookahead_0: 0.18010479618964328
        k_v: 0.3451639991945566
        lookahead_min: 0.15
        lookahead_max: 1.5377615973002459
      final_rmse: 0.02493695897495399
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.024123972974597157
        energy: 5.365100972901203
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.024424211544234516
        energy: 6.6724722001672125
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.027608440460172294
        energy: 8.813023561152246
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.023026374539088262
        energy: 7.448746086735163
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.023274709905367057
        energy: 8.751469098617216
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.02716404442626466
        energy: 11.043207583024218
        budget: 10.594300799934794
      evaluations: 31
      generations:
      - generation: 1
        evaluations: 7
        best_rmse: 0.02686286581693545
        best_excess: 0.0
        so_far_rmse: 0.02686286581693545
        so_far_excess: 0.0
      - generation: 2
        evaluations: 13
        best_rmse: 0.02793342090035672
        best_excess: 0.0
        so_far_rmse: 0.02686286581693545
        so_far_excess: 0.0
      - generation: 3
        evaluations: 19
        best_rmse: 0.025617320967151636
        best_excess: 0.0
        so_far_rmse: 0.025617320967151636
        so_far_excess: 0.0
      - generation: 4
        evaluations: 25
        best_rmse: 0.02615360304387783
        best_excess: 0.0
        so_far_rmse: 0.025617320967151636
        so_far_excess: 0.0
      - generation: 5
        evaluations: 31
        best_rmse: 0.02493695897495399
        best_excess: 0.0
        so_far_rmse: 0.02493695897495399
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
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.02676644213429931
        energy: 6.408998922989842
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.04252944619467565
        energy: 8.219793813384156
        budget: 7.402203270817019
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
        budget: 10.594300799934794
      final:
        initial_search: clock
        k_e: 1.0
        k_soft: 0.1
        k_delta: 3.0
        k_ff: 1.0
        k_s: 1.0
        k_i: 0.1
        i_max: 0.5
      final_rmse: 0.031311254626839265
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.02655996584294052
        energy: 5.376811495216346
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.02676644213429931
        energy: 6.408998922989842
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.04252944619467565
        energy: 8.219793813384156
        budget: 7.402203270817019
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
        budget: 10.594300799934794
      evaluations: 31
      generations:
      - generation: 1
        evaluations: 7
        best_rmse: 0.03728983708933195
        best_excess: 0.0
        so_far_rmse: 0.031311254626839265
        so_far_excess: 0.0
      - generation: 2
        evaluations: 13
        best_rmse: 0.037110030995906214
        best_excess: 0.0
        so_far_rmse: 0.031311254626839265
        so_far_excess: 0.0
      - generation: 3
        evaluations: 19
        best_rmse: 0.03970930409942584
        best_excess: 0.0
        so_far_rmse: 0.031311254626839265
        so_far_excess: 0.0
      - generation: 4
        evaluations: 25
        best_rmse: 0.03608370708505108
        best_excess: 0.0
        so_far_rmse: 0.031311254626839265
        so_far_excess: 0.0
      - generation: 5
        evaluations: 31
        best_rmse: 0.03511630542660849
        best_excess: 0.0
        so_far_rmse: 0.031311254626839265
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
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.03055263928249604
        energy: 7.193755761755559
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.03029232170023626
        energy: 9.352297678045026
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
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.023813810817997903
        energy: 11.900936804447134
        budget: 10.594300799934794
      final:
        n_v: 11
        n_omega: 21
        v_span: 0.29972393264685404
        omega_span: 2.360818258650996
        grid_power: 2.0
        horizon: 10
        w_pos: 1.0
        w_theta: 0.008617358052979808
        w_v: 0.0014699690839763675
        w_omega: 0.0025585711269856697
      final_rmse: 0.02048323812912896
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.020651902136514296
        energy: 5.679994590654772
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.021764488830387924
        energy: 7.329949556523157
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.024036998964883795
        energy: 9.639810676634902
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.017303679146379838
        energy: 8.008707361778013
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.018170047299577167
        energy: 9.706153572680002
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.020972312397030735
        energy: 12.244400062826674
        budget: 10.594300799934794
      evaluations: 31
      generations:
      - generation: 1
        evaluations: 7
        best_rmse: 0.02283688161383311
        best_excess: 0.0
        so_far_rmse: 0.02283688161383311
        so_far_excess: 0.0
      - generation: 2
        evaluations: 13
        best_rmse: 0.022081400289929554
        best_excess: 0.0
        so_far_rmse: 0.022081400289929554
        so_far_excess: 0.0
      - generation: 3
        evaluations: 19
        best_rmse: 0.02266746243639467
        best_excess: 0.0
        so_far_rmse: 0.022081400289929554
        so_far_excess: 0.0
      - generation: 4
        evaluations: 25
        best_rmse: 0.0214345752214139
        best_excess: 0.0
        so_far_rmse: 0.0214345752214139
        so_far_excess: 0.0
      - generation: 5
        evaluations: 31
        best_rmse: 0.02048323812912896
        best_excess: 0.0
        so_far_rmse: 0.02048323812912896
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
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.023082837695179156
        energy: 6.6028557400644425
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.02620490163693795
        energy: 8.659202490213978
        budget: 7.402203270817019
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
        budget: 10.594300799934794
      final:
        k_x0: 4.954842471468848
        k_x1: 0.8216149803900789
        k_y: 27.453242192757937
        k_theta0: 5.990433353213468
        k_theta1: 1.771456014574216
        k_iv: 0.1516704472986542
        k_iw: 0.01745610433117959
        u_v_max: 0.3
        u_w_max: 0.5
      final_rmse: 0.020021902206598385
      final_excess: 0.0
      final_combos:
      - trajectory: circle
        scenario: ideal
        rmse: 0.020579339100340176
        energy: 5.650242629307289
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise
        rmse: 0.02124330399699851
        energy: 7.323377786894088
        budget: 7.402203270817019
      - trajectory: circle
        scenario: noise_slip
        rmse: 0.023323250854337285
        energy: 9.408293252751193
        budget: 7.402203270817019
      - trajectory: figure_eight
        scenario: ideal
        rmse: 0.017065438332730207
        energy: 8.067021546387206
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise
        rmse: 0.017797834062862446
        energy: 9.799059012614963
        budget: 10.594300799934794
      - trajectory: figure_eight
        scenario: noise_slip
        rmse: 0.02012224689232169
        energy: 12.182772444253686
        budget: 10.594300799934794
      evaluations: 31
      generations:
      - generation: 1
        evaluations: 7
        best_rmse: 0.021390800359534046
        best_excess: 0.0
        so_far_rmse: 0.021390800359534046
        so_far_excess: 0.0
      - generation: 2
        evaluations: 13
        best_rmse: 0.02096045282564427
        best_excess: 0.0
        so_far_rmse: 0.02096045282564427
        so_far_excess: 0.0
      - generation: 3
        evaluations: 19
        best_rmse: 0.020145948802135726
        best_excess: 0.0
        so_far_rmse: 0.020145948802135726
        so_far_excess: 0.0
      - generation: 4
        evaluations: 25
        best_rmse: 0.020021902206598385
        best_excess: 0.0
        so_far_rmse: 0.020021902206598385
        so_far_excess: 0.0
      - generation: 5
        evaluations: 31
        best_rmse: 0.020265903117537943
        best_excess: 0.0
        so_far_rmse: 0.020021902206598385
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
