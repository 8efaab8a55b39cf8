"""The vortex lattice of a geometry, and its placement over a level ground plane.

Paneling (Katz & Plotkin, *Low-Speed Aerodynamics*, 2nd ed., section 12.3; Bertin & Cummings,
*Aerodynamics for Engineers*, ch. 7): every surface half is cut into strips at its sections
and at the ends of its control surfaces, every strip into chordwise panels with a panel edge
on the hinge line. A panel carries a horseshoe vortex: the bound leg on its quarter-chord
line, its trailing legs first along the chord to the trailing edge, then behind the
airplane (the bent horseshoe of Tornado, Melin 2000, so that every wake leaves the trailing
edge and a pitched fin's legs stay off its own control points); its control point is at
the three-quarter chord, mid-strip. Camber, twist and control deflections turn the panel
normals only (thin-airfoil boundary condition, as AVL does), so a deflection changes the
boundary condition and not the geometry.

Placement (docs/model.md section 6; an image plane fixed to the body axes, as AVL's is,
would tilt the ground with alpha): the airplane is pitched nose-up by alpha
(and optionally banked) about the moment reference point, then put with its ground-effect
reference point at the wanted height over a level ground plane z = 0; the free stream is
along +x of this *solver frame* (x downstream, y right, z up), parallel to the ground, and
so are the trailing legs and their images.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from terminal_sim_ros.aerodb.geometry import Geometry, Surface
from terminal_sim_ros.core.frames import dcm_rwy_from_body

FArr = npt.NDArray[np.float64]
IArr = npt.NDArray[np.int64]
# geometry axes (x aft, y right, z up) <-> body FRD (x forward, y right, z down)
GEOMETRY_TO_BODY = np.diag([-1.0, 1.0, -1.0])
# level NED (x along the flight direction) <-> solver frame (x downstream, y right, z up)
NED_TO_SOLVER = np.diag([-1.0, 1.0, -1.0])


@dataclass(frozen=True)
class Lattice:
    """Horseshoe vortices of all surfaces, in geometry axes (one row per panel)."""

    a_m: FArr            # (N, 3) bound-leg start
    b_m: FArr            # (N, 3) bound-leg end; x x (b - a) points along the normal
    ta_m: FArr           # (N, 3) trailing edge behind a: the leg runs a -> ta -> +x infinity
    tb_m: FArr           # (N, 3) trailing edge behind b
    control_m: FArr      # (N, 3) control point
    mid_m: FArr          # (N, 3) bound-leg midpoint, where the force acts
    corners_m: FArr      # (N, 4, 3) panel corners (for clearance checks and plots)
    normal: FArr         # (N, 3) undeflected unit normal of the planform
    chordwise: FArr      # (N, 3) unit vector aft along the panel
    theta0_rad: FArr     # (N,) camber slope and twist as a normal rotation (TE-down +)
    area_m2: FArr        # (N,)
    width_m: FArr        # (N,) strip width (sets the wake vortex core)
    chord_frac: FArr     # (N,) chordwise position of the control point / local chord
    surface_id: IArr     # (N,)
    surface_names: tuple[str, ...]
    gains: dict[str, FArr]   # control name -> (N,) +1/-1 on the panels it turns, else 0

    @property
    def n(self) -> int:
        """Number of horseshoe vortices."""
        return int(self.a_m.shape[0])

    def panels_of(self, surface: str) -> npt.NDArray[np.bool_]:
        """Mask of the panels of one surface."""
        return np.asarray(self.surface_id == self.surface_names.index(surface), dtype=bool)


def _span_breaks(surf: Surface, geom: Geometry) -> FArr:
    ys = [surf.span_coordinate(s.leading_edge_m) for s in surf.sections]
    br = set(round(y, 9) for y in ys)
    for c in geom.controls:
        if c.surface == surf.name:
            for y in (c.span_start_m, c.span_end_m):
                if ys[0] < y < ys[-1]:
                    br.add(round(y, 9))
    return np.array(sorted(br))


def _allocate(lengths: FArr, n: int) -> list[int]:
    """Panels per interval, proportional to the lengths, at least one each."""
    k = len(lengths)
    n = max(n, k)
    share = lengths / lengths.sum() * n
    counts = np.maximum(1, np.floor(share).astype(int))
    while counts.sum() < n:
        counts[int(np.argmax(share - counts))] += 1
    while counts.sum() > n:
        j = int(np.argmax(np.where(counts > 1, counts - share, -np.inf)))
        counts[j] -= 1
    return [int(c) for c in counts]


def _stations(surf: Surface, geom: Geometry) -> FArr:
    br = _span_breaks(surf, geom)
    counts = _allocate(np.diff(br), surf.n_span)
    out = [br[0]]
    for (s0, s1), n in zip(zip(br[:-1], br[1:]), counts):
        k = np.arange(1, n + 1)
        if surf.spacing == 'cosine':
            t = 0.5 * (1.0 - np.cos(math.pi * k / n))
        else:
            t = k / n
        out.extend(s0 + (s1 - s0) * t)
    return np.array(out)


def _interp_section(surf: Surface, s: float) -> tuple[FArr, float, float]:
    """Leading edge, chord and twist at a span coordinate (linear between sections)."""
    ys = np.array([surf.span_coordinate(x.leading_edge_m) for x in surf.sections])
    k = int(np.clip(np.searchsorted(ys, s, side='right') - 1, 0, len(ys) - 2))
    t = (s - ys[k]) / (ys[k + 1] - ys[k])
    s0, s1 = surf.sections[k], surf.sections[k + 1]
    le = np.array(s0.leading_edge_m) + t * (np.array(s1.leading_edge_m)
                                            - np.array(s0.leading_edge_m))
    return le, s0.chord_m + t * (s1.chord_m - s0.chord_m), \
        s0.twist_rad + t * (s1.twist_rad - s0.twist_rad)


def camber_slope(m: float, p: float, x: FArr) -> FArr:
    """Slope dz/dx of the NACA 4-digit mean line (Abbott & von Doenhoff, section 6.4)."""
    if m == 0.0:
        return np.zeros_like(x)
    return np.where(x < p, 2.0 * m / (p * p) * (p - x), 2.0 * m / ((1.0 - p) ** 2) * (p - x))


def build_lattice(geom: Geometry) -> Lattice:
    """Panel all surfaces of a geometry."""
    rows: dict[str, list[Any]] = {k: [] for k in ('a', 'b', 'ta', 'tb', 'c', 'corners', 'n',
                                             'theta', 'area', 'width', 'xi', 'sid')}
    gains: dict[str, list[float]] = {c.name: [] for c in geom.controls}
    xhat = np.array([1.0, 0.0, 0.0])
    names = tuple(s.name for s in geom.surfaces)
    for sid, surf in enumerate(geom.surfaces):
        st = _stations(surf, geom)
        ctrls = [c for c in geom.controls if c.surface == surf.name]
        half: dict[str, list[Any]] = {k: [] for k in rows}
        half_g: dict[str, list[float]] = {c.name: [] for c in geom.controls}
        for s_a, s_b in zip(st[:-1], st[1:]):
            le_a, c_a, _ = _interp_section(surf, s_a)
            le_b, c_b, _ = _interp_section(surf, s_b)
            s_mid = 0.5 * (s_a + s_b)
            _, _, twist = _interp_section(surf, s_mid)
            ctl = [c for c in ctrls if c.span_start_m - 1e-9 <= s_mid <= c.span_end_m + 1e-9]
            if ctl:
                hinge = ctl[0].hinge_chord_fraction
                n_fore = int(np.clip(round(surf.n_chord * hinge), 1, max(surf.n_chord - 1, 1)))
                n_aft = max(surf.n_chord - n_fore, 1)
                xi = np.concatenate((np.linspace(0.0, hinge, n_fore + 1),
                                     np.linspace(hinge, 1.0, n_aft + 1)[1:]))
            else:
                xi = np.linspace(0.0, 1.0, surf.n_chord + 1)
            for x0, x1 in zip(xi[:-1], xi[1:]):
                xq = x0 + 0.25 * (x1 - x0)
                xc = x0 + 0.75 * (x1 - x0)
                a = le_a + xq * c_a * xhat
                b = le_b + xq * c_b * xhat
                ta = le_a + c_a * xhat
                tb = le_b + c_b * xhat
                cp = 0.5 * (le_a + xc * c_a * xhat + le_b + xc * c_b * xhat)
                corners = np.array([le_a + x0 * c_a * xhat, le_b + x0 * c_b * xhat,
                                    le_b + x1 * c_b * xhat, le_a + x1 * c_a * xhat])
                nvec = np.cross(xhat, b - a)
                nvec /= np.linalg.norm(nvec)
                if surf.vertical and nvec[1] < 0.0:
                    nvec = -nvec
                if not surf.vertical and nvec[2] < 0.0:
                    nvec = -nvec
                if np.dot(b - a, np.cross(nvec, xhat)) < 0.0:
                    a, b = b, a
                    ta, tb = tb, ta
                width = float(np.hypot((b - a)[1], (b - a)[2]))
                slope = float(camber_slope(surf.camber_m, surf.camber_p, np.array([xc]))[0])
                half['a'].append(a)
                half['b'].append(b)
                half['ta'].append(ta)
                half['tb'].append(tb)
                half['c'].append(cp)
                half['corners'].append(corners)
                half['n'].append(nvec)
                half['theta'].append(twist - math.atan(slope))
                half['area'].append(0.5 * (c_a + c_b) * (x1 - x0) * width)
                half['width'].append(width)
                half['xi'].append(xc)
                half['sid'].append(sid)
                for c in geom.controls:
                    on = c in ctl and x0 >= c.hinge_chord_fraction - 1e-9
                    half_g[c.name].append(1.0 if on else 0.0)
        for k in rows:
            rows[k].extend(half[k])
        for k in gains:
            gains[k].extend(half_g[k])
        if surf.mirror:
            flip = np.array([1.0, -1.0, 1.0])
            for i in range(len(half['a'])):
                # mirrored: swap the bound-leg ends so that x x (b - a) stays along the normal
                rows['a'].append(half['b'][i] * flip)
                rows['b'].append(half['a'][i] * flip)
                rows['ta'].append(half['tb'][i] * flip)
                rows['tb'].append(half['ta'][i] * flip)
                rows['c'].append(half['c'][i] * flip)
                rows['corners'].append(half['corners'][i][::-1] * flip)
                rows['n'].append(half['n'][i] * flip)
                for k in ('theta', 'area', 'width', 'xi', 'sid'):
                    rows[k].append(half[k][i])
            for c in geom.controls:
                sign = -1.0 if c.antisymmetric else 1.0
                gains[c.name].extend(sign * g for g in half_g[c.name])
    n = len(rows['a'])
    chordwise = np.tile(xhat, (n, 1))
    a = np.array(rows['a'])
    b = np.array(rows['b'])
    return Lattice(a, b, np.array(rows['ta']), np.array(rows['tb']), np.array(rows['c']),
                   0.5 * (a + b), np.array(rows['corners']),
                   np.array(rows['n']), chordwise, np.array(rows['theta']),
                   np.array(rows['area']), np.array(rows['width']), np.array(rows['xi']),
                   np.array(rows['sid'], dtype=np.int64), names,
                   {k: np.array(v) for k, v in gains.items()})


@dataclass(frozen=True)
class Placement:
    """Where the airplane sits in the solver frame (x downstream, y right, z up; ground z=0).

    ``rotation`` maps geometry-axis vectors to solver-frame vectors and
    ``solver_from_body`` body-FRD vectors to solver-frame ones; ``origin`` is the
    solver-frame position of the moment reference point.
    """

    alpha_rad: float
    phi_rad: float
    height_m: float | None          # of the ground-effect reference point; None: free air
    rotation: FArr
    solver_from_body: FArr
    origin: FArr
    reference_m: FArr               # geometry-axis moment reference point

    def point(self, r_geom: FArr) -> FArr:
        """Solver-frame position of geometry-axis points (..., 3)."""
        return (np.asarray(r_geom) - self.reference_m) @ self.rotation.T + self.origin

    def vector(self, v_geom: FArr) -> FArr:
        """Solver-frame components of geometry-axis vectors (..., 3)."""
        return np.asarray(v_geom) @ self.rotation.T


def placement(geom: Geometry, alpha_rad: float, height_m: float | None,
              phi_rad: float = 0.0) -> Placement:
    """Pitch the airplane nose-up by alpha (then bank it by phi, right wing down positive)
    about the moment reference point, over a level ground: the ground-effect reference point
    is ``height_m`` above the plane z = 0 (or, in free air, at z = 0)."""
    solver_from_body = NED_TO_SOLVER @ dcm_rwy_from_body(phi_rad, alpha_rad, 0.0)
    rot = solver_from_body @ GEOMETRY_TO_BODY
    mrp = np.array(geom.moment_reference_m)
    ge = rot @ (np.array(geom.ground_effect_reference_m) - mrp)
    origin = np.array([-ge[0], -ge[1], (height_m if height_m is not None else 0.0) - ge[2]])
    return Placement(alpha_rad, phi_rad, height_m, rot, solver_from_body, origin, mrp)
