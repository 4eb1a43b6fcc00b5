"""Pure numpy core: robot model, trajectories, disturbances, laws, closed-loop simulator, metrics.

Nothing under this package imports rclpy or a message package (a test checks it).
"""
