#!/usr/bin/env python3
"""A minimal external autopilot for terminal_sim_ros, written only against its ROS 2 topics.

Wings level (aileron), pitch-attitude hold (elevator), airspeed hold (throttle) and a yaw
damper (rudder). It subscribes ``/aircraft/odom`` (nav_msgs/Odometry: pose in ``runway``,
x along the runway, y left, z up; twist in ``base_link``, x forward, y left, z up) and
``/aircraft/airspeed`` (geometry_msgs/Vector3Stamped, air-relative velocity in
``base_link``), and answers each state with one ``/controls/command``
(sensor_msgs/JointState, SI) stamped with the state's stamp, so it also drives the
dynamics node in lockstep. Units, signs and limits: ``examples/README.md``.

    python examples/external_autopilot.py --ros-args -p pitch_deg:=2.0 -p airspeed_mps:=33.0
"""

from __future__ import annotations

import math
import sys

import rclpy
from geometry_msgs.msg import Vector3Stamped
from nav_msgs.msg import Odometry
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

NAMES = ('elevator', 'aileron', 'rudder', 'flap', 'throttle', 'nose_wheel_steering',
         'brake_left', 'brake_right')


def clip(v: float, lo: float, hi: float) -> float:
    return min(max(v, lo), hi)


def stamp_ns(msg: Odometry | Vector3Stamped) -> int:
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


class ExternalAutopilot(Node):
    """One command per state: the stamp of the odometry it answers."""

    def __init__(self) -> None:
        super().__init__('external_autopilot')
        p = {name: self.declare_parameter(name, default).value for name, default in (
            ('pitch_deg', 2.0), ('airspeed_mps', 33.0), ('flap_deg', 30.0),
            ('elevator_trim_rad', -0.08), ('throttle_trim', 0.6))}
        self.pitch_cmd_rad = math.radians(p['pitch_deg'])
        self.airspeed_cmd_mps = p['airspeed_mps']
        self.flap_rad = math.radians(p['flap_deg'])
        self.elevator_i = p['elevator_trim_rad']      # integrators start at the trim
        self.throttle_i = p['throttle_trim']
        qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=100,
                         reliability=ReliabilityPolicy.RELIABLE)
        # relative names: the airplane of this node's namespace (-r __ns:=/plane2)
        self.pub = self.create_publisher(JointState, 'controls/command', qos)
        self.create_subscription(Odometry, 'aircraft/odom', self.on_odom, qos)
        self.create_subscription(Vector3Stamped, 'aircraft/airspeed', self.on_airspeed, qos)
        self.odom: dict[int, Odometry] = {}
        self.airspeed: dict[int, float] = {}
        self.last_ns: int | None = None

    def on_odom(self, msg: Odometry) -> None:
        self.odom[stamp_ns(msg)] = msg
        self.answer(stamp_ns(msg))

    def on_airspeed(self, msg: Vector3Stamped) -> None:
        v = msg.vector
        self.airspeed[stamp_ns(msg)] = math.sqrt(v.x * v.x + v.y * v.y + v.z * v.z)
        self.answer(stamp_ns(msg))

    def answer(self, stamp: int) -> None:
        """Once odometry and airspeed of ``stamp`` are both in, command and forget older."""
        if stamp not in self.odom or stamp not in self.airspeed:
            return
        odom, airspeed = self.odom.pop(stamp), self.airspeed.pop(stamp)
        for old in [s for s in self.odom if s < stamp]:
            del self.odom[old]
        for old in [s for s in self.airspeed if s < stamp]:
            del self.airspeed[old]
        if stamp == 0 or self.last_ns is None or stamp < self.last_ns:
            dt = 0.0                                   # first state, or the sim was reset
        else:
            dt = (stamp - self.last_ns) * 1e-9
        self.last_ns = stamp
        q = odom.pose.pose.orientation
        w = odom.twist.twist.angular
        values = [q.x, q.y, q.z, q.w, w.x, w.y, w.z, airspeed]
        if not all(math.isfinite(v) for v in values):
            self.get_logger().warn('non-finite state, no command', throttle_duration_sec=1.0)
            return
        # REP 103 angles of base_link in runway; roll > 0 is right wing down, ROS pitch > 0
        # is nose down, so the nose-up pitch is its negative; rates in base_link (FLU)
        roll = math.atan2(2.0 * (q.w * q.x + q.y * q.z), 1.0 - 2.0 * (q.x * q.x + q.y * q.y))
        pitch_up = -math.asin(clip(2.0 * (q.w * q.y - q.z * q.x), -1.0, 1.0))
        roll_rate, pitch_up_rate, yaw_right_rate = w.x, -w.y, -w.z

        e_pitch = self.pitch_cmd_rad - pitch_up        # > 0: nose must come up
        self.elevator_i = clip(self.elevator_i - 1.0 * e_pitch * dt, -0.3, 0.2)
        elevator = self.elevator_i - 2.0 * e_pitch + 0.5 * pitch_up_rate   # > 0: TE down
        aileron = 0.8 * roll + 0.2 * roll_rate         # > 0 rolls left: levels a right bank
        rudder = 0.5 * yaw_right_rate                  # > 0 yaws left: damps a right yaw
        e_speed = self.airspeed_cmd_mps - airspeed
        self.throttle_i = clip(self.throttle_i + 0.02 * e_speed * dt, 0.0, 1.0)
        throttle = self.throttle_i + 0.1 * e_speed

        cmd = JointState()
        cmd.header.stamp = odom.header.stamp           # the state this command answers
        cmd.name = list(NAMES)
        cmd.position = [clip(elevator, -0.436, 0.262), clip(aileron, -0.349, 0.349),
                        clip(rudder, -0.436, 0.436), self.flap_rad, clip(throttle, 0.0, 1.0),
                        0.0, 0.0, 0.0]
        self.pub.publish(cmd)


def main() -> int:
    rclpy.init(args=sys.argv)
    node = ExternalAutopilot()
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
