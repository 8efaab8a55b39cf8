"""The DAVE-ML reader against the F-16 check data of the NASA NESC check cases.

``F16_aero.dml`` and ``F16_prop.dml`` (NASA/TM-2015-218675, AIAA S-119-2011 DAVE-ML) carry
``<staticShot>`` check cases with a tolerance per output; as the NESC verification script does,
each tolerance is read as an absolute bound, |y - y_ref| < tol. The two files are in
``test/data/nesc/`` (their source is named in its README). The malformed-file and semantics
tests use a small inline model.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from pathlib import Path

import pytest

from terminal_sim_ros.core.daveml import (
    CheckCase,
    DaveModel,
    VariableKind,
    load_daveml,
)
from terminal_sim_ros.core.errors import ConfigError

NESC_DIR = Path(__file__).resolve().parent.parent / 'data' / 'nesc'
F16_DIR = NESC_DIR / 'All_models' / 'F16_package' / 'F16_S119_source'
F16_FILES = {'aero': F16_DIR / 'F16_aero.dml', 'prop': F16_DIR / 'F16_prop.dml'}
# shots, checked outputs (as CASES.md counts them) and shots with <internalValues>, per file
EXPECTED_COUNTS = {'aero': (16, 144, 16), 'prop': (9, 54, 3)}
# internalValues carry no tolerance; they are printed to full precision, so hold them tight
INTERNAL_RTOL = 1e-9


@functools.cache
def _model(label: str) -> DaveModel:
    return load_daveml(F16_FILES[label])


@functools.cache
def _shot_result(label: str, shot: str) -> dict[str, float]:
    case = _case(label, shot)
    return _model(label).evaluate(case.inputs)


def _case(label: str, shot: str) -> CheckCase:
    return next(c for c in _model(label).check_cases() if c.name == shot)


def _output_params() -> list[object]:
    params: list[object] = []
    for label in F16_FILES:
        for case in _model(label).check_cases():
            for sig in case.outputs:
                params.append(pytest.param(label, case.name, sig.var_id,
                                           id=f'{label}:{case.name}:{sig.var_id}'))
    return params


def _internal_value_params() -> list[object]:
    """The shots that list <internalValues> (all 16 aero shots, 3 of the 9 prop shots)."""
    params: list[object] = []
    for label in F16_FILES:
        params.extend(pytest.param(label, c.name, id=f'{label}:{c.name}')
                      for c in _model(label).check_cases() if c.internal_values)
    return params


# --------------------------------------------------------------------------------------------
# F-16 check data
# --------------------------------------------------------------------------------------------

@pytest.mark.parametrize(('label', 'shot', 'var_id'), _output_params())
def test_static_shot_output_within_its_tolerance(label: str, shot: str, var_id: str) -> None:
    """Each checked output of each static shot is within its own absolute tolerance."""
    sig = next(s for s in _case(label, shot).outputs if s.var_id == var_id)
    assert sig.tol is not None, f'{shot}: {var_id} has no <tol>'
    y = _shot_result(label, shot)[var_id]
    err = abs(y - sig.value)
    assert err < sig.tol, (f'{label} shot {shot!r}, output {var_id}: got {y!r}, '
                           f'expected {sig.value!r}, |error| {err:.3g} >= tol {sig.tol:g}')


@pytest.mark.parametrize(('label', 'shot'), _internal_value_params())
def test_static_shot_internal_values_match(label: str, shot: str) -> None:
    """Every intermediate variable listed in <internalValues> matches to near round-off."""
    case = _case(label, shot)
    y = _shot_result(label, shot)
    bad = {vid: (y[vid], ref) for vid, ref in case.internal_values.items()
           if abs(y[vid] - ref) > INTERNAL_RTOL * max(1.0, abs(ref))}
    assert not bad, f'{label} shot {shot!r}: (got, expected) {bad}'


@pytest.mark.parametrize('label', list(F16_FILES))
def test_check_data_is_complete(label: str) -> None:
    """All shots and outputs are found, every output has a tolerance, and all are outputs."""
    model = _model(label)
    cases = model.check_cases()
    n_shots, n_outputs, n_internal = EXPECTED_COUNTS[label]
    assert len(cases) == n_shots
    assert sum(len(c.outputs) for c in cases) == n_outputs
    assert sum(bool(c.internal_values) for c in cases) == n_internal
    assert len({c.name for c in cases}) == n_shots
    for case in cases:
        assert set(case.inputs) <= set(model.inputs)
        for sig in case.outputs:
            assert sig.tol is not None and sig.tol > 0.0
            assert sig.var_id in model.outputs
            assert model.variables[sig.var_id].is_output


def test_aero_model_structure() -> None:
    """The aero model has the 18 gridded tables and the inputs of f16_aero.m."""
    model = _model('aero')
    assert len(model.functions) == 18
    assert set(model.inputs) == {'vt', 'alpha', 'beta', 'p', 'q', 'r', 'el', 'ail', 'rdr'}
    assert set(model.constants) == {'cbar', 'bspan', 'sref'}
    assert model.variables['cxt'].kind is VariableKind.FUNCTION
    assert model.variables['cx'].kind is VariableKind.CALCULATION
    assert model.variables['vt'].min_value == 0.1
    assert model.var_id('aeroBodyForceCoefficient_X') == 'cx'


def test_changed_table_value_fails_the_check(tmp_path: Path) -> None:
    """The check is sensitive: a changed CX table entry moves the Nominal shot's cx by 1e-3."""
    text = F16_FILES['aero'].read_text()
    row = '-.022,-.020,-.021,-.004,.032,'    # CX at el = 0; the 4th entry is alpha = 5
    assert text.count(row) == 1
    path = tmp_path / 'daveml_f16_aero_changed.dml'
    path.write_text(text.replace(row, '-.022,-.020,-.021,-.005,.032,'))
    model = load_daveml(path)
    case = next(c for c in model.check_cases() if c.name == 'Nominal')
    ref = next(s for s in case.outputs if s.var_id == 'cx')
    assert model.evaluate(case.inputs)['cx'] - ref.value == pytest.approx(-1e-3, abs=1e-9)


