"""ROS 2 nodes (rclpy): kinematic simulator, timed reference, pluggable controller.

The only package besides the bag tools that imports rclpy and message packages. Every node is a
thin wrapper over :mod:`pkblc_ros.core`: the same robot model, disturbance streams, trajectories
and laws as the Monte Carlo study.
"""
