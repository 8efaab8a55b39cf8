"""Navion aerodynamic databases from the published derivatives and classic methods.

Two databases in the core's format:

- ``navion_linear``: the published Nelson/Teper derivative set (Nelson, *Flight Stability
  and Automatic Control*, 2nd ed., Navion data; NASA CR-96008), free air, linear, about the
  reference flight condition (sea level, 53.6 m/s, body axes = stability axes there). For
  validation of trim and modes.
- ``navion``: the default nonlinear database. The same derivatives, made nonlinear where the
  terminal area needs it, and given flaps, stall and ground effect by classic methods:

  * lift curve: CL0 and slope from the published set; flap increment (estimate for the large
    slotted flaps, 0.60 at 30 deg); maximum lift 1.45 clean, rounding into stall and a
    flat-plate post-stall branch, CL = 1.1 sin(2 alpha) (Hoerner, *Fluid-Dynamic Lift*,
    ch. 4); the lift slope in ground effect from Helmbold's formula with the effective
    aspect ratio A / phi(h/b) (McCormick, *Aerodynamics, Aeronautics and Flight Mechanics*,
    sections 3 and 9), maximum lift unchanged so stall comes at a lower alpha near the
    ground (Datcom 4.7.1);
  * drag: parabolic polar with e = 0.77 (Seckel & Morris, FAA-RD-71-6), induced drag times
    phi(h/b) = 1 - exp(-2.48 (2h/b)^0.768) (Digital Datcom GRDEFF, equal to Wieselsberger's
    fit below h/b = 0.3), landing-gear and flap drag increments (Roskam, *Airplane Design*
    part VI, estimates), flat-plate separation drag past stall;
  * pitching moment: the published Cm_alpha about the 0.295 MAC CG, flap increment, and in
    ground effect the tail-downwash reduction of the Datcom image-vortex formula
    (Datcom 4.7.1; Katzoff & Sweberg, NACA Report 738):
    d_eps = eps_free [b'^2 + 4(h_H - h_W)^2] / [b'^2 + 4(h_H + h_W)^2], giving
    dCm = -V_H eta a_t d_eps, plus the wing-body term (x_cg - x_ac)/c dCL;
  * lateral: the published derivatives, with Cl_r = CL/4 and Cn_p = -CL/8 strip-theory
    trends in CL (Etkin & Reid, *Dynamics of Flight*, section 5.7), so that they follow flaps
    and alpha; control effectiveness saturating beyond 15 deg (estimate).

The numbers marked estimate in the module constants are engineering judgement, to be
replaced by the aero tool (vortex lattice with a ground image).
"""

from __future__ import annotations

import argparse
import datetime as _dt
import math
from pathlib import Path

import numpy as np
import numpy.typing as npt

from terminal_sim_ros import __version__
from terminal_sim_ros.core.aero import AeroDatabase, AeroReference, AeroTerm, aero_database_to_yaml
from terminal_sim_ros.core.tables import Table
from terminal_sim_ros.io_atomic import write_text

DEG = math.pi / 180.0
S_M2 = 17.09
B_M = 10.18
C_M = 1.737
ASPECT = B_M * B_M / S_M2
# ground-effect reference: MAC quarter chord, 0.08 m ahead of and 0.50 m below the CG
# (Datcom deck: CG 1.65 ft above the wing root chord; MAC position from its planform)
GE_REF_M = (0.08, 0.0, 0.50)
HB_FREE = 10.0

# published set (Nelson/Teper), per rad
CL_ALPHA = 4.44
CD_ALPHA = 0.33
CM_ALPHA = -0.683
CM_ALPHADOT = -4.36
CL_Q = 3.8
CM_Q = -9.96
CL_DE = 0.355
CM_DE = -0.923
CY_BETA = -0.564
CL_BETA = -0.074
CN_BETA = 0.071
CLP = -0.410
CNP = -0.0575
CLR = 0.107
CNR = -0.125
CL_DA = -0.134
CN_DA = 0.0035        # adverse yaw in this sign convention (the published sign is disputed)
CY_DR = 0.157
CL_DR = 0.0107
CN_DR = -0.072