# --------------------------------------------------------------------------------------------
# Semantics on a small model: z = k * t(x, y), t = x + y on a 2 x 3 grid
# --------------------------------------------------------------------------------------------

MINI = """<?xml version="1.0"?>
<DAVEfunc xmlns="http://daveml.org/2010/DAVEML">
  <fileHeader name="mini"/>
  <variableDef name="xIn" varID="x" units="deg"><isInput/></variableDef>
  <variableDef name="yIn" varID="y" units="nd" initialValue="0.5" maxValue="2.0">
    <isInput/>
  </variableDef>
  <variableDef name="gain" varID="k" units="nd" initialValue="2.0"/>
  <variableDef name="tab" varID="t" units="nd"/>
  <variableDef name="out" varID="z" units="nd">
    <calculation><math xmlns="http://www.w3.org/1998/Math/MathML">
      <apply><times/><ci>k</ci><ci>t</ci></apply>
    </math></calculation>
    <isOutput/>
  </variableDef>
  <variableDef name="sel" varID="s" units="nd">
    <calculation><math xmlns="http://www.w3.org/1998/Math/MathML">
      <piecewise>
        <piece><apply><minus/><ci>x</ci></apply><apply><lt/><ci>x</ci><cn>0</cn></apply></piece>
        <otherwise><apply><power/><ci>x</ci><cn type="e-notation">2<sep/>0</cn></apply></otherwise>
      </piecewise>
    </math></calculation>
  </variableDef>
  <breakpointDef bpID="X" units="deg"><bpVals>0, 10</bpVals></breakpointDef>
  <breakpointDef bpID="Y" units="nd"><bpVals>0 1 2</bpVals></breakpointDef>
  <griddedTableDef gtID="T">
    <breakpointRefs><bpRef bpID="X"/><bpRef bpID="Y"/></breakpointRefs>
    <dataTable>0, 1, 2, <!-- x = 10: --> 10, 11, 12</dataTable>
  </griddedTableDef>
  <function name="tab_fn">
    <independentVarRef varID="x" min="0" max="5" extrapolate="neither"/>
    <independentVarRef varID="y"/>
    <dependentVarRef varID="t"/>
    <functionDefn><griddedTableRef gtID="T"/></functionDefn>
  </function>
  <checkData>
    <staticShot name="mid">
      <checkInputs><signal>
        <signalName>xIn</signalName><signalUnits>deg</signalUnits><signalValue>2.5</signalValue>
      </signal></checkInputs>
      <checkOutputs><signal>
        <signalName>out</signalName><signalUnits>nd</signalUnits><signalValue>6.0</signalValue>
        <tol>1e-9</tol>
      </signal></checkOutputs>
    </staticShot>
  </checkData>
</DAVEfunc>
"""


def _write(tmp_path: Path, text: str, name: str = 'daveml_mini.dml') -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


@pytest.fixture
def mini(tmp_path: Path) -> DaveModel:
    """The small model, loaded from a file."""
    return load_daveml(_write(tmp_path, MINI))


