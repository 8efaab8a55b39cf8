"""The pilot package imports no ROS module (it runs and is tested without ROS)."""

from __future__ import annotations

import ast
from pathlib import Path

import terminal_sim_ros.pilot

FORBIDDEN = ('rclpy', 'rosbags', 'rosidl', 'builtin_interfaces', 'rosbag2_py')


def test_pilot_imports_no_ros() -> None:
    root = Path(terminal_sim_ros.pilot.__file__).parent
    files = sorted(root.glob('*.py'))
    assert {p.name for p in files} >= {'law.py', 'config.py', 'layout.py'}
    for path in files:
        for node in ast.walk(ast.parse(path.read_text(encoding='utf-8'))):
            names: list[str] = []
            if isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module:
                names = [node.module]
            for name in names:
                top = name.split('.')[0]
                assert top not in FORBIDDEN and not top.endswith('_msgs'), f'{path}: {name}'
