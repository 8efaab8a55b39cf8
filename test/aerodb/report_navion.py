"""Print the tables of docs/aero_tool.md from the shipped Navion lattice database.

Run: ``python test/aerodb/report_navion.py`` (not a test; the numbers in the document come
from here). Published values: Nelson / Teper, the Navion Datcom deck (pydatcom 0.2.5
``test/data/Navion.dcm``) and a free-air AVL model of the deck's geometry without fuselage.
"""

from __future__ import annotations

import math

import numpy as np

from terminal_sim_ros.aerodb.build import make_solver
from terminal_sim_ros.aerodb.geometry import load_geometry
from terminal_sim_ros.aerodb.report import DatabaseView, derivatives, trim
from terminal_sim_ros.blas import one_blas_thread
from terminal_sim_ros.core.aero import load_aero_database

from aerodb_helpers import NAVION_GEOMETRY, NAVION_VLM

DEG = math.pi / 180.0
# name: (Nelson, Datcom deck alpha 0..4, AVL alpha 4)
PUBLISHED = {
    'CL_alpha': (4.44, '5.77 ... 6.07', '4.98'), 'CD_alpha': (0.33, '', ''),
    'Cm_alpha': (-0.683, '-0.55', '-0.88 / -0.70 table'),
    'CL_alphadot': (0.0, '3.5 ... 3.8', ''), 'Cm_alphadot': (-4.36, '-9.4 ... -10.2', ''),
    'CL_q': (3.8, '7.7', '10.1'), 'Cm_q': (-9.96, '-14.9', '-14.6'),
    'CL_de': (0.355, '', ''), 'Cm_de': (-0.923, '', ''),
    'CY_beta': (-0.564, '-0.48', '-0.26'), 'Cl_beta': (-0.074, '-0.091 ... -0.097', '-0.086'),
    'Cn_beta': (0.071, '0.051', '0.101'), 'Cl_p': (-0.410, '-0.456 ... -0.478', '-0.437'),
    'Cn_p': (-0.0575, '-0.018 ... -0.042', '-0.039'), 'Cl_r': (0.107, '0.090 ... 0.153', '0.165'),
    'Cn_r': (-0.125, '-0.114 ... -0.122', '-0.134'), 'Cl_da': (-0.134, '', ''),
    'Cn_da': (0.0035, '', ''), 'CY_dr': (0.157, '', ''), 'Cl_dr': (0.0107, '', ''),
    'Cn_dr': (-0.072, '', ''),
}


def main() -> None:
    one_blas_thread()
    view = DatabaseView(load_aero_database(NAVION_VLM))
    t = trim(view, 0.41, mach=0.158)
    ref = derivatives(view, alpha_rad=t.alpha_rad, elevator_rad=t.elevator_rad, mach=0.158)
    a0 = derivatives(view, alpha_rad=0.0, mach=0.158)
    a4 = derivatives(view, alpha_rad=4.0 * DEG, mach=0.158)
    print(f'trim CL 0.41, Mach 0.158: alpha {t.alpha_rad / DEG:.2f} deg, elevator '
          f'{t.elevator_rad / DEG:.2f} deg, CD {t.cd:.4f}')
    print('| derivative | lattice DB (trim) | lattice DB alpha 0 / 4 | Nelson | diff | '
          'Datcom deck | AVL |')
    print('|---|---|---|---|---|---|---|')
    for name, (nel, dat, avl) in PUBLISHED.items():
        ours = ref[name]
        diff = f'{100.0 * (ours / nel - 1.0):+.0f} %' if nel != 0.0 else ''
        print(f'| {name} | {ours:+.4g} | {a0[name]:+.4g} / {a4[name]:+.4g} | {nel:+.4g} | '
              f'{diff} | {dat} | {avl} |')
    sm = -ref['Cm_alpha'] / ref['CL_alpha']
    print(f'static margin -Cm_a/CL_a: {sm:.3f} (Nelson {0.683 / 4.44:.3f})')
    geom = load_geometry(NAVION_GEOMETRY)
    solver = make_solver(geom)
    r = solver.solve(4.0 * DEG, None, 0.158)[0]
    print(f'downwash at the tail, alpha 4: {r.downwash_tail_rad / DEG:.2f} deg, d eps/d alpha '
          f'{r.downwash_slope:.3f} (Datcom 5.42 deg, 0.63-0.68; AVL 4.45 deg)')
    hb = [0.07, 0.1, 0.15, 0.2, 0.3, 0.5, 1.0]
    for flap, cl in ((0.0, 0.6), (30.0 * DEG, 1.2)):
        print(f'\nflap {flap / DEG:.0f} deg, alpha 4 deg (derivatives body axes), trim at CL {cl}')
        names = ('CL', 'CD', 'Cm', 'Cl_p', 'Cl_beta', 'Cn_beta', 'Cn_p', 'Cl_r', 'Cn_r',
                 'Cm_q', 'CL_alphadot', 'Cm_de')
        print('| h/b | ' + ' | '.join(names) + ' | trim elevator (deg) |')
        print('|---' * (len(names) + 2) + '|')
        free_c = view.coefficients(alpha_rad=4 * DEG, flap_rad=flap, mach=0.1)
        free_d = derivatives(view, stability_axes=False, alpha_rad=4 * DEG, flap_rad=flap,
                             mach=0.1)
        free_t = trim(view, cl, flap_rad=flap, mach=0.1)
        for h in hb + [None]:
            kw = dict(alpha_rad=4 * DEG, flap_rad=flap, mach=0.1)
            if h is not None:
                kw['hb'] = h
            c = view.coefficients(**kw)
            d = derivatives(view, stability_axes=False, **kw)
            tt = trim(view, cl, flap_rad=flap, mach=0.1, **({'hb': h} if h else {}))
            vals = [float(c[n]) if n in c else d[n] for n in names]
            base = [float(free_c[n]) if n in free_c else free_d[n] for n in names]
            cells = [f'{v:.4g}' if h is None else f'{100 * (v / b - 1):+.1f} %'
                     if n not in ('Cm',) else f'{v - b:+.4f}'
                     for n, v, b in zip(names, vals, base)]
            de = tt.elevator_rad / DEG
            change = '' if h is None else f' ({de - free_t.elevator_rad / DEG:+.2f})'
            print(f'| {"free" if h is None else h} | ' + ' | '.join(cells)
                  + f' | {de:.2f}{change} |')
    # induced-drag factor of the airplane at the same CL (flaps 0), from the lattice
    print('\nNavion induced-drag factor phi = CDi_g/CDi_free at the same CL (lattice, flap 0)')
    for h in (0.1, 0.2, 0.3, 0.5, 1.0):
        free = solver.solve(4.0 * DEG, None, 0.1)[0].coefficients
        g = solver.solve(4.0 * DEG, h * geom.span_m, 0.1)[0].coefficients
        phi = (g[1] / g[0] ** 2) / (free[1] / free[0] ** 2)
        w = 1.0 - (1.0 - 1.32 * h) / (1.05 + 7.4 * h)
        dat = 1.0 - np.exp(-2.48 * (2 * h) ** 0.768)
        print(f'h/b {h}: phi {phi:.3f}, Wieselsberger {w:.3f}, Datcom {dat:.3f}')


if __name__ == '__main__':
    main()