@pytest.mark.parametrize(('inputs', 'expected'), [
    ({'x': 2.5}, {'t': 3.0, 'z': 6.0, 's': 6.25}),        # y defaults to its initialValue
    ({'x': 0.0, 'y': 2.0}, {'t': 2.0, 'z': 4.0}),        # row-major: t(0, 2) is the 3rd value
    ({'x': 8.0, 'y': 1.0}, {'t': 6.0, 'x': 8.0}),        # independentVarRef max clamps x to 5
    ({'x': 1.0, 'y': 7.0}, {'t': 3.0, 'y': 2.0}),        # maxValue clamps y to 2
    ({'x': -3.0, 'y': -1.0}, {'t': 0.0, 's': 3.0}),      # the table clamps at its lower ends
    ({'x': 1.0, 'k': -1.0}, {'z': -1.5}),                # a constant can be overridden
])
def test_mini_model_evaluates(mini: DaveModel, inputs: dict[str, float],
                              expected: dict[str, float]) -> None:
    """Hand-computed values of the small model."""
    y = mini.evaluate(inputs)
    for vid, value in expected.items():
        assert y[vid] == pytest.approx(value, abs=1e-12), f'{inputs}: {vid}'


def test_mini_model_interface(mini: DaveModel) -> None:
    """Inputs, constants, outputs, order and check cases of the small model."""
    assert mini.inputs == ('x', 'y')
    assert mini.constants == ('k',)
    assert mini.outputs == ('z',)
    assert mini.order.index('t') < mini.order.index('z')
    (case,) = mini.check_cases()
    assert case.inputs == {'x': 2.5}
    assert [(s.var_id, s.value, s.tol) for s in case.outputs] == [('z', 6.0, 1e-9)]
    with pytest.raises(KeyError, match='not an input'):
        mini.evaluate({'x': 1.0, 'z': 1.0})
    with pytest.raises(KeyError, match='missing inputs x'):
        mini.evaluate({'y': 1.0})
    assert math.isfinite(mini.evaluate({'x': 1.0})['z'])


# --------------------------------------------------------------------------------------------
# Malformed files
# --------------------------------------------------------------------------------------------

