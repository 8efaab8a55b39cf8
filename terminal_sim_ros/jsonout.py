"""JSON text that is valid JSON: no ``NaN`` or ``Infinity`` (RFC 8259 has neither).

Python's ``json`` writes non-finite floats as the bare words ``NaN``, ``Infinity`` and
``-Infinity``, which JSON parsers other than Python's refuse. Every JSON writer of the
command line goes through :func:`dumps`, which writes such a value as ``null`` and
:func:`nonfinite_paths` lists where they were, so a caller can say so.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import Any

import numpy as np


def finite_or_none(obj: Any) -> Any:
    """``obj`` with every non-finite float (Python or NumPy) replaced by None, NumPy
    scalars and arrays turned into plain numbers and lists, tuples into lists."""
    if isinstance(obj, bool) or obj is None or isinstance(obj, str):
        return obj
    if isinstance(obj, (float, np.floating)):
        return float(obj) if math.isfinite(obj) else None
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.ndarray):
        return finite_or_none(obj.tolist())
    if isinstance(obj, Mapping):
        return {str(k): finite_or_none(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [finite_or_none(v) for v in obj]
    return obj


def nonfinite_paths(obj: Any, prefix: str = '') -> list[str]:
    """Dotted paths (``touchdown.sink_rate_mps``, ``bounces[2]``) of the non-finite floats."""
    if isinstance(obj, (float, np.floating)) and not isinstance(obj, bool):
        return [] if math.isfinite(obj) else [prefix or '<value>']
    if isinstance(obj, Mapping):
        return [p for k, v in obj.items()
                for p in nonfinite_paths(v, f'{prefix}.{k}' if prefix else str(k))]
    if isinstance(obj, (list, tuple, np.ndarray)):
        return [p for i, v in enumerate(obj) for p in nonfinite_paths(v, f'{prefix}[{i}]')]
    return []


def dumps(obj: Any, **kwargs: Any) -> str:
    """``json.dumps`` of :func:`finite_or_none` of ``obj``, refusing any NaN left over."""
    return json.dumps(finite_or_none(obj), allow_nan=False, **kwargs)
