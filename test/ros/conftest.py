"""DDS tests: real rclpy processes, confined to this machine.

Every test here talks over DDS. They run only inside a private network namespace that has
no interface but loopback (``make test`` starts the suite under ``unshare -n``); outside one
they are skipped, or fail when ``TERMINAL_SIM_REQUIRE_NETNS=1`` (as ``make test`` sets it),
so a CI run can never skip them silently. Each pytest-xdist worker gets its own
``ROS_DOMAIN_ID`` so parallel graphs never see each other.
"""

from __future__ import annotations

import os
import socket
from collections.abc import Iterator
from pathlib import Path

import pytest

from terminal_sim_ros.nodes.common import prepare_environment

from ros_graph_helpers import HANG_S, NodeProcess, wait_until  # noqa: F401 (re-exported)


def _loopback_only() -> bool:
    """Whether this network namespace has no interface but ``lo`` (asked over netlink)."""
    try:
        return [name for _, name in socket.if_nameindex()] == ['lo']
    except OSError:
        return False


def _domain_id() -> int:
    worker = os.environ.get('PYTEST_XDIST_WORKER', 'gw0')
    digits = ''.join(ch for ch in worker if ch.isdigit()) or '0'
    return 40 + int(digits)


if _loopback_only():
    os.environ['ROS_DOMAIN_ID'] = str(_domain_id())
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    prepare_environment()


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if _loopback_only():
        return
    here = Path(__file__).parent
    why = ('DDS tests run only in a loopback-only network namespace '
           '(make test, or: unshare -n sh -c "ip link set lo up; exec python -m pytest ...")')
    for item in items:
        if here in Path(str(item.fspath)).parents:
            if os.environ.get('TERMINAL_SIM_REQUIRE_NETNS') != '1':
                item.add_marker(pytest.mark.skip(reason=why))


@pytest.fixture(scope='session', autouse=True)
def _isolated() -> None:
    if os.environ.get('TERMINAL_SIM_REQUIRE_NETNS') == '1' and not _loopback_only():
        pytest.fail('TERMINAL_SIM_REQUIRE_NETNS=1 but this is not a loopback-only namespace')


@pytest.fixture
def nodes() -> Iterator[list[NodeProcess]]:
    """Processes started by a test; all stopped (SIGINT, then SIGKILL) at its end."""
    started: list[NodeProcess] = []
    yield started
    for n in started:
        n.stop()
