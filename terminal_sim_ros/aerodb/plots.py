"""PNG plots of an aero database against alpha and h/b (matplotlib, Agg backend).

The plots an aerodynamicist looks at to check a database: lift, drag and pitching moment
curves by flap in free air and near the ground, the drag polar, the ground-effect increments
against h/b, the trim elevator against h/b, the stability and control derivatives against
h/b and alpha, and the control increments against deflection. Derivatives are read from the
database by central differences (body axes, as stored).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from terminal_sim_ros.aerodb.report import DatabaseView, trim
from terminal_sim_ros.core.aero import AeroDatabase
from terminal_sim_ros.io_atomic import write_with

DEG = math.pi / 180.0
HB_PLOT = np.array([0.07, 0.085, 0.1, 0.125, 0.15, 0.175, 0.2, 0.25, 0.3, 0.4, 0.5, 0.6, 0.75,
                    1.0, 1.25, 1.5])


def _axis_values(db: AeroDatabase, axis: str) -> np.ndarray:
    for t in db.terms:
        if axis in t.table.axes:
            return np.asarray(t.table.breakpoints[t.table.axes.index(axis)])
    return np.array([0.0])


def plot_database(db: AeroDatabase, out_dir: Path) -> list[Path]:
    """Write the plots into ``out_dir``; returns the files."""
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt

    view = DatabaseView(db)
    flaps = _axis_values(db, 'flap_rad')
    mach = float(_axis_values(db, 'mach')[0])
    hb_grid = _axis_values(db, 'hb')
    hb_low = float(hb_grid[0]) if len(hb_grid) > 1 else 0.1
    hb_near = 0.1 if hb_grid[0] <= 0.1 else hb_low
    hb_series = HB_PLOT[(HB_PLOT >= hb_grid[0]) & (HB_PLOT <= max(hb_grid[-2], hb_grid[0]))] \
        if len(hb_grid) > 1 else np.array([hb_grid[0]])
    files: list[Path] = []
    colors = plt.rcParams['axes.prop_cycle'].by_key()['color']

    def save(fig: object, name: str) -> None:
        path = out_dir / name
        fig.tight_layout()              # type: ignore[attr-defined]
        write_with(path, lambda tmp: fig.savefig(tmp, dpi=110))  # type: ignore[attr-defined]
        plt.close(fig)                  # type: ignore[arg-type]
        files.append(path)

    alpha = np.linspace(-20.0, 30.0, 251) * DEG
    # 1. static coefficients against alpha
    fig, axs = plt.subplots(1, 3, figsize=(15, 4.8))
    for k, f in enumerate(flaps):
        for hb, ls in ((view.hb_free, '-'), (hb_near, '--')):
            c = view.coefficients(alpha_rad=alpha, flap_rad=f, hb=hb, mach=mach)
            lab = f'flap {f / DEG:.0f} deg, ' + ('free air' if hb == view.hb_free
                                                 else f'h/b {hb:g}')
            for ax, name in zip(axs, ('CL', 'CD', 'Cm')):
                ax.plot(alpha / DEG, c[name], ls, color=colors[k % len(colors)], label=lab)
    for ax, name in zip(axs, ('CL', 'CD', 'Cm')):
        ax.set_xlabel('alpha (deg)')
        ax.set_ylabel(name)
        ax.grid(True, alpha=0.3)
    axs[0].legend(fontsize=7)
    fig.suptitle(f'{db.name}: static coefficients (Mach {mach:g}, controls neutral)')
    save(fig, 'static_vs_alpha.png')

    # 2. drag polar
    fig, ax = plt.subplots(figsize=(6.5, 5.5))
    a_p = np.linspace(-6.0, 16.0, 111) * DEG
    for k, f in enumerate(flaps):
        for hb, ls in ((view.hb_free, '-'), (hb_near, '--')):
            c = view.coefficients(alpha_rad=a_p, flap_rad=f, hb=hb, mach=mach)
            ax.plot(c['CD'], c['CL'], ls, color=colors[k % len(colors)],
                    label=f'flap {f / DEG:.0f}, ' + ('free' if hb == view.hb_free
                                                     else f'h/b {hb:g}'))
    ax.set_xlabel('CD')
    ax.set_ylabel('CL')
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title('drag polar, alpha -6 to 16 deg')
    save(fig, 'drag_polar.png')

    # 3. ground-effect increments against h/b
    fig, axs = plt.subplots(1, 3, figsize=(15, 4.5))
    for f, a in ((flaps[0], 0.0), (flaps[0], 4.0), (flaps[0], 8.0), (flaps[-1], 0.0),
                 (flaps[-1], 4.0)):
        free = view.coefficients(alpha_rad=a * DEG, flap_rad=f, mach=mach)
        c = view.coefficients(alpha_rad=a * DEG, flap_rad=f, hb=hb_series, mach=mach)
        lab = f'flap {f / DEG:.0f}, alpha {a:g}'
        axs[0].plot(hb_series, 100.0 * (c['CL'] / free['CL'] - 1.0), 'o-', ms=3, label=lab)
        axs[1].plot(hb_series, c['CD'] - free['CD'], 'o-', ms=3, label=lab)
        axs[2].plot(hb_series, c['Cm'] - free['Cm'], 'o-', ms=3, label=lab)
    for ax, lab in zip(axs, ('CL change (%)', 'CD change', 'Cm change')):
        ax.set_xlabel('h/b')
        ax.set_ylabel(lab)
        ax.grid(True, alpha=0.3)
        ax.axhline(0.0, color='k', lw=0.5)
    axs[0].legend(fontsize=7)
    fig.suptitle('ground effect at fixed alpha (increments over free air)')
    save(fig, 'ground_effect_static.png')

    # 4. trim against h/b
    fig, axs = plt.subplots(1, 2, figsize=(11, 4.5))
    for f, cl in ((flaps[0], 0.6), (flaps[-1], 1.2)):
        de, al = [], []
        for hb in np.append(hb_series, view.hb_free):
            try:
                t = trim(view, cl, flap_rad=f, hb=float(hb), mach=mach)
                de.append(t.elevator_rad / DEG)
                al.append(t.alpha_rad / DEG)
            except ValueError:
                de.append(np.nan)
                al.append(np.nan)
        axs[0].plot(hb_series, de[:-1], 'o-', ms=3, label=f'flap {f / DEG:.0f}, CL {cl}')
        axs[0].axhline(de[-1], ls=':', color='k', lw=0.8)
        axs[1].plot(hb_series, al[:-1], 'o-', ms=3, label=f'flap {f / DEG:.0f}, CL {cl}')
        axs[1].axhline(al[-1], ls=':', color='k', lw=0.8)
    axs[0].set_ylabel('trim elevator (deg, + trailing edge down)')
    axs[1].set_ylabel('trim alpha (deg)')
    for ax in axs:
        ax.set_xlabel('h/b')
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle('trim (CL given, Cm = 0) against height; dotted: free air')
    save(fig, 'ground_effect_trim.png')

    # 5./6. derivatives against h/b
    groups = {'ground_effect_lateral.png': (('CY', 'beta_rad'), ('Cl', 'beta_rad'),
                                            ('Cn', 'beta_rad'), ('Cl', 'phat'), ('Cn', 'phat'),
                                            ('Cl', 'rhat'), ('Cn', 'rhat'), ('CY', 'rhat')),
              'ground_effect_longitudinal.png': (('CL', 'alpha_rad'), ('Cm', 'alpha_rad'),
                                                 ('CL', 'qhat'), ('Cm', 'qhat'),
                                                 ('CL', 'alphadot_hat'),
                                                 ('Cm', 'alphadot_hat')),
              'ground_effect_controls.png': (('CL', 'elevator_rad'), ('Cm', 'elevator_rad'),
                                             ('Cl', 'aileron_rad'), ('Cn', 'aileron_rad'),
                                             ('CY', 'rudder_rad'), ('Cn', 'rudder_rad'))}
    steps = {'alpha_rad': 0.5 * DEG, 'beta_rad': DEG, 'phat': 0.01, 'qhat': 0.01,
             'rhat': 0.01, 'alphadot_hat': 0.01, 'elevator_rad': DEG, 'aileron_rad': DEG,
             'rudder_rad': DEG}
    for fname, items in groups.items():
        n = len(items)
        cols = 4 if n > 6 else 3
        rows = int(math.ceil(n / cols))
        fig, axs = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows))
        for ax, (coef, var) in zip(np.ravel(axs), items):
            for f, a in ((flaps[0], 4.0), (flaps[-1], 4.0), (flaps[0], 10.0)):
                d = view.slope(coef, var, steps[var], alpha_rad=a * DEG, flap_rad=f,
                               hb=hb_series, mach=mach)
                d0 = float(view.slope(coef, var, steps[var], alpha_rad=a * DEG, flap_rad=f,
                                      mach=mach))
                line, = ax.plot(hb_series, d, 'o-', ms=3,
                                label=f'flap {f / DEG:.0f}, alpha {a:g}')
                ax.axhline(d0, ls=':', color=line.get_color(), lw=0.8)
            ax.set_title(f'd{coef}/d{var.replace("_rad", "")}', fontsize=10)
            ax.set_xlabel('h/b')
            ax.grid(True, alpha=0.3)
        for ax in np.ravel(axs)[n:]:
            ax.axis('off')
        np.ravel(axs)[0].legend(fontsize=7)
        fig.suptitle('derivatives against h/b (per rad, body axes); dotted: free air')
        save(fig, fname)

    # 7. derivatives against alpha
    a_d = np.linspace(-8.0, 20.0, 57) * DEG
    items = (('CL', 'qhat'), ('Cm', 'qhat'), ('CL', 'alphadot_hat'), ('Cm', 'alphadot_hat'),
             ('CY', 'beta_rad'), ('Cl', 'beta_rad'), ('Cn', 'beta_rad'), ('Cl', 'phat'),
             ('Cn', 'phat'), ('Cl', 'rhat'), ('Cn', 'rhat'), ('CY', 'phat'))
    fig, axs = plt.subplots(3, 4, figsize=(17, 10))
    for ax, (coef, var) in zip(np.ravel(axs), items):
        for k, f in enumerate(flaps):
            for hb, ls in ((view.hb_free, '-'), (hb_near, '--')):
                d = view.slope(coef, var, steps[var], alpha_rad=a_d, flap_rad=f, hb=hb,
                               mach=mach)
                ax.plot(a_d / DEG, d, ls, color=colors[k % len(colors)],
                        label=f'flap {f / DEG:.0f}, ' + ('free' if hb == view.hb_free
                                                         else f'h/b {hb:g}'))
        ax.set_title(f'd{coef}/d{var.replace("_rad", "")}', fontsize=10)
        ax.set_xlabel('alpha (deg)')
        ax.grid(True, alpha=0.3)
    np.ravel(axs)[0].legend(fontsize=6)
    fig.suptitle('stability derivatives against alpha (per rad, body axes)')
    save(fig, 'derivatives_vs_alpha.png')

    # 8. control increments against deflection
    delta = np.linspace(-30.0, 30.0, 121) * DEG
    items = (('elevator_rad', 'CL'), ('elevator_rad', 'Cm'), ('elevator_rad', 'CD'),
             ('aileron_rad', 'Cl'), ('aileron_rad', 'Cn'), ('rudder_rad', 'CY'),
             ('rudder_rad', 'Cn'), ('rudder_rad', 'Cl'))
    fig, axs = plt.subplots(2, 4, figsize=(17, 7))
    for ax, (var, coef) in zip(np.ravel(axs), items):
        for f, a, hb, ls in ((flaps[0], 4.0, view.hb_free, '-'), (flaps[0], 4.0, hb_near, '--'),
                             (flaps[-1], 4.0, view.hb_free, '-.')):
            cd = view.coefficients(alpha_rad=a * DEG, flap_rad=f, hb=hb, mach=mach,
                                   **{var: delta})[coef]
            c0 = view.coefficients(alpha_rad=a * DEG, flap_rad=f, hb=hb, mach=mach)[coef]
            ax.plot(delta / DEG, cd - c0, ls, label=f'flap {f / DEG:.0f}, ' + (
                'free' if hb == view.hb_free else f'h/b {hb:g}'))
        ax.set_title(f'{coef} increment, {var.replace("_rad", "")}', fontsize=10)
        ax.set_xlabel('deflection (deg)')
        ax.grid(True, alpha=0.3)
    np.ravel(axs)[0].legend(fontsize=7)
    fig.suptitle('control increments at alpha 4 deg')
    save(fig, 'controls_vs_deflection.png')

    # 9. pitching moment over alpha and h/b
    fig, ax = plt.subplots(figsize=(7, 5))
    a_m = np.linspace(-4.0, 16.0, 81) * DEG
    hh = np.append(hb_series, 3.0)
    aa, hg = np.meshgrid(a_m, hh, indexing='ij')
    cm = view.coefficients(alpha_rad=aa, hb=hg, flap_rad=flaps[-1], mach=mach)['Cm']
    cs = ax.contourf(aa / DEG, hg, cm, levels=21, cmap='coolwarm')
    fig.colorbar(cs, ax=ax, label='Cm')
    ax.set_xlabel('alpha (deg)')
    ax.set_ylabel('h/b')
    ax.set_title(f'Cm, flap {flaps[-1] / DEG:.0f} deg, elevator 0')
    save(fig, 'cm_alpha_hb.png')
    return files
