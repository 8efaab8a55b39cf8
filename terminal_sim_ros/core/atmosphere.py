"""The 1976 U.S. Standard Atmosphere (equal to the ICAO/ISA standard below 32 km).

Source: U.S. Standard Atmosphere, 1976 (NOAA-S/T 76-1562), Tables 1 and 4: geopotential
layers with linear temperature, hydrostatic pressure, R* = 8.31432 J/(mol K),
M0 = 28.9644 kg/kmol, g0 = 9.80665 m/s^2, r0 = 6 356 766 m for geopotential height.
Valid from -5 km to 86 km geometric height; above, the last layer is extended.
An optional sea-level temperature offset (ISA+dT) shifts the temperature profile with the
same pressure profile (the ICAO convention for off-standard days).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from terminal_sim_ros.core.units import G0_MPS2

R_AIR_J_PER_KG_K = 8.31432e3 / 28.9644   # specific gas constant of air (USSA-1976)
GAMMA_AIR = 1.4
R0_GEOPOTENTIAL_M = 6356766.0
T0_K = 288.15
P0_PA = 101325.0
RHO0_KGPM3 = P0_PA / (R_AIR_J_PER_KG_K * T0_K)
# the sea-level density as the standard tabulates it (Table I, 1.2250 kg/m^3; RHO0_KGPM3
# computes it to 1.2249992): the density ratio of the piston-power lapse is taken to it
RHO_SL_TABULATED_KGPM3 = 1.225

# layer bases: geopotential height (m), temperature gradient (K/m)
_H_BASE_M = np.array([0.0, 11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0])
_LAPSE_K_PER_M = np.array([-0.0065, 0.0, 0.001, 0.0028, 0.0, -0.0028, -0.002])


def _layer_bases() -> tuple[np.ndarray, np.ndarray]:
    t = np.empty(7)
    p = np.empty(7)
    t[0], p[0] = T0_K, P0_PA
    for i in range(1, 7):
        dh = _H_BASE_M[i] - _H_BASE_M[i - 1]
        lapse = _LAPSE_K_PER_M[i - 1]
        t[i] = t[i - 1] + lapse * dh
        if lapse == 0.0:
            p[i] = p[i - 1] * math.exp(-G0_MPS2 * dh / (R_AIR_J_PER_KG_K * t[i - 1]))
        else:
            p[i] = p[i - 1] * (t[i] / t[i - 1]) ** (-G0_MPS2 / (R_AIR_J_PER_KG_K * lapse))
    return t, p


_T_BASE_K, _P_BASE_PA = _layer_bases()


@njit(cache=True, error_model='numpy', fastmath=False)  # exact also inside the hot path
def isa(h_m: float, dt_isa_k: float = 0.0) -> tuple[float, float, float, float]:
    """Temperature (K), pressure (Pa), density (kg/m^3) and speed of sound (m/s).

    Args:
        h_m: geometric height above mean sea level (m).
        dt_isa_k: temperature offset from the standard day (K).
    """
    hg = R0_GEOPOTENTIAL_M * h_m / (R0_GEOPOTENTIAL_M + h_m)
    i = 0
    for k in range(1, 7):
        if hg >= _H_BASE_M[k]:
            i = k
    lapse = _LAPSE_K_PER_M[i]
    dh = hg - _H_BASE_M[i]
    t_std = _T_BASE_K[i] + lapse * dh
    if lapse == 0.0:
        p = _P_BASE_PA[i] * math.exp(-G0_MPS2 * dh / (R_AIR_J_PER_KG_K * _T_BASE_K[i]))
    else:
        p = _P_BASE_PA[i] * (t_std / _T_BASE_K[i]) ** (-G0_MPS2 / (R_AIR_J_PER_KG_K * lapse))
    t = t_std + dt_isa_k
    rho = p / (R_AIR_J_PER_KG_K * t)
    a = math.sqrt(GAMMA_AIR * R_AIR_J_PER_KG_K * t)
    return t, p, rho, a


@dataclass(frozen=True, slots=True)
class AtmosphereState:
    """Air properties at one height."""

    temperature_k: float
    pressure_pa: float
    density_kgpm3: float
    speed_of_sound_mps: float


def atmosphere(h_m: float, dt_isa_k: float = 0.0) -> AtmosphereState:
    """The standard atmosphere at a geometric height (typed wrapper of :func:`isa`)."""
    t, p, rho, a = isa(float(h_m), float(dt_isa_k))
    return AtmosphereState(t, p, rho, a)
