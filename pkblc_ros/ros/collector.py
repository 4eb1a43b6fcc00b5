"""The bring-up's own node: it watches the graph and keeps the reference's origin."""
from __future__ import annotations

from nav_msgs.msg import Path as PathMsg
import rclpy
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from pkblc_ros import topics
from pkblc_ros.ros import qos
from pkblc_ros.ros.conversions import time_to_ns
from pkblc_ros.ros.waiting import take_message


class Collector:
    """A node in the bring-up process: it watches the graph and keeps the reference's origin.

    Nothing here runs during the loop (no executor, no thread): on two cores every wake-up of a
    fourth process costs the closed loop. The controller's ``~/tracking`` rows come from its
    ``report_path`` file at the end of the run, not over DDS; the latched ``reference/path``
    waits in the reader's history and is taken once, after the run (:meth:`origin`).
    """

    def __init__(self) -> None:
        self.context = rclpy.Context()
        rclpy.init(context=self.context, signal_handler_options=SignalHandlerOptions.NO)
        self.node = Node('bringup_collector', context=self.context)
        self._path = self.node.create_subscription(PathMsg, topics.REFERENCE_PATH,
                                                   lambda msg: None, qos.LATCHED)
        self._origin_ns: int | None = None

    def origin(self) -> int | None:
        """Stamp (ns) of the first pose of the latest reference path, None if none came."""
        while True:
            got = take_message(self._path)
            if got is None:
                return self._origin_ns
            if got[0].poses:
                self._origin_ns = time_to_ns(got[0].poses[0].header.stamp)

    def controller_ready(self) -> bool:
        """True once the controller's ``~/tracking`` publisher is in the graph (it is up)."""
        return self.node.count_publishers(topics.TRACKING) > 0

    def close(self) -> None:
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)
