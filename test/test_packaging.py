"""Every third-party module the package imports is declared for installation.

The syntax tree of every module of terminal_sim_ros gives the top-level names it imports (at
module level, inside functions and under ``TYPE_CHECKING`` alike). Each one that is neither in
the standard library nor the package itself must come from a requirement in setup.py:
``install_requires``, or the ``ros`` extra for rclpy and the ROS message packages (wheels named
``ros-<package>``), which only the nodes may import and which a ROS 2 installation provides
instead through package.xml. requirements.txt and requirements-ros.txt, which the Makefile
installs, must list what setup.py lists. A last test proves that the checker catches an
undeclared import.
"""

from __future__ import annotations

import ast
import sys
import xml.etree.ElementTree as ET
from collections.abc import Iterable, Mapping
from pathlib import Path

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

REPO = Path(__file__).resolve().parents[1]
PACKAGE = 'terminal_sim_ros'
ROS_EXTRA = 'ros'
# import name -> distribution, where the two differ (the ROS wheels are ros-<package>)
DISTRIBUTION = {'yaml': 'pyyaml'}
# declared distributions that no module imports by name, and why they are needed
NOT_IMPORTED = {
    'pyarrow': "pandas' Parquet engine: the sweep tables are read and written as Parquet",
    'zstandard': "mcap's codec for the zstd-compressed chunks the bag writer produces",
}


def third_party_imports(source: str) -> set[str]:
    """The top-level names of the modules ``source`` imports, less the standard library,
    the package and relative imports."""
    names: set[str] = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            names.update(alias.name.split('.')[0] for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names.add(node.module.split('.')[0])
    return {n for n in names if n not in sys.stdlib_module_names and n != PACKAGE}


def package_imports() -> dict[str, list[str]]:
    """Third-party module -> the package files (relative to the repository) importing it."""
    found: dict[str, list[str]] = {}
    for path in sorted((REPO / PACKAGE).rglob('*.py')):
        for name in third_party_imports(path.read_text()):
            found.setdefault(name, []).append(path.relative_to(REPO).as_posix())
    return found


def setup_requirements() -> tuple[list[str], dict[str, list[str]]]:
    """``INSTALL_REQUIRES`` and ``EXTRAS_REQUIRE`` of setup.py, read from its syntax tree (the
    literals it passes to ``setup()``)."""
    tree = ast.parse((REPO / 'setup.py').read_text())
    values = {node.targets[0].id: ast.literal_eval(node.value) for node in tree.body
              if isinstance(node, ast.Assign) and len(node.targets) == 1
              and isinstance(node.targets[0], ast.Name)
              and node.targets[0].id in ('INSTALL_REQUIRES', 'EXTRAS_REQUIRE')}
    call = next(node for node in ast.walk(tree) if isinstance(node, ast.Call)
                and isinstance(node.func, ast.Name) and node.func.id == 'setup')
    passed = {kw.arg: kw.value.id for kw in call.keywords if isinstance(kw.value, ast.Name)}
    assert passed.get('install_requires') == 'INSTALL_REQUIRES', passed
    assert passed.get('extras_require') == 'EXTRAS_REQUIRE', passed
    return values['INSTALL_REQUIRES'], values['EXTRAS_REQUIRE']


def provided(requirements: Iterable[str]) -> set[str]:
    """The distributions a list of requirements installs: each one's name, and the names of
    its extras where they are distributions of their own (``dask[distributed]``)."""
    out: set[str] = set()
    for line in requirements:
        req = Requirement(line)
        out.add(canonicalize_name(req.name))
        out.update(canonicalize_name(e) for e in req.extras)
    return out


def candidates(module: str) -> set[str]:
    """The distributions that can provide an imported top-level module."""
    return {canonicalize_name(DISTRIBUTION.get(module, module)),
            canonicalize_name(f'ros-{module}')}


def undeclared(imports: Mapping[str, Iterable[str]], requirements: Iterable[str]) -> list[str]:
    """One line for each imported module that no requirement provides, naming the files."""
    have = provided(requirements)
    return [f'{module} (imported by {", ".join(files)}): no requirement provides it'
            for module, files in sorted(imports.items()) if not candidates(module) & have]


def requirement_file(name: str) -> list[str]:
    """The requirement lines of a requirements file, less comments and blank lines."""
    lines = (line.split('#')[0].strip() for line in (REPO / name).read_text().splitlines())
    return [line for line in lines if line]


def _key(line: str) -> tuple[str, frozenset[str], str, str]:
    req = Requirement(line)
    return canonicalize_name(req.name), frozenset(req.extras), str(req.specifier), str(req.marker)


def test_every_third_party_import_is_a_requirement() -> None:
    install, extras = setup_requirements()
    assert undeclared(package_imports(), install + extras[ROS_EXTRA]) == []


def test_only_the_nodes_import_what_the_ros_extra_provides() -> None:
    install, extras = setup_requirements()
    core, ros = provided(install), provided(extras[ROS_EXTRA])
    outside = {module: [f for f in files if not f.startswith(f'{PACKAGE}/nodes/')]
               for module, files in package_imports().items()
               if candidates(module) & ros and not candidates(module) & core}
    assert {m: files for m, files in outside.items() if files} == {}
    assert not any(name.startswith('ros-') for name in core), install


def test_every_requirement_is_imported_or_says_why_not() -> None:
    install, extras = setup_requirements()
    imported = set().union(*(candidates(m) for m in package_imports()))
    unused = {canonicalize_name(Requirement(line).name) for line in install + extras[ROS_EXTRA]}
    unused -= imported
    assert unused == set(NOT_IMPORTED)


def test_requirement_files_list_what_setup_py_lists() -> None:
    install, extras = setup_requirements()
    assert sorted(map(_key, requirement_file('requirements.txt'))) == sorted(map(_key, install))
    assert (sorted(map(_key, requirement_file('requirements-ros.txt')))
            == sorted(map(_key, extras[ROS_EXTRA])))


def test_package_xml_depends_on_every_ros_package_imported() -> None:
    _, extras = setup_requirements()
    ros = provided(extras[ROS_EXTRA])
    exec_depends = {e.text for e in ET.parse(REPO / 'package.xml').getroot().iter('exec_depend')}
    imported = {m for m in package_imports() if canonicalize_name(f'ros-{m}') in ros}
    assert imported, 'the nodes import rclpy and message packages'
    assert imported - exec_depends == set()


def test_the_check_names_an_undeclared_import() -> None:
    source = ('import os\nimport numpy as np\nfrom yaml import safe_load\n'
              'from . import layout\nfrom terminal_sim_ros.core import model\n'
              'from distributed import Client\n'
              'def f():\n    import jsbsim\n    from geometry_msgs.msg import Vector3\n')
    imports = {m: ['terminal_sim_ros/x.py'] for m in third_party_imports(source)}
    assert set(imports) == {'numpy', 'yaml', 'distributed', 'jsbsim', 'geometry_msgs'}
    core = ['numpy>=1.26', 'pyyaml>=6.0', 'dask[distributed]>=2024.1']
    assert undeclared(imports, core) == [
        'geometry_msgs (imported by terminal_sim_ros/x.py): no requirement provides it',
        'jsbsim (imported by terminal_sim_ros/x.py): no requirement provides it']
    assert undeclared(imports, [*core, 'ros-geometry-msgs']) == [
        'jsbsim (imported by terminal_sim_ros/x.py): no requirement provides it']
    assert undeclared({'distributed': ['x.py']}, ['dask>=2024.1']) != []
