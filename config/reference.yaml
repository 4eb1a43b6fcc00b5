# reference parameters; <trajectory>.* (e.g. figure_eight.period) shape the trajectory.
reference:
  ros__parameters:
    # core trajectory (ignored when file is set) (one of 'circle', 'ellipse', 'figure_eight',
    # 'sine', 'line')
    trajectory: figure_eight
    # timed waypoints: CSV (t,x,y) or YAML (waypoints: [[t, x, y], ...]); empty = use trajectory
    file: ''
    # time origin: now + delay, first odometry stamp + delay, or zero + delay (lock-step sim time)
    # (one of 'now', 'first_odom', 'zero')
    start: now
    delay: 0.0  # added to the start time [s] (>= 0.0)
    spacing: 0.02  # time between poses of an analytic trajectory [s] (> 0.0)
    frame_id: odom  # frame of the path
