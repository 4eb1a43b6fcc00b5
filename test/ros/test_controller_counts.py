"""The controller's rate-limited share counts tracking commands only: a stop that ramps down
through the rate limit is a zero command, not a rate-limited tracking command."""
from __future__ import annotations

from typing import Any

import numpy as np
from rclpy.parameter import Parameter


def test_a_stop_ramp_is_not_counted_as_rate_limited_tracking(probe: Any) -> None:
    from pkblc_ros.ros.controller_node import Controller
    node = Controller(context=probe.context, parameter_overrides=[
        Parameter('robot.accel_v', value=1.0), Parameter('robot.accel_omega', value=4.0)])
    try:
        node._prev[0, 0], node._prev[0, 1] = 0.5, 1.0
        ramp = []
        for _ in range(30):                        # the stop ramps down over 25 periods
            v, w = node._stop_command()
            node._prev[0, 0], node._prev[0, 1] = v, w
            ramp.append((v, w))
        assert ramp[0] != (0.0, 0.0) and ramp[-1] == (0.0, 0.0)
        assert node.limited_count == 0 and node.status()['rate_limited_share'] == 0.0
        node._limit(np.array([[0.5, 0.0]]))        # a tracking command the limit changes
        assert node.limited_count == 1
    finally:
        node.on_stop()
        node.destroy_node()
