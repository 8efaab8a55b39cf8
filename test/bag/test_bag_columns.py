"""A bag read back gives the columns of the CSV under the same names, in the same units.

``terminal-sim sim crosswind_8mps --bag OUT --csv CSV`` writes both files of one run: the
CSV is ``History.columns()``, one row a step, printed to 9 significant digits; the bag one
message a topic a control period. Every column the bag gives is declared in
interface/columns.py (``bag_column_specs``); those the CSV has too are equal at the bag's
instants, so name and unit mean the same in both.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest

from terminal_sim_ros.bag.reader import BagData, history_columns, read_bag
from terminal_sim_ros.cli import main
from terminal_sim_ros.interface import columns as K

# printing with %.9g rounds to half a unit in the 9th digit; the bag's float64 values are
# recomputed through quaternions and flips (1e-9 of the column's scale, test_offline_bag.py)
CSV_RTOL = 5e-9


@pytest.fixture(scope='module')
def written(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict[str, np.ndarray], BagData]:
    d = tmp_path_factory.mktemp('cols')
    assert main(['sim', 'crosswind_8mps', '--bag', str(d / 'bag'), '--csv',
                 str(d / 'run.csv'), '--json']) == 0
    with (d / 'run.csv').open(newline='', encoding='utf-8') as f:
        reader = csv.reader(f)
        names = next(reader)
        values = np.array([[float(v) for v in row] for row in reader])
    return {n: values[:, k] for k, n in enumerate(names)}, read_bag(d / 'bag')


def test_bag_columns_are_the_declared_ones(written: tuple[dict[str, np.ndarray], BagData]
                                           ) -> None:
    table, bag = written
    got = history_columns(bag)
    csv_points = tuple(n[:-len('_clearance_m')] for n in table if n.endswith('_clearance_m'))
    legs, points = ('left', 'nose', 'right'), tuple(sorted(csv_points))   # as the bag has them
    assert list(got) == [c.name for c in K.bag_column_specs(legs, points)]
    csv_specs = K.history_column_specs(('nose', 'left', 'right'), csv_points)
    assert list(table) == [c.name for c in csv_specs]
    shared = [c.name for c in csv_specs if c.name in got]
    own = [c.name for c in K.bag_column_specs(legs, points) if c.name not in table]
    assert len(shared) + len(own) == len(got)
    for name in own:
        assert K.unit_of(name, legs, points) in ('1', 'm/s', 'm/s^2', 'N', 'N m')


def test_shared_columns_have_the_csv_values(written: tuple[dict[str, np.ndarray], BagData]
                                            ) -> None:
    table, bag = written
    got = history_columns(bag)
    dt_s = float(bag.metadata['custom_data']['dt_s'])
    k = np.rint(got['time_s'] / dt_s).astype(int)
    assert len(k) > 1000 and np.all(np.diff(k) > 1)       # one row a control period
    np.testing.assert_allclose(table['time_s'][k], got['time_s'], rtol=CSV_RTOL, atol=0)
    for name in got:
        if name not in table:
            continue
        want = table[name][k]
        scale = max(1.0, float(np.max(np.abs(want))))
        if name.endswith('_clearance_m'):              # sensor_msgs/Range holds float32
            np.testing.assert_allclose(got[name], want, rtol=1e-6, atol=1e-6, err_msg=name)
        else:
            np.testing.assert_allclose(got[name], want, rtol=CSV_RTOL,
                                       atol=1e-9 * scale, err_msg=name)
    for leg in ('nose', 'left', 'right'):                 # the rebuilt flag is exact
        np.testing.assert_array_equal(got[f'{leg}_contact'], table[f'{leg}_contact'][k])


def test_the_bag_of_the_cli_is_complete(written: tuple[dict[str, np.ndarray], BagData]
                                        ) -> None:
    _, bag = written
    assert bag.complete and not bag.notes
    assert Path(bag.path).name == 'bag'
