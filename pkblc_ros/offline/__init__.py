"""Bags: rosbag2-compatible MCAP writing and reading, crash recovery, metrics, plots, Rerun views.

Nothing here imports rclpy: the recorder and replay nodes (``pkblc_ros.ros``) hand raw CDR bytes to
:class:`~pkblc_ros.offline.writer.BagWriter` and take them from
:func:`~pkblc_ros.offline.reader.open_bag`.
"""
