"""One BLAS thread while the aero tool's tests run (the lattice matrices are small)."""

from __future__ import annotations

from collections.abc import Iterator

import pytest


@pytest.fixture(autouse=True, scope='module')
def _single_blas_thread() -> Iterator[None]:
    from terminal_sim_ros.blas import one_blas_thread
    with one_blas_thread():
        yield