MALFORMED: dict[str, tuple[Callable[[str], str], str]] = {
    'truncated XML': (lambda t: t[: len(t) // 2], 'not well-formed XML'),
    'too few table values': (lambda t: t.replace('10, 11, 12', '10, 11'),
                             'griddedTableDef[T]/dataTable: 5 values'),
    'bad table number': (lambda t: t.replace('11, 12', '11, 1two'), "not a number: '1two'"),
    'unknown ci': (lambda t: t.replace('<ci>k</ci>', '<ci>kk</ci>'),
                   "variableDef[z]/calculation: <ci> refers to unknown variable 'kk'"),
    'unknown independent variable': (
        lambda t: t.replace('<independentVarRef varID="y"/>', '<independentVarRef varID="w"/>'),
        "function[tab_fn]/independentVarRef: unknown variable 'w'"),
    'unknown dependent variable': (
        lambda t: t.replace('<dependentVarRef varID="t"/>', '<dependentVarRef varID="w"/>'),
        "function[tab_fn]/dependentVarRef: unknown variable 'w'"),
    'unknown bpRef': (lambda t: t.replace('<bpRef bpID="Y"/>', '<bpRef bpID="Q"/>'),
                      "unknown breakpointDef 'Q'"),
    'unknown griddedTableRef': (lambda t: t.replace('gtID="T"/>', 'gtID="U"/>'),
                                "unknown griddedTableDef 'U'"),
    'decreasing breakpoints': (lambda t: t.replace('0, 10', '10, 0'), 'strictly increasing'),
    'unsupported operator': (lambda t: t.replace('<times/>', '<factorial/>'),
                             'unsupported MathML operator <factorial>'),
    'cycle': (lambda t: t.replace(
        '<variableDef name="gain" varID="k" units="nd" initialValue="2.0"/>',
        '<variableDef name="gain" varID="k" units="nd"><calculation><math><ci>z</ci></math>'
        '</calculation></variableDef>'), 'circular dependency'),
    'unknown check signal': (lambda t: t.replace('<signalName>out<', '<signalName>ou<'),
                             'staticShot[mid]/checkOutputs: signal refers to unknown variable'),
    'check units differ': (lambda t: t.replace('<signalUnits>deg<', '<signalUnits>rad<'),
                           "signalUnits 'rad' differ"),
    'extrapolation': (lambda t: t.replace('extrapolate="neither"', 'extrapolate="both"'),
                      "extrapolate='both' is not supported"),
    'cubic interpolation': (
        lambda t: t.replace('extrapolate="neither"', 'interpolate="cubic"'),
        "interpolate='cubic' is not supported"),
    'wrong root': (lambda t: t.replace('DAVEfunc', 'DAVEfunct'), 'expected <DAVEfunc>'),
}


@pytest.mark.parametrize('case', list(MALFORMED))
def test_malformed_file_raises_config_error(tmp_path: Path, case: str) -> None:
    """A malformed file gives a ConfigError naming the file and the element."""
    mutate, fragment = MALFORMED[case]
    text = mutate(MINI)
    assert text != MINI
    path = _write(tmp_path, text, 'daveml_bad.dml')
    with pytest.raises(ConfigError) as info:
        load_daveml(path)
    message = str(info.value)
    assert message.startswith(str(path)), message
    assert fragment in message, message


def test_missing_file_raises_config_error(tmp_path: Path) -> None:
    """A file that does not exist is a ConfigError too, not an OSError."""
    path = tmp_path / 'daveml_absent.dml'
    with pytest.raises(ConfigError, match='cannot read file') as info:
        load_daveml(path)
    assert info.value.source == str(path)


# --------------------------------------------------------------------------------------------
# MathML operators
# --------------------------------------------------------------------------------------------

EXPR_DOC = """<DAVEfunc>
  <variableDef name="a" varID="a" units="nd"><isInput/></variableDef>
  <variableDef name="b" varID="b" units="nd"><isInput/></variableDef>
  <variableDef name="f" varID="f" units="nd">
    <calculation><math xmlns="http://www.w3.org/1998/Math/MathML">{}</math></calculation>
  </variableDef>
</DAVEfunc>"""


def _apply(op: str, *args: str) -> str:
    return f'<apply><{op}/>{"".join(args)}</apply>'


A, B = '<ci>a</ci>', '<ci>b</ci>'
ATAN2 = ('<apply><csymbol definitionURL="http://daveml.org/function_spaces.html#atan2" '
         'encoding="text">atan2</csymbol><ci>a</ci><ci>b</ci></apply>')
# the F-16 files wrap <piecewise> in an <apply>
APPLIED_PIECEWISE = ('<apply><piecewise><piece><cn>1</cn>' + _apply('gt', A, B)
                     + '</piece><otherwise><cn>-1</cn></otherwise></piecewise></apply>')


@pytest.mark.parametrize(('expr', 'a', 'b', 'expected'), [
    (_apply('lt', A, B), 1.0, 1.0, 0.0),
    (_apply('lt', A, B), 1.0, 2.0, 1.0),
    (_apply('leq', A, B), 1.0, 1.0, 1.0),
    (_apply('gt', A, B), 1.0, 1.0, 0.0),
    (_apply('geq', A, B), 1.0, 1.0, 1.0),
    (_apply('eq', A, B), 2.0, 2.0, 1.0),
    (_apply('neq', A, B), 2.0, 2.0, 0.0),
    (_apply('and', _apply('gt', A, '<cn>0</cn>'), _apply('gt', B, '<cn>0</cn>')), 1., -1., 0.),
    (_apply('or', _apply('gt', A, '<cn>0</cn>'), _apply('gt', B, '<cn>0</cn>')), 1., -1., 1.),
    (_apply('not', _apply('gt', A, B)), 3.0, 1.0, 0.0),
    (_apply('minus', A, B), 3.0, 1.0, 2.0),
    (_apply('divide', A, B), 3.0, 2.0, 1.5),
    (_apply('power', A, B), 3.0, 2.0, 9.0),
    (_apply('min', A, B, '<cn>-4</cn>'), 3.0, 2.0, -4.0),
    (_apply('max', A, B), 3.0, 2.0, 3.0),
    (_apply('abs', A), -3.0, 0.0, 3.0),
    (_apply('sin', _apply('times', A, '<pi/>')), 0.5, 0.0, 1.0),
    (_apply('cos', A), 0.0, 0.0, 1.0),
    (_apply('tan', A), math.pi / 4, 0.0, 1.0),
    (_apply('arcsin', A), 1.0, 0.0, math.pi / 2),
    (_apply('arccos', A), 1.0, 0.0, 0.0),
    (_apply('arctan', A), 1.0, 0.0, math.pi / 4),
    (ATAN2, 1.0, -1.0, 3 * math.pi / 4),
    ('<apply><root/><ci>a</ci></apply>', 9.0, 0.0, 3.0),
    ('<apply><log/><logbase><cn>2</cn></logbase><ci>a</ci></apply>', 8.0, 0.0, 3.0),
    ('<cn type="e-notation">1.5<sep/>-2</cn>', 0.0, 0.0, 0.015),
    (APPLIED_PIECEWISE, 2.0, 1.0, 1.0),
    (APPLIED_PIECEWISE, 1.0, 2.0, -1.0),
])
def test_mathml_operator(tmp_path: Path, expr: str, a: float, b: float,
                         expected: float) -> None:
    """Each supported MathML-content operator evaluates as MathML defines it."""
    model = load_daveml(_write(tmp_path, EXPR_DOC.format(expr), 'daveml_expr.dml'))
    assert model.evaluate({'a': a, 'b': b})['f'] == pytest.approx(expected, abs=1e-12), expr
