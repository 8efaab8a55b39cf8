"""The column table: History.columns() (the CSV of ``terminal-sim sim``) takes each column
from the array its name says, every unit agrees with its name's suffix, and the CSV header
of the Navion keeps its names and order (a file format users read)."""

from __future__ import annotations

import numpy as np
import pytest

from terminal_sim_ros.core import layout as L
from terminal_sim_ros.core.simulation import History
from terminal_sim_ros.interface import columns as K
from terminal_sim_ros.runner import run_scenario
from terminal_sim_ros.scenario import load_scenario

# the unit each name suffix stands for (design.md section 3: names carry the unit)
SUFFIX_UNITS = {'_s': 's', '_m': 'm', '_mps': 'm/s', '_mps2': 'm/s^2', '_rad': 'rad',
                '_radps': 'rad/s', '_n': 'N', '_nm': 'N m', '_pa': 'Pa'}


def suffix_unit(name: str) -> str:
    for suffix in sorted(SUFFIX_UNITS, key=len, reverse=True):
        if name.endswith(suffix):
            return SUFFIX_UNITS[suffix]
    return '1'


@pytest.fixture(scope='module')
def history() -> History:
    return run_scenario(load_scenario('calm_no_flare'), duration_s=2.0).history


def test_units_agree_with_the_names(history: History) -> None:
    legs, points = history.leg_names, history.point_names
    specs = K.history_column_specs(legs, points) + K.bag_column_specs(legs, points)
    for c in specs:
        assert c.unit == suffix_unit(c.name), c.name
        assert K.unit_of(c.name, legs, points) == c.unit
    with pytest.raises(KeyError, match='no column'):
        K.unit_of('speed_kt', legs, points)


def test_names_are_unique_and_the_bag_repeats_the_history_units(history: History) -> None:
    legs, points = history.leg_names, history.point_names
    hist = K.history_column_specs(legs, points)
    bag = K.bag_column_specs(legs, points)
    assert len({c.name for c in hist}) == len(hist)
    assert len({c.name for c in bag}) == len(bag)
    by_name = {c.name: c for c in hist}
    shared = [c for c in bag if c.name in by_name]
    assert len(shared) > 40
    for c in shared:
        assert c == by_name[c.name]


def test_each_column_comes_from_the_array_its_name_says(history: History) -> None:
    h = history
    cols = h.columns()
    assert list(cols) == [c.name for c in K.history_column_specs(h.leg_names, h.point_names)]
    np.testing.assert_array_equal(cols['time_s'], h.time_s)
    np.testing.assert_array_equal(cols['theta_rad'], h.x[:, L.X_EULER_RAD + 1])
    np.testing.assert_array_equal(cols['r_body_radps'], h.x[:, L.X_OMEGA_BODY_RADPS + 2])
    np.testing.assert_array_equal(cols['throttle'], h.act[:, L.A_THROTTLE])
    np.testing.assert_array_equal(cols['nose_wheel_steering_rad'], h.act[:, L.A_STEER_RAD])
    np.testing.assert_array_equal(cols['nz_body'], h.y[:, L.Y_LOAD_FACTOR + 2])
    np.testing.assert_array_equal(cols['moment_aero_n_body_nm'],
                                  h.y[:, L.Y_MOMENT_AERO_BODY_NM + 2])
    for leg in h.leg_names:
        np.testing.assert_array_equal(cols[f'{leg}_contact'], h.leg(leg, L.YL_CONTACT))
        np.testing.assert_array_equal(cols[f'{leg}_force_lateral_n'],
                                      h.leg(leg, L.YL_FORCE_LAT_N))
    for pt in h.point_names:
        np.testing.assert_array_equal(cols[f'{pt}_clearance_m'],
                                      h.point(pt, L.YP_CLEARANCE_M))
    np.testing.assert_array_equal(cols['wind_y_rwy_mps'], h.env[:, L.E_WIND_RWY_MPS + 1])
    extra = K.history_columns(h, K.tire_force_specs(h.leg_names) + K.air_velocity_specs())
    np.testing.assert_array_equal(extra['left_force_y_body_n'],
                                  h.leg('left', L.YL_FORCE_BODY_N + 1))
    np.testing.assert_array_equal(extra['w_air_body_mps'], h.y[:, L.Y_V_AIR_BODY_MPS + 2])
    with pytest.raises(KeyError, match='only a bag'):
        K.history_columns(h, K.bag_column_specs(h.leg_names, h.point_names))


def test_navion_csv_header_keeps_its_names_and_order(history: History) -> None:
    legs = ('nose', 'left', 'right')
    assert history.leg_names == legs
    per_leg = ('stroke_m', 'stroke_rate_mps', 'strut_force_n', 'tire_deflection_m',
               'force_vertical_n', 'force_longitudinal_n', 'force_lateral_n', 'contact')
    want = (
        'time_s x_rwy_m y_rwy_m z_rwy_m u_body_mps v_body_mps w_body_mps phi_rad theta_rad '
        'psi_rad p_body_radps q_body_radps r_body_radps elevator_rad aileron_rad rudder_rad '
        'flap_rad throttle nose_wheel_steering_rad brake_left brake_right alpha_rad beta_rad '
        'airspeed_mps qbar_pa mach hb height_cg_m nx_body ny_body nz_body vx_rwy_mps '
        'vy_rwy_mps vz_rwy_mps ground_speed_mps thrust_n alphadot_radps force_aero_x_body_n '
        'force_gear_x_body_n force_aero_y_body_n force_gear_y_body_n force_aero_z_body_n '
        'force_gear_z_body_n moment_aero_l_body_nm moment_aero_m_body_nm '
        'moment_aero_n_body_nm').split()
    want += [f'{leg}_{f}' for leg in legs for f in per_leg]
    want += [f'{pt}_clearance_m' for pt in history.point_names]
    want += ['wind_x_rwy_mps', 'wind_y_rwy_mps', 'wind_z_rwy_mps']
    assert list(history.columns()) == want