# estimates for the terminal configuration
CL_AT_ZERO_ALPHA = 0.25          # body alpha 0: NACA 4415 root at +2 deg incidence
CL_MAX_CLEAN = 1.45
FLAP_DCL_30 = 0.60               # slotted flap, 30 deg
FLAP_DCLMAX_FRACTION = 0.9
FLAP_DCD_30 = 0.035
FLAP_DCM_30 = -0.06
CD0_CLEAN = 0.0385               # Nelson CD 0.05 at CL 0.41 less the induced part
CD_GEAR = 0.015                  # fixed-down tricycle gear
OSWALD_E = 0.77
CM0 = 0.0246                     # zero elevator at the Nelson trim point
EPS_PER_CL = 2.0 / (math.pi * B_M * B_M / S_M2)  # d eps / dCL = 2/(pi A), lifting line (Etkin)
TAIL_VOLUME = 3.99 * 4.88 / (S_M2 * C_M)
TAIL_ETA = 0.9
TAIL_LIFT_SLOPE = 3.9
TAIL_HEIGHT_ABOVE_WING_M = 0.88  # Datcom deck, tail root chord above the wing root chord
VORTEX_SPAN_RATIO = 0.77         # b'/b, Datcom figure 4.7.1-18A for the Navion
WB_AC_ARM = 0.055                # (x_cg - x_ac_wb)/c from Cm_alpha and the tail volume
STALL_ROUNDING = 0.85            # linear up to 85 % of CLmax, then exponential rounding

ALPHA_DEG = np.array([-90, -40, -30, -24, -20, -18, -16, -14, -12, -10, -8, -6, -4, -2, 0, 2,
                      4, 6, 8, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 22, 25, 30, 40, 60,
                      90], dtype=float)
FLAP_DEG = np.array([0.0, 10.0, 20.0, 30.0])
HB = np.array([0.05, 0.075, 0.1, 0.125, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.7, 1.0, 1.5, 2.0,
               3.0, 5.0, HB_FREE])
DEFLECTION_DEG = np.array([-40, -30, -25, -20, -15, -10, -5, 0, 5, 10, 15, 20, 25, 30, 40],
                          dtype=float)


