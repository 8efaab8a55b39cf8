"""The codecs: every topic's field values decode back to the state they encode, the bytes a
bag holds decode the same through the bag reader's path and a subscriber's, and the
interface package imports nothing of ROS.

Round trips on random states (angles away from the +-90 deg pitch singularity) and on the
rows of a real run (calm_no_flare, 3 s: flight and the gear extended), serialized to CDR by
the bag's encoder and read back (a) as field arrays, as the bag reader decodes them, and
(b) as rosbags message objects through :func:`message_fields`, as the wind and autoland
nodes decode them.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest

import terminal_sim_ros
from terminal_sim_ros.bag.messages import MessageEncoder
from terminal_sim_ros.bag.msgdefs import typestore
from terminal_sim_ros.core import layout as L
from terminal_sim_ros.interface import codecs as K
from terminal_sim_ros.interface import topics as T
from terminal_sim_ros.interface.errors import DecodeError, InterfaceError
from terminal_sim_ros.runner import RunResult, make_simulation, run_scenario
from terminal_sim_ros.scenario import load_scenario

RNG = np.random.default_rng(20261224)


def random_rigid_states(n: int) -> np.ndarray:
    x = RNG.normal(size=(n, L.NX_RIGID)) * 20.0
    x[:, L.X_EULER_RAD] = RNG.uniform(-math.pi, math.pi, n)
    x[:, L.X_EULER_RAD + 1] = RNG.uniform(-1.5, 1.5, n)
    x[:, L.X_EULER_RAD + 2] = RNG.uniform(-math.pi, math.pi, n)
    return x


def test_odometry_round_trips_the_rigid_state() -> None:
    x = random_rigid_states(200)
    back = K.rigid_state(K.odom_fields(x))
    # positions, velocities and rates are flipped by +-1 (exact); angles via a quaternion
    for block in (L.X_P_RWY_M, L.X_V_BODY_MPS, L.X_OMEGA_BODY_RADPS):
        np.testing.assert_array_equal(back[:, block:block + 3], x[:, block:block + 3])
    np.testing.assert_allclose(back[:, L.X_EULER_RAD:L.X_EULER_RAD + 3],
                               x[:, L.X_EULER_RAD:L.X_EULER_RAD + 3], rtol=0, atol=1e-12)
    q = K.orientation(K.odom_fields(x))
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-15)


def test_one_message_decodes_like_a_series_row() -> None:
    x = random_rigid_states(3)
    series = K.odom_fields(x)
    one = {k: float(v[1]) for k, v in series.items()}
    np.testing.assert_array_equal(K.rigid_state(one), K.rigid_state(series)[1])


def test_every_vector_topic_round_trips() -> None:
    v = RNG.normal(size=(100, 3)) * 40.0
    w = RNG.normal(size=(100, 3))
    np.testing.assert_array_equal(K.air_velocity_body(K.air_velocity_fields(v)), v)
    acc = K.accel_body(K.accel_fields(v / 9.0, w))
    np.testing.assert_allclose(acc[:, 0:3], v / 9.0, rtol=1e-15, atol=1e-15)
    np.testing.assert_array_equal(acc[:, 3:6], w)
    wrench = K.wrench_fields(v * 100.0, w * 1000.0)
    np.testing.assert_array_equal(K.tire_force_body(wrench), v * 100.0)
    np.testing.assert_array_equal(K.tire_moment_body(wrench), w * 1000.0)
    env = np.concatenate([v, w], axis=1)
    wind, rate = K.wind_runway(env)
    np.testing.assert_array_equal(K.wind_rwy(K.vector_fields(wind)), v)
    np.testing.assert_array_equal(K.wind_rwy(K.vector_fields(rate)), w)
    c = RNG.normal(size=100)
    np.testing.assert_array_equal(K.clearance(K.range_fields(c)), c)
    ns = np.array([0, 5_000_000, 1_999_999_999, 61_000_000_007])
    np.testing.assert_array_equal(K.stamps_of(K.stamp_fields(ns)), ns)


def test_struts_round_trip_in_any_joint_order() -> None:
    legs = ('nose', 'left', 'right')
    y = RNG.normal(size=(20, L.n_outputs(len(legs), 0)))
    fields = K.strut_fields(y, len(legs))
    order = [2, 0, 1]
    names = [legs[k] for k in order]
    shuffled = {f: v[:, order] for f, v in fields.items()}
    got = K.strut_values(names, shuffled, legs)
    for i in range(len(legs)):
        o = L.Y_LEG0 + L.NY_LEG * i
        np.testing.assert_array_equal(got[:, i, 0], y[:, o + L.YL_STROKE_M])
        np.testing.assert_array_equal(got[:, i, 1], y[:, o + L.YL_STROKE_RATE_MPS])
        np.testing.assert_array_equal(got[:, i, 2], y[:, o + L.YL_STRUT_FORCE_N])
    with pytest.raises(DecodeError, match="missing joints \\['left'\\]"):
        K.strut_values(names[:2], {f: v[:, :2] for f, v in shuffled.items()}, legs)
    with pytest.raises(DecodeError, match='3 names but'):
        K.joint_values('struts', names, np.zeros(2), legs)


def test_contact_rule_of_a_series_equals_the_one_of_an_instant() -> None:
    force = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, -3.0], [0.0, 0.0, 0.0], [1e-300, 0.0, 0.0]])
    strut = np.array([800.0, 900.0, 0.0, 500.0])
    assert K.contact(force, strut).tolist() == [False, True, True, True]
    assert [K.leg_contact(f, float(s)) for f, s in zip(force, strut, strict=True)] == [
        False, True, True, True]


def test_message_fields_read_attributes_by_path() -> None:
    msg = SimpleNamespace(vector=SimpleNamespace(x=1.0, y=-2.0, z=3.0))
    assert K.message_fields(msg, K.AIRSPEED_PATHS) == {
        'vector.x': 1.0, 'vector.y': -2.0, 'vector.z': 3.0}
    with pytest.raises(AttributeError):
        K.message_fields(msg, ('vector.w',))


def test_rows_of_different_lengths_are_refused() -> None:
    n = 4
    good = dict(time_s=np.zeros(n), x=np.zeros((n, 15)), act=np.zeros((n, L.N_ACT)),
                y=np.zeros((n, 50)), env=np.zeros((n, L.N_ENV)))
    assert K.Rows(**good).n == n
    with pytest.raises(InterfaceError, match='rows: y must have 4 rows'):
        K.Rows(**(good | {'y': np.zeros((3, 50))}))
    with pytest.raises(InterfaceError, match='8 columns'):
        K.Rows(**(good | {'act': np.zeros((n, 7))}))


# --- through the bytes of a bag ----------------------------------------------------------
@pytest.fixture(scope='module')
def short_run() -> tuple[RunResult, Any]:
    scn = load_scenario('calm_no_flare')
    return run_scenario(scn, duration_s=3.0), make_simulation(scn)[0]


def test_bag_bytes_decode_the_same_as_fields_and_as_messages(
        short_run: tuple[RunResult, Any]) -> None:
    run, sim = short_run
    h = run.history
    rows = K.Rows.from_history(h)
    specs = T.contract(h.leg_names, h.point_names, command=False)
    fields = K.topic_fields(rows, sim.p, h.leg_names, h.point_names)
    enc = MessageEncoder(specs, h.leg_names, h.point_names)
    store = typestore()
    types = {s.name: s.msgtype for s in specs}

    def both(topic: str) -> tuple[dict[str, Any], list[Any]]:
        raw = enc.encode(topic, rows.n, fields[topic])
        as_fields = enc.layouts[topic].decode(b''.join(raw))
        return as_fields, [store.deserialize_cdr(b, types[topic]) for b in raw]

    odom_f, odom_m = both(T.ODOM)
    x = K.rigid_state(odom_f)
    np.testing.assert_array_equal(x, np.array([K.decode_odom(m) for m in odom_m]))
    np.testing.assert_allclose(x, h.x[:, 0:L.NX_RIGID], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(K.stamps_of(odom_f), K.stamps_of(fields[T.ODOM]))

    air_f, air_m = both(T.AIRSPEED)
    va = K.air_velocity_body(air_f)
    np.testing.assert_array_equal(va, np.array([K.decode_airspeed(m) for m in air_m]))
    np.testing.assert_array_equal(va, h.y[:, L.Y_V_AIR_BODY_MPS:L.Y_V_AIR_BODY_MPS + 3])
    speed, alpha, beta = K.air_angles(va)
    np.testing.assert_array_equal(speed, h.y[:, L.Y_AIRSPEED_MPS])
    np.testing.assert_array_equal(alpha, h.y[:, L.Y_ALPHA_RAD])
    np.testing.assert_array_equal(beta, h.y[:, L.Y_BETA_RAD])

    acc_f, acc_m = both(T.ACCEL)
    np.testing.assert_array_equal(K.accel_body(acc_f),
                                  np.array([K.decode_accel(m) for m in acc_m]))

    st_f, st_m = both(T.STRUTS)
    struts = K.strut_values(h.leg_names, st_f, h.leg_names)
    np.testing.assert_array_equal(
        struts, np.array([K.decode_struts(m, h.leg_names) for m in st_m]))
    for i, leg in enumerate(h.leg_names):
        wr_f, wr_m = both(T.wrench_topic(leg))
        force = K.tire_force_body(wr_f)
        np.testing.assert_array_equal(force, np.array([K.decode_wrench(m) for m in wr_m]))
        np.testing.assert_array_equal(K.contact(force, struts[:, i, 2]),
                                      h.leg(leg, L.YL_CONTACT) > 0.5)


def test_topic_names_are_ready_for_a_namespace() -> None:
    specs = T.contract(('nose', 'left'), ('tail',), command=True, mode=True)
    for s in specs:
        assert T.absolute(s.relative_name) == s.name
        assert s.relative_name.startswith('/') == (s.name in T.GLOBAL_TOPICS)
    assert T.relative(T.CLOCK) == '/clock' and T.relative('/diagnostics') == '/diagnostics'
    assert T.relative(T.ODOM) == 'aircraft/odom' == T.relative('aircraft/odom')
    names = [s.name for s in specs]
    assert T.legs_in(names) == ('left', 'nose') and T.points_in(names) == ('tail',)


def test_the_interface_imports_nothing_of_ros() -> None:
    root = Path(terminal_sim_ros.__file__).parent / 'interface'
    modules = sorted(f'terminal_sim_ros.interface.{p.stem}' for p in root.glob('*.py')
                     if p.stem != '__init__')
    assert {'terminal_sim_ros.interface.codecs', 'terminal_sim_ros.interface.frames'} <= set(
        modules)
    code = ('import sys\n' + ''.join(f'import {m}\n' for m in modules)
            + 'bad = sorted(m for m in sys.modules if m.split(".")[0] in ("rclpy", "rosbags", '
              '"rosidl", "builtin_interfaces") or m.split(".")[0].endswith("_msgs"))\n'
              'print(bad)\n')
    out = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                         check=True, timeout=600)
    assert out.stdout.strip() == '[]', out.stdout
