"""Vortex-lattice solver with a ground image: forces, moments and every derivative at once.

Method (Katz & Plotkin, *Low-Speed Aerodynamics*, 2nd ed., sections 10.4 and 12.3; Drela &
Youngren, AVL User Primer, for the normal-rotation controls and the Trefftz plane):

- Horseshoe vortices (bound leg on the panel quarter chord; legs along the chord to the
  trailing edge, then the wing's down the downwash angle at the tail, then parallel to the
  free stream), Biot-Savart induced velocities, flow tangency at the three-quarter-chord
  control points with the deflected normals ``n(theta) = n0 cos theta + c sin theta``.
- Ground: the mirror image of every horseshoe in the plane z = 0 with the opposite strength
  (the method of images, as AVL's ``iZsym = 1``), free stream and far wake parallel to the
  ground.
- Compressibility: Prandtl-Glauert, the lattice is stretched by 1/beta along the free stream
  and the induced axial velocity scaled by 1/beta (Katz & Plotkin section 4.8).
- Forces: Kutta-Joukowski on the bound legs with the local velocity (free stream, rotation,
  induced), so lift, side force and moments include the interference of every surface;
  induced drag (and a second lift value for checks) in the Trefftz plane, images included.
- One LU factorisation per flap setting and placement; the base case and the unit
  perturbations (free-stream alpha and beta, body rates p, q, r, the tail-only alpha of the
  downwash-lag derivatives) are right-hand sides of the same factorisation. Control
  deflections are linearised boundary conditions: the right-hand side is
  ``-(V + v_ind) . dn/dtheta`` on the panels aft of the hinge, so each control adds one
  right-hand side. Forces are linearised exactly (they are quadratic in the circulation);
  for the controls the quadratic term is kept too, so ``C(delta) = C0 + C1 delta + C2
  delta^2`` is the lattice answer to the linearised boundary condition.

Tail dynamic pressure: the lattice has no viscous wake, so the forces on the panels of the
surfaces other than the wing are scaled by the dynamic-pressure ratio q_t/q (Etkin & Reid,
*Dynamics of Flight*, section 2.3; Nelson, section 2.4), a geometry input; in the sideslip
derivatives the fin's forces take the sidewash factor ``(1 + d sigma/d beta) eta_v`` given by
the caller (Datcom 5.3.1.1, which holds the fuselage's sidewash the lattice lacks).

Vortex cores: influences between different surfaces and of the images use a smoothed kernel
(h^2 -> h^2 + rc^2) with the core radius a multiple of the shedding strip's width (AVL's
VRCOREW idea): ``wake_core_fraction`` for the wing's horseshoes (its wake passes the tail),
``junction_core_fraction`` for the others (the fin crossing the tail); within a surface the
kernel is singular as usual.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import scipy.linalg as sla
from numba import njit

from terminal_sim_ros.aerodb.geometry import Geometry, mean_aerodynamic_chord
from terminal_sim_ros.aerodb.lattice import Lattice, Placement, placement

FArr = npt.NDArray[np.float64]
IArr = npt.NDArray[np.int64]
INV4PI = 1.0 / (4.0 * math.pi)
INV2PI = 1.0 / (2.0 * math.pi)

# perturbation parameters of one solve (columns of ``PointSolution.derivatives``)
PARAMS = ('alpha', 'beta', 'phat', 'qhat', 'rhat', 'tail_alpha', 'elevator', 'aileron',
          'rudder')
CONTROLS = ('elevator', 'aileron', 'rudder')
COEFS = ('CL', 'CD', 'CY', 'Cl', 'Cm', 'Cn')


@njit(cache=True, error_model='numpy', inline='always')
def _segment(px: float, py: float, pz: float, ax: float, ay: float, az: float, bx: float,
             by: float, bz: float, rc2: float) -> tuple[float, float, float]:
    """Velocity at P of a unit straight vortex segment A -> B (Katz & Plotkin eq. 10.115,
    with the smoothed core h^2 -> h^2 + rc^2), times 4 pi."""
    r1x = px - ax
    r1y = py - ay
    r1z = pz - az
    r2x = px - bx
    r2y = py - by
    r2z = pz - bz
    n1 = math.sqrt(r1x * r1x + r1y * r1y + r1z * r1z)
    n2 = math.sqrt(r2x * r2x + r2y * r2y + r2z * r2z)
    if n1 < 1e-12 or n2 < 1e-12:
        return 0.0, 0.0, 0.0
    cx = r1y * r2z - r1z * r2y
    cy = r1z * r2x - r1x * r2z
    cz = r1x * r2y - r1y * r2x
    r0x = bx - ax
    r0y = by - ay
    r0z = bz - az
    den = cx * cx + cy * cy + cz * cz + rc2 * (r0x * r0x + r0y * r0y + r0z * r0z)
    if den < 1e-24:
        return 0.0, 0.0, 0.0
    f = ((r0x * r1x + r0y * r1y + r0z * r1z) / n1
         - (r0x * r2x + r0y * r2y + r0z * r2z) / n2) / den
    return cx * f, cy * f, cz * f


@njit(cache=True, error_model='numpy', inline='always')
def _trailing(px: float, py: float, pz: float, ax: float, ay: float, az: float, rc2: float
              ) -> tuple[float, float, float]:
    """Velocity at P of a unit semi-infinite vortex from A to +x infinity, times 4 pi:
    (x x r)(|r| + r.x) / (|r| (h^2 + rc^2)) with x x r = (0, -rz, ry)."""
    rx = px - ax
    ry = py - ay
    rz = pz - az
    n = math.sqrt(rx * rx + ry * ry + rz * rz)
    den = n * (ry * ry + rz * rz + rc2)
    if den < 1e-24:
        return 0.0, 0.0, 0.0
    f = (n + rx) / den
    return 0.0, -rz * f, ry * f


@njit(cache=True, error_model='numpy', inline='always')
def _horseshoe(px: float, py: float, pz: float, a: FArr, b: FArr, ta: FArr, tb: FArr,
               pa: FArr, pb: FArr, j: int, ib: float, zs: float, rc2: float
               ) -> tuple[float, float, float]:
    """Velocity at P of unit horseshoe j, times 4 pi: +inf -> pa -> ta -> a -> b -> tb -> pb
    -> +inf (the bound leg a-b, the chordwise legs to the trailing edge ta, tb, the wake legs
    deflected by the downwash to pa, pb, then parallel to the free stream).

    x coordinates are multiplied by ``ib`` (Prandtl-Glauert stretch), z by ``zs`` (+1, or
    -1 for the image)."""
    ax, ay, az = a[j, 0] * ib, a[j, 1], a[j, 2] * zs
    bx, by, bz = b[j, 0] * ib, b[j, 1], b[j, 2] * zs
    tax, tay, taz = ta[j, 0] * ib, ta[j, 1], ta[j, 2] * zs
    tbx, tby, tbz = tb[j, 0] * ib, tb[j, 1], tb[j, 2] * zs
    pax, pay, paz = pa[j, 0] * ib, pa[j, 1], pa[j, 2] * zs
    pbx, pby, pbz = pb[j, 0] * ib, pb[j, 1], pb[j, 2] * zs
    u, v, w = _segment(px, py, pz, ax, ay, az, bx, by, bz, rc2)
    u1, v1, w1 = _segment(px, py, pz, tax, tay, taz, ax, ay, az, rc2)
    u2, v2, w2 = _segment(px, py, pz, bx, by, bz, tbx, tby, tbz, rc2)
    u3, v3, w3 = _segment(px, py, pz, pax, pay, paz, tax, tay, taz, rc2)
    u4, v4, w4 = _segment(px, py, pz, tbx, tby, tbz, pbx, pby, pbz, rc2)
    u5, v5, w5 = _trailing(px, py, pz, pbx, pby, pbz, rc2)
    u6, v6, w6 = _trailing(px, py, pz, pax, pay, paz, rc2)
    return (u + u1 + u2 + u3 + u4 + u5 - u6, v + v1 + v2 + v3 + v4 + v5 - v6,
            w + w1 + w2 + w3 + w4 + w5 - w6)


@njit(cache=True, error_model='numpy')
def influence(points: FArr, point_surface: IArr, a: FArr, b: FArr, ta: FArr, tb: FArr,
              pa: FArr, pb: FArr, vortex_surface: IArr, core_m: FArr, ground: bool,
              beta_pg: float) -> FArr:
    """Velocity at each point induced by each unit-strength horseshoe (and its image).

    Args:
        points: (M, 3) solver-frame points; point_surface (M,) their surface (-1: none).
        a, b: (N, 3) bound-leg ends; ta, tb (N, 3) the trailing-edge points the legs pass;
            pa, pb (N, 3) the ends of the deflected wake segments; vortex_surface (N,) the
            surface of each horseshoe; core_m (N,) its cross-surface core radius.
        ground: add the images in z = 0 (strength -1).
        beta_pg: Prandtl-Glauert factor sqrt(1 - M^2).
    Returns:
        (3, M, N) velocity components per unit circulation.
    """
    m = points.shape[0]
    n = a.shape[0]
    out = np.zeros((3, m, n))
    ib = 1.0 / beta_pg
    for i in range(m):
        px = points[i, 0] * ib
        py = points[i, 1]
        pz = points[i, 2]
        for j in range(n):
            rc2 = 0.0 if point_surface[i] == vortex_surface[j] else core_m[j] * core_m[j]
            u, v, w = _horseshoe(px, py, pz, a, b, ta, tb, pa, pb, j, ib, 1.0, rc2)
            if ground:
                rci = core_m[j] * core_m[j]
                ui, vi, wi = _horseshoe(px, py, pz, a, b, ta, tb, pa, pb, j, ib, -1.0, rci)
                u -= ui
                v -= vi
                w -= wi
            out[0, i, j] = u * ib * INV4PI
            out[1, i, j] = v * INV4PI
            out[2, i, j] = w * INV4PI
    return out


@njit(cache=True, error_model='numpy')
def trefftz_matrix(a: FArr, b: FArr, vortex_surface: IArr, core_m: FArr,
                   ground: bool) -> FArr:
    """Induced-drag quadratic form G (N, N): D / (rho V^2) ... = Gamma^T G Gamma with rho=V=1.

    The wake far downstream is a set of 2-D point vortices at the trailing-leg positions
    (+Gamma at B, -Gamma at A, images mirrored with the opposite sign); the drag is
    ``-1/2 sum_i Gamma_i (v_i . N_i)`` with v_i the velocity at the middle of wake strip i
    and N_i = (-dz_i, dy_i) its normal scaled by the strip length.
    """
    n = a.shape[0]
    g = np.zeros((n, n))
    for i in range(n):
        my = 0.5 * (a[i, 1] + b[i, 1])
        mz = 0.5 * (a[i, 2] + b[i, 2])
        dy = b[i, 1] - a[i, 1]
        dz = b[i, 2] - a[i, 2]
        for j in range(n):
            rc2 = 0.0 if vortex_surface[i] == vortex_surface[j] else core_m[j] * core_m[j]
            vy = 0.0
            vz = 0.0
            for k in range(4 if ground else 2):
                if k == 0:
                    y0, z0, s, c2 = b[j, 1], b[j, 2], 1.0, rc2
                elif k == 1:
                    y0, z0, s, c2 = a[j, 1], a[j, 2], -1.0, rc2
                elif k == 2:
                    y0, z0, s, c2 = b[j, 1], -b[j, 2], -1.0, core_m[j] * core_m[j]
                else:
                    y0, z0, s, c2 = a[j, 1], -a[j, 2], 1.0, core_m[j] * core_m[j]
                ry = my - y0
                rz = mz - z0
                den = ry * ry + rz * rz + c2
                if den > 1e-24:
                    vy += -s * rz / den * INV2PI
                    vz += s * ry / den * INV2PI
            g[i, j] = -0.5 * (-vy * dz + vz * dy)
    return g


def _apply(w: FArr, gam: FArr) -> FArr:
    """Induced velocities (M, 3) of circulations ``gam`` from an influence array (3, M, N)."""
    return np.stack((w[0] @ gam, w[1] @ gam, w[2] @ gam), axis=1)


def _normal_wash(w: FArr, nrm: FArr) -> FArr:
    """Normal-velocity influence matrix (M, N) for the normals (M, 3)."""
    return np.asarray(w[0] * nrm[:, 0:1] + w[1] * nrm[:, 1:2] + w[2] * nrm[:, 2:3])


@dataclass(frozen=True)
class PointSolution:
    """One solve (one placement, Mach and flap setting), coefficients per unit dynamic
    pressure on the reference area (CL, CD, CY stability axes; Cl, Cm, Cn body axes about
    the moment reference point; CD is the Trefftz-plane induced drag)."""

    coefficients: FArr          # (6,)
    derivatives: FArr           # (6, len(PARAMS)) per rad / per unit nondimensional rate
    control_quadratic: FArr     # (6, 3) second-order control terms (elevator, aileron, rudder)
    cl_trefftz: float
    downwash_tail_rad: float    # wing-induced downwash angle at the tail (area mean)
    downwash_slope: float       # its derivative in alpha (free-stream rotation)
    tail_arm_m: float           # wing MAC quarter chord to tail MAC quarter chord, along x
    body_alpha_rad: FArr        # local flow angle on the body axis at the forward stations
    gamma: FArr                 # circulations of the base case (per unit V)
    valid: bool                 # every lattice point clears the ground


class LatticeSolver:
    """A geometry's lattice and the data every solve reuses."""

    def __init__(self, geom: Geometry, lattice: Lattice, tail_surface: str = '',
                 body_points_m: FArr | None = None, fin_sidewash_factor: float = 1.0
                 ) -> None:
        self.geom = geom
        self.lat = lattice
        self.wing = lattice.panels_of('wing')
        self.core_m = np.where(self.wing, geom.wake_core_fraction,
                               geom.junction_core_fraction) * lattice.width_m
        el = geom.control('elevator')
        tail = tail_surface or (el.surface if el is not None else '')
        self.tail = lattice.panels_of(tail) if tail in lattice.surface_names else \
            np.zeros(lattice.n, dtype=bool)
        self.tail_name = tail
        wing_mac, wing_le = mean_aerodynamic_chord(geom.surface('wing'))
        self.wing_ac_m = np.array([wing_le[0] + 0.25 * wing_mac, 0.0, wing_le[2]])
        if tail:
            tmac, tle = mean_aerodynamic_chord(geom.surface(tail))
            self.tail_ac_m = np.array([tle[0] + 0.25 * tmac, 0.0, tle[2]])
        else:
            self.tail_ac_m = self.wing_ac_m.copy()
        self.body_points_m = body_points_m if body_points_m is not None else np.zeros((0, 3))
        # tail dynamic-pressure ratio on the forces of the tail surfaces (not the wing's); in
        # sideslip the fins get the sidewash-and-dynamic-pressure factor instead
        self.force_weight = np.where(self.wing, 1.0, geom.tail_dynamic_pressure_ratio)
        vertical = np.zeros(lattice.n, dtype=bool)
        for k, surf in enumerate(geom.surfaces):
            if surf.vertical:
                vertical |= lattice.surface_id == k
        self.beta_weight = np.where(vertical, fin_sidewash_factor, self.force_weight)
        self.flap_gain = lattice.gains.get('flap', np.zeros(lattice.n))
        flap = geom.control('flap')
        self.flap_eff = (flap.effectiveness_deflection_rad, flap.effectiveness_factor) \
            if flap is not None else (np.array([0.0, 1.0]), np.array([1.0, 1.0]))

    def effective_flap(self, flap_rad: float) -> float:
        """Flap deflection the lattice sees: K'(|delta|) delta (large-deflection loss)."""
        d, k = self.flap_eff
        return float(np.interp(abs(flap_rad), d, k) * flap_rad)

    def place(self, alpha_rad: float, height_m: float | None, phi_rad: float = 0.0
              ) -> Placement:
        """Placement of this geometry."""
        return placement(self.geom, alpha_rad, height_m, phi_rad)

    def wake_points(self, pl: Placement, ta: FArr, tb: FArr, eps_rad: float, ground: bool
                    ) -> tuple[FArr, FArr]:
        """Ends of the deflected wake segments of the wing's legs.

        The wing's wake leaves the trailing edge inclined down by the downwash angle at the
        tail and turns parallel to the free stream behind the airplane (a one-step wake
        relaxation after Katzoff & Sweberg, NACA Report 738: the wake is displaced downward
        by the downwash, and near the ground it is kept above it); the legs of the other
        surfaces are not deflected (pa = ta, pb = tb)."""
        pa = ta.copy()
        pb = tb.copy()
        if eps_rad == 0.0 or not np.any(self.wing):
            return pa, pb
        x_end = float(np.max(pl.point(self.lat.corners_m.reshape(-1, 3))[:, 0]))
        for t, p in ((ta, pa), (tb, pb)):
            length = np.maximum(x_end - t[self.wing, 0], 0.0)
            drop = length * math.tan(eps_rad)
            if ground:
                drop = np.minimum(drop, 0.5 * t[self.wing, 2])
            p[self.wing, 0] = t[self.wing, 0] + length
            p[self.wing, 2] = t[self.wing, 2] - drop
        return pa, pb

    def solve(self, alpha_rad: float, height_m: float | None, mach: float,
              flaps_rad: tuple[float, ...] = (0.0,), phi_rad: float = 0.0,
              wake_relaxation: bool = True) -> list[PointSolution]:
        """Solve one placement at one Mach for several flap settings.

        With ``wake_relaxation`` a first solve with a flat wake gives the downwash at the
        tail, and the wing's wake is deflected by it for the final solve."""
        geom, lat = self.geom, self.lat
        pl = self.place(alpha_rad, height_m, phi_rad)
        ground = height_m is not None
        beta_pg = math.sqrt(1.0 - mach * mach)
        a = pl.point(lat.a_m)
        b = pl.point(lat.b_m)
        cp = pl.point(lat.control_m)
        mid = pl.point(lat.mid_m)
        n0 = pl.vector(lat.normal)
        ch = pl.vector(lat.chordwise)
        cg = pl.origin
        sid = lat.surface_id
        valid = True
        if ground:
            zmin = min(float(pl.point(lat.corners_m.reshape(-1, 3))[:, 2].min()),
                       float(cp[:, 2].min()))
            valid = zmin > geom.sweep.ground_clearance_m
        ta = pl.point(lat.ta_m)
        tb = pl.point(lat.tb_m)
        body = pl.point(self.body_points_m)
        no_surface = -np.ones(len(body), dtype=np.int64)
        l_vec = b - a
        q_s = 0.5 * geom.area_m2
        v_inf = np.array([1.0, 0.0, 0.0])
        n_par = len(PARAMS)
        # onset perturbations at control points and midpoints, per parameter
        dv_cp = np.zeros((lat.n, 3, n_par))
        dv_mid = np.zeros((lat.n, 3, n_par))
        dv_cp[:, 2, 0] = 1.0
        dv_mid[:, 2, 0] = 1.0
        dv_cp[:, 1, 1] = -1.0
        dv_mid[:, 1, 1] = -1.0
        rate_scale = (2.0 / geom.span_m, 2.0 / geom.chord_m, 2.0 / geom.span_m)
        for k in range(3):
            w_body_axis = np.zeros(3)
            w_body_axis[k] = rate_scale[k]
            w_s = pl.solver_from_body @ w_body_axis
            dv_cp[:, :, 2 + k] = -np.cross(w_s, cp - cg)
            dv_mid[:, :, 2 + k] = -np.cross(w_s, mid - cg)
        dv_cp[self.tail, 2, 5] = 1.0
        dv_mid[self.tail, 2, 5] = 1.0
        mac_arm = pl.point(self.tail_ac_m)[0] - pl.point(self.wing_ac_m)[0]
        w_flat = influence(cp, sid, a, b, ta, tb, ta, tb, sid, self.core_m, ground, beta_pg)
        out = []
        for flap in flaps_rad:
            theta = lat.theta0_rad + self.flap_gain * self.effective_flap(flap)
            c_t, s_t = np.cos(theta), np.sin(theta)
            nrm = n0 * c_t[:, None] + ch * s_t[:, None]
            tng = -n0 * s_t[:, None] + ch * c_t[:, None]
            pa, pb = ta, tb
            w_cp = w_flat
            if wake_relaxation and np.any(self.tail):
                gam0 = np.linalg.solve(_normal_wash(w_flat, nrm), -nrm @ v_inf)
                eps0 = self._tail_downwash(w_flat, nrm, gam0)
                pa, pb = self.wake_points(pl, ta, tb, eps0, ground)
                w_cp = influence(cp, sid, a, b, ta, tb, pa, pb, sid, self.core_m, ground,
                                 beta_pg)
            w_mid = influence(mid, sid, a, b, ta, tb, pa, pb, sid, self.core_m, ground,
                              beta_pg)
            g_tr = trefftz_matrix(pa, pb, sid, self.core_m, ground)
            w_body = influence(body, no_surface, a, b, ta, tb, pa, pb, sid, self.core_m,
                               ground, beta_pg) if len(body) else np.zeros((3, 0, lat.n))
            amat = _normal_wash(w_cp, nrm)
            lu = sla.lu_factor(amat)
            rhs = np.empty((lat.n, 1 + 6))
            rhs[:, 0] = -nrm @ v_inf
            for p in range(6):
                rhs[:, 1 + p] = -np.einsum('ik,ik->i', dv_cp[:, :, p], nrm)
            sol = sla.lu_solve(lu, rhs)
            gam = sol[:, 0]
            dgam = np.zeros((lat.n, n_par))
            dgam[:, :6] = sol[:, 1:]
            v_loc_cp = v_inf[None, :] + _apply(w_cp, gam)
            crhs = np.zeros((lat.n, 3))
            for k, name in enumerate(CONTROLS):
                g = lat.gains.get(name)
                if g is not None and np.any(g != 0.0):
                    crhs[:, k] = -g * np.einsum('ik,ik->i', v_loc_cp, tng)
            if np.any(crhs != 0.0):
                dgam[:, 6:] = sla.lu_solve(lu, crhs)
            out.append(self._loads(pl, gam, dgam, dv_mid, w_mid, g_tr, w_cp, w_body, nrm,
                                   l_vec, mid, cg, q_s, mac_arm, valid, pa, pb))
        return out

    def _tail_downwash(self, w_cp: FArr, nrm: FArr, gam: FArr) -> float:
        """Area-mean downwash angle the wing induces at the tail's control points."""
        wt = self.lat.area_m2[self.tail] / self.lat.area_m2[self.tail].sum()
        aw = _normal_wash(w_cp[:, self.tail][:, :, self.wing], nrm[self.tail])
        return -float(wt @ (aw @ gam[self.wing]))

    def _loads(self, pl: Placement, gam: FArr, dgam: FArr, dv_mid: FArr, w_mid: FArr,
               g_tr: FArr, w_cp: FArr, w_body: FArr, nrm: FArr, l_vec: FArr, mid: FArr,
               cg: FArr, q_s: float, mac_arm: float, valid: bool, ta_s: FArr, tb_s: FArr
               ) -> PointSolution:
        geom = self.geom
        v_inf = np.array([1.0, 0.0, 0.0])
        v_loc = v_inf[None, :] + _apply(w_mid, gam)
        eta = self.force_weight[:, None]
        f = eta * gam[:, None] * np.cross(v_loc, l_vec)
        arm = mid - cg
        dvi = np.stack([w_mid[k] @ dgam for k in range(3)], axis=1)
        eta_p = np.repeat(eta[:, :, None], dgam.shape[1], axis=2)
        eta_p[:, 0, PARAMS.index('beta')] = self.beta_weight
        df = eta_p * (
            dgam[:, None, :] * np.cross(v_loc, l_vec)[:, :, None]
            + gam[:, None, None] * np.cross(dv_mid + dvi, l_vec[:, :, None], axis=1))
        ref = np.array([geom.span_m, geom.chord_m, geom.span_m])
        body_from_solver = pl.solver_from_body.T

        def coefs(force: FArr, moment: FArr, cdi: FArr) -> FArr:
            mb = body_from_solver @ moment
            return np.concatenate(([force[2], 0.0, force[1]], mb / ref)) / q_s \
                + np.array([0.0, 1.0, 0.0, 0.0, 0.0, 0.0]) * cdi / q_s

        gsym = g_tr + g_tr.T
        c0 = coefs(f.sum(0), np.cross(arm, f).sum(0), gam @ g_tr @ gam)
        d = np.zeros((6, dgam.shape[1]))
        for p in range(dgam.shape[1]):
            d[:, p] = coefs(df[:, :, p].sum(0), np.cross(arm, df[:, :, p]).sum(0),
                            gam @ gsym @ dgam[:, p])
        quad = np.zeros((6, 3))
        for k in range(3):
            g1 = dgam[:, 6 + k]
            f2 = eta * g1[:, None] * np.cross(_apply(w_mid, g1), l_vec)
            quad[:, k] = coefs(f2.sum(0), np.cross(arm, f2).sum(0), g1 @ g_tr @ g1)
        # Trefftz-plane lift, for checks
        cl_tr = float(np.sum(gam * (tb_s[:, 1] - ta_s[:, 1]))) / q_s
        eps, deps = 0.0, 0.0
        if np.any(self.tail):
            eps = self._tail_downwash(w_cp, nrm, gam)
            deps = self._tail_downwash(w_cp, nrm, dgam[:, 0])
        body_alpha = np.zeros(w_body.shape[1])
        if w_body.shape[1]:
            vb = v_inf[None, :] + _apply(w_body, gam)
            fb = vb @ pl.solver_from_body      # flow velocity in body axes
            body_alpha = np.arctan2(-fb[:, 2], -fb[:, 0])
        return PointSolution(c0, d, quad, cl_tr, eps, deps, float(mac_arm), body_alpha,
                             gam.copy(), valid)