def induced_drag_factor(hb: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """phi = CDi(ground) / CDi(free air), Digital Datcom GRDEFF: 1 - exp(-2.48 (2h/b)^0.768)."""
    hb = np.asarray(hb, dtype=float)
    return 1.0 - np.exp(-2.48 * (2.0 * hb) ** 0.768)


def helmbold_slope(aspect: float) -> float:
    """Lift-curve slope of a straight wing, Helmbold: 2 pi A / (2 + sqrt(A^2 + 4))."""
    return 2.0 * math.pi * aspect / (2.0 + math.sqrt(aspect * aspect + 4.0))


def lift_slope_ratio(hb: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Lift-slope increase in ground effect: Helmbold at the effective aspect ratio A/phi."""
    phi = induced_drag_factor(hb)
    free = helmbold_slope(ASPECT)
    return np.array([helmbold_slope(ASPECT / f) / free for f in np.atleast_1d(phi)])


def downwash_reduction_ratio(hb: npt.ArrayLike) -> npt.NDArray[np.float64]:
    """Datcom image-vortex ratio d_eps / eps_free at the tail (Datcom 4.7.1, NACA R-738)."""
    h_w = np.asarray(hb, dtype=float) * B_M
    h_h = h_w + TAIL_HEIGHT_ABOVE_WING_M
    bp = VORTEX_SPAN_RATIO * B_M
    return (bp ** 2 + 4.0 * (h_h - h_w) ** 2) / (bp ** 2 + 4.0 * (h_h + h_w) ** 2)


def _stall_blend(alpha: npt.NDArray[np.float64], alpha_stall: float
                 ) -> npt.NDArray[np.float64]:
    """Weight of the separated-flow branch, a logistic step 1 deg past the stall."""
    return 1.0 / (1.0 + np.exp(-(alpha - alpha_stall - 1.0 * DEG) / (1.0 * DEG)))


def _attached_lift(alpha: npt.NDArray[np.float64], flap: float, ratio: float) -> tuple[
        npt.NDArray[np.float64], float]:
    """Attached-flow lift with rounding toward CLmax; returns (CL, CLmax)."""
    dcl_f = FLAP_DCL_30 * flap / (30.0 * DEG)
    cl_max = CL_MAX_CLEAN + FLAP_DCLMAX_FRACTION * dcl_f
    cl_min = -0.8
    # the lift slope grows about the zero-lift angle (of this flap setting)
    lin = ratio * (CL_AT_ZERO_ALPHA + CL_ALPHA * alpha + dcl_f)
    out = lin.copy()
    knee = STALL_ROUNDING * cl_max
    hi = lin > knee
    out[hi] = cl_max - (cl_max - knee) * np.exp(-(lin[hi] - knee) / (cl_max - knee))
    knee_n = STALL_ROUNDING * cl_min
    lo = lin < knee_n
    out[lo] = cl_min - (cl_min - knee_n) * np.exp((lin[lo] - knee_n) / (knee_n - cl_min))
    return out, cl_max


def _alpha_stall(flap: float, ratio: float) -> float:
    """Alpha where the attached-flow lift reaches 97.5 % of CLmax (the stall)."""
    a = np.linspace(-10 * DEG, 30 * DEG, 4001)
    cl, cl_max = _attached_lift(a, flap, ratio)
    return float(a[np.argmax(cl >= 0.975 * cl_max)])


def lift_drag_moment(alpha: npt.NDArray[np.float64], flap: float, hb: float
                     ) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64],
                                npt.NDArray[np.float64]]:
    """CL, CD and the static Cm (zero elevator) at one flap and h/b over an alpha grid."""
    ratio = float(lift_slope_ratio(hb)[0])
    phi = float(induced_drag_factor(hb))
    cl_att, cl_max = _attached_lift(alpha, flap, ratio)
    a_st = _alpha_stall(flap, ratio)
    a_st_neg = -16.0 * DEG
    sep = _stall_blend(alpha, a_st) + _stall_blend(-alpha, -a_st_neg)
    sep = np.clip(sep, 0.0, 1.0)
    cl_fp = 1.1 * np.sin(2.0 * alpha)
    cl = (1.0 - sep) * cl_att + sep * cl_fp
    dcd_f = FLAP_DCD_30 * (flap / (30.0 * DEG)) ** 2
    cd = CD0_CLEAN + CD_GEAR + dcd_f + phi * cl_att ** 2 / (math.pi * ASPECT * OSWALD_E) \
        + sep * 1.2 * np.sin(alpha) ** 2
    # free-air lift of the same alpha, to get the ground-effect lift increment
    cl_free_att, _ = _attached_lift(alpha, flap, 1.0)
    dcm_f = FLAP_DCM_30 * flap / (30.0 * DEG)
    eps_free = EPS_PER_CL * cl_att
    d_eps = eps_free * float(downwash_reduction_ratio(hb)) if hb < HB_FREE else 0.0 * alpha
    dcm_ge = -TAIL_VOLUME * TAIL_ETA * TAIL_LIFT_SLOPE * d_eps \
        + WB_AC_ARM * (cl_att - cl_free_att)
    cm = CM0 + CM_ALPHA * alpha + dcm_f + dcm_ge - 0.10 * sep
    return cl, cd, cm


def _saturating(deflection_rad: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Effective deflection: linear to 15 deg, 60 % effective beyond (estimate)."""
    knee = 15.0 * DEG
    mag = np.abs(deflection_rad)
    eff = np.where(mag <= knee, mag, knee + 0.6 * (mag - knee))
    return np.sign(deflection_rad) * eff


def _reference() -> AeroReference:
    return AeroReference(S_M2, B_M, C_M, (0.0, 0.0, 0.0), GE_REF_M, HB_FREE)


def build_linear() -> AeroDatabase:
    """The published Nelson/Teper Navion set, free air, linear."""
    terms = [
        ('CL', 'CL0', 'one', 0.41), ('CL', 'CL_alpha', 'alpha_rad', CL_ALPHA),
        ('CL', 'CL_de', 'elevator_rad', CL_DE), ('CL', 'CL_q', 'qhat', CL_Q),
        ('CD', 'CD0', 'one', 0.05), ('CD', 'CD_alpha', 'alpha_rad', CD_ALPHA),
        ('Cm', 'Cm_alpha', 'alpha_rad', CM_ALPHA), ('Cm', 'Cm_de', 'elevator_rad', CM_DE),
        ('Cm', 'Cm_q', 'qhat', CM_Q), ('Cm', 'Cm_alphadot', 'alphadot_hat', CM_ALPHADOT),
        ('CY', 'CY_beta', 'beta_rad', CY_BETA), ('CY', 'CY_dr', 'rudder_rad', CY_DR),
        ('Cl', 'Cl_beta', 'beta_rad', CL_BETA), ('Cl', 'Cl_p', 'phat', CLP),
        ('Cl', 'Cl_r', 'rhat', CLR), ('Cl', 'Cl_da', 'aileron_rad', CL_DA),
        ('Cl', 'Cl_dr', 'rudder_rad', CL_DR),
        ('Cn', 'Cn_beta', 'beta_rad', CN_BETA), ('Cn', 'Cn_p', 'phat', CNP),
        ('Cn', 'Cn_r', 'rhat', CNR), ('Cn', 'Cn_da', 'aileron_rad', CN_DA),
        ('Cn', 'Cn_dr', 'rudder_rad', CN_DR),
    ]
    return AeroDatabase(
        name='navion_linear',
        description='Navion, Nelson/Teper linear derivatives, free air, sea level, 53.6 m/s '
                    'reference condition (body axes = stability axes at trim)',
        reference=AeroReference(S_M2, B_M, C_M, (0.0, 0.0, 0.0), GE_REF_M, HB_FREE, 'total'),
        terms=tuple(AeroTerm(c, n, m, Table.constant(v)) for c, n, m, v in terms),
        provenance=_provenance('published derivative set, no ground effect'),
    )


def _provenance(method: str) -> dict[str, str]:
    return {
        'method': method,
        'sources': 'Nelson, Flight Stability and Automatic Control, 2nd ed. (Navion); '
                   'NASA CR-96008; Seckel & Morris FAA-RD-71-6; Digital Datcom GRDEFF; '
                   'Datcom 4.7.1; NACA R-738; Helmbold; Etkin & Reid',
        'generated_by': f'terminal_sim_ros.aerodb.classic {__version__}',
        'date': _dt.date.today().isoformat(),
    }


def build_navion() -> AeroDatabase:
    """The default nonlinear Navion database (flaps, stall, ground effect)."""
    alpha = ALPHA_DEG * DEG
    flap = FLAP_DEG * DEG
    cl = np.empty((len(alpha), len(flap), len(HB)))
    cd = np.empty_like(cl)
    cm = np.empty_like(cl)
    for j, f in enumerate(flap):
        for k, hb in enumerate(HB):
            cl[:, j, k], cd[:, j, k], cm[:, j, k] = lift_drag_moment(alpha, f, float(hb))
    # free-air CL over alpha and flap for the CL-dependent lateral derivatives
    cl_free = cl[:, :, -1]
    defl = DEFLECTION_DEG * DEG
    eff = _saturating(defl)
    axes3 = ('alpha_rad', 'flap_rad', 'hb')
    bp3 = (alpha, flap, HB)
    axes2 = ('alpha_rad', 'flap_rad')
    bp2 = (alpha, flap)

    def t1(axis: str, values: npt.NDArray[np.float64]) -> Table:
        return Table((axis,), (defl,), values)

    terms = [
        AeroTerm('CL', 'CL_basic', 'one', Table(axes3, bp3, cl)),
        AeroTerm('CL', 'CL_de', 'one', t1('elevator_rad', CL_DE * eff)),
        AeroTerm('CL', 'CL_q', 'qhat', Table.constant(CL_Q)),
        AeroTerm('CD', 'CD_basic', 'one', Table(axes3, bp3, cd)),
        AeroTerm('Cm', 'Cm_basic', 'one', Table(axes3, bp3, cm)),
        AeroTerm('Cm', 'Cm_de', 'one', t1('elevator_rad', CM_DE * eff)),
        AeroTerm('Cm', 'Cm_q', 'qhat', Table.constant(CM_Q)),
        AeroTerm('Cm', 'Cm_alphadot', 'alphadot_hat', Table.constant(CM_ALPHADOT)),
        AeroTerm('CY', 'CY_beta', 'beta_rad', Table.constant(CY_BETA)),
        AeroTerm('CY', 'CY_dr', 'one', t1('rudder_rad', CY_DR * eff)),
        AeroTerm('Cl', 'Cl_beta', 'beta_rad', Table.constant(CL_BETA)),
        AeroTerm('Cl', 'Cl_p', 'phat', Table.constant(CLP)),
        AeroTerm('Cl', 'Cl_r', 'rhat', Table(axes2, bp2, CLR + 0.25 * (cl_free - 0.41))),
        AeroTerm('Cl', 'Cl_da', 'one', t1('aileron_rad', CL_DA * eff)),
        AeroTerm('Cl', 'Cl_dr', 'one', t1('rudder_rad', CL_DR * eff)),
        AeroTerm('Cn', 'Cn_beta', 'beta_rad', Table.constant(CN_BETA)),
        AeroTerm('Cn', 'Cn_p', 'phat', Table(axes2, bp2, CNP - 0.125 * (cl_free - 0.41))),
        AeroTerm('Cn', 'Cn_r', 'rhat', Table.constant(CNR)),
        AeroTerm('Cn', 'Cn_da', 'one', t1('aileron_rad', CN_DA * eff)),
        AeroTerm('Cn', 'Cn_dr', 'one', t1('rudder_rad', CN_DR * eff)),
    ]
    return AeroDatabase(
        name='navion_classic',
        description='Navion, gear down, nonlinear: flaps 0-30 deg, stall, ground effect '
                    'h/b 0.05-1.5 (classic methods on the published derivatives)',
        reference=_reference(),
        terms=tuple(terms),
        provenance=_provenance('published derivatives + classic flap, stall and '
                               'ground-effect methods (see terminal_sim_ros/aerodb/classic.py)'),
    )


def main(argv: list[str] | None = None) -> int:
    """Write both databases into a directory (default: the shipped config/aircraft)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--out-dir', type=Path,
                        default=Path(__file__).resolve().parents[2] / 'config' / 'aircraft')
    args = parser.parse_args(argv)
    args.out_dir.mkdir(parents=True, exist_ok=True)
    header = '# GENERATED by terminal_sim_ros.aerodb.classic, DO NOT EDIT\n'
    for db, fname in ((build_linear(), 'navion_linear_aero.yaml'),
                      (build_navion(), 'navion_classic_aero.yaml')):
        write_text(args.out_dir / fname, header + aero_database_to_yaml(db))
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
