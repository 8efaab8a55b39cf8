"""The DDS test environment is what the tests rely on: loopback only, own domain."""

from __future__ import annotations

import os
import socket


def test_loopback_only_and_localhost_discovery() -> None:
    assert [name for _, name in socket.if_nameindex()] == ['lo']
    assert os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] == 'LOCALHOST'
    assert 0 <= int(os.environ['ROS_DOMAIN_ID']) <= 101


def test_rclpy_pub_sub_roundtrip() -> None:
    import rclpy
    from rclpy.node import Node
    from std_msgs.msg import String

    from terminal_sim_ros.interface.topics import SENSOR_QOS
    from terminal_sim_ros.nodes.common import qos_profile
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    try:
        node = Node('env_probe', context=ctx)
        got: list[str] = []
        pub = node.create_publisher(String, 'probe', qos_profile(SENSOR_QOS))
        node.create_subscription(String, 'probe', lambda m: got.append(m.data),
                                 qos_profile(SENSOR_QOS))
        from rclpy.executors import SingleThreadedExecutor
        ex = SingleThreadedExecutor(context=ctx)
        ex.add_node(node)
        import time
        end = time.monotonic() + 600.0      # bounds a hang only
        while not got and time.monotonic() < end:
            pub.publish(String(data='x'))
            ex.spin_once(timeout_sec=0.05)
        assert got and got[0] == 'x'
        node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)
