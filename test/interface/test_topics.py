"""Topic names under a namespace: what a node in ``/plane2`` publishes, and reading one
airplane back out of a bag of several (the DDS side: test/ros/test_namespaces.py)."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from terminal_sim_ros.interface import topics as T


def test_namespace_paths() -> None:
    assert T.namespace_path('') == T.namespace_path('/') == '/'
    assert T.namespace_path('plane2') == T.namespace_path('/plane2/') == '/plane2'
    assert T.namespace_path('fleet/plane_2') == '/fleet/plane_2'
    for bad in ('2planes', 'plane-2', 'a//b', 'plane 2', 'pläne'):
        with pytest.raises(ValueError, match='not a valid ROS namespace'):
            T.namespace_path(bad)


def test_names_in_and_out_of_a_namespace() -> None:
    specs = T.contract(('nose', 'left'), ('tail',), command=True, mode=True)
    for s in specs:
        inside = T.in_namespace(s.name, 'plane2')
        if s.name in T.GLOBAL_TOPICS:
            assert inside == s.name
        else:
            assert inside == '/plane2' + s.name
        assert T.in_namespace(s.name, '/') == s.name
        assert T.strip_namespace(inside, 'plane2') == s.name
    assert T.strip_namespace('/plane1/aircraft/odom', 'plane2') is None
    assert T.strip_namespace('/plane22/aircraft/odom', 'plane2') is None
    assert T.strip_namespace('/aircraft/odom', '') == '/aircraft/odom'
    assert T.namespaces_in(['/clock', '/plane2/aircraft/odom', '/plane1/aircraft/odom',
                            '/plane1/gear/left/wrench']) == ('/plane1', '/plane2')
    assert T.namespaces_in(['/aircraft/odom', '/fleet/a/aircraft/odom']) == ('/', '/fleet/a')


def test_one_airplane_out_of_a_bag_of_two(tmp_path: Path) -> None:
    from terminal_sim_ros.analysis import analyze, bag_columns
    from terminal_sim_ros.analysis.metrics import airplane_in
    from terminal_sim_ros.bag.errors import BagError
    from terminal_sim_ros.bag.offline import write_run_bag
    from terminal_sim_ros.bag.reader import read_bag
    from terminal_sim_ros.runner import run_scenario
    from terminal_sim_ros.scenario import load_scenario
    bags = {ns: read_bag(write_run_bag(run_scenario(load_scenario(scn), duration_s=25.0),
                                       tmp_path / ns).path)
            for ns, scn in (('plane1', 'calm_no_flare'), ('plane2', 'crosswind_8mps'))}
    topics = {}
    for ns, bag in bags.items():
        topics.update({T.in_namespace(name, ns): data for name, data in bag.topics.items()})
    two = dataclasses.replace(bags['plane1'], topics=topics)
    for ns, bag in bags.items():
        alone = analyze(*bag_columns(bag)).to_dict()
        assert analyze(*bag_columns(two, ns)).to_dict() == alone
        assert set(airplane_in(two, ns).topics) == set(bag.topics)
    assert analyze(*bag_columns(two, 'plane1')).to_dict() != analyze(
        *bag_columns(two, 'plane2')).to_dict()
    with pytest.raises(BagError, match='airplanes in: /plane1, /plane2'):
        bag_columns(two)
    with pytest.raises(BagError, match='plane3'):
        bag_columns(two, 'plane3')
    assert airplane_in(bags['plane1'], '') is bags['plane1']
