"""The airplane geometry of the aero tool, as data (``config/aircraft/<name>_geometry.yaml``).

Geometry axes: x aft from the wing-root leading edge, y to the right wing, z up, metres (the
stations of the Navion Digital Datcom deck, pydatcom 0.2.5 ``test/data/Navion.dcm``,
converted to SI with the origin moved to the wing root). Angles in the file are in degrees
(``_deg`` keys) and are converted to rad once here.

The file holds the lifting surfaces (trapezoidal panels between sections, NACA 4-digit
camber lines, twist), the control surfaces (span range, hinge chord fraction, symmetric or
antisymmetric, the large-deflection effectiveness factor), the fuselage stations, the drag
and stall data of the classic corrections, the landing gear drag elements and the sweep
grids of the database. Every problem is a :class:`~terminal_sim_ros.core.errors.ConfigError`
naming the file and the key; unknown keys are refused.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from terminal_sim_ros.core.config import Section, load_versioned
from terminal_sim_ros.core.errors import ConfigError

SCHEMA_VERSION = 1
DEG = math.pi / 180.0
# database variables a control surface can drive (core/layout.py names without '_rad')
CONTROL_NAMES = ('flap', 'elevator', 'aileron', 'rudder')
FArr = npt.NDArray[np.float64]
Vec3 = tuple[float, float, float]


@dataclass(frozen=True)
class SurfaceSection:
    """One spanwise station of a lifting surface (right half, or the fin)."""

    leading_edge_m: Vec3
    chord_m: float
    twist_rad: float          # nose-up positive, applied to the normals (linear theory)


@dataclass(frozen=True)
class Surface:
    """A lifting surface: straight-tapered panels between sections.

    ``vertical`` surfaces (the fin) span in z and their normal is +y; the others span in y,
    normal up, and are mirrored to the left when ``mirror`` is set.
    """

    name: str
    vertical: bool
    mirror: bool
    sections: tuple[SurfaceSection, ...]
    camber_m: float           # NACA 4-digit maximum camber / chord (0 for a flat plate)
    camber_p: float           # its chordwise position / chord
    n_span: int               # spanwise panels per half
    n_chord: int
    spacing: str              # 'uniform' or 'cosine' (inside every span interval)
    thickness_ratio: float
    exposed_from_m: float     # span coordinate where the surface leaves the fuselage

    def span_coordinate(self, point: Vec3) -> float:
        """Projected span coordinate of a point: y (horizontal surfaces) or z - z_root."""
        if self.vertical:
            return point[2] - self.sections[0].leading_edge_m[2]
        return point[1]

    @property
    def span_m(self) -> float:
        """Projected span of one half (of the fin: its height)."""
        return self.span_coordinate(self.sections[-1].leading_edge_m)


@dataclass(frozen=True)
class ControlSurface:
    """A trailing-edge control: plain flap in the lattice (the normals aft of the hinge turn).

    Sign: positive deflection moves the trailing edge against the surface normal (down on
    horizontal surfaces, to the left on the fin). ``antisymmetric``: the left half turns
    the opposite way (ailerons: positive = right trailing edge down).
    """

    name: str
    surface: str
    span_start_m: float
    span_end_m: float
    hinge_chord_fraction: float
    antisymmetric: bool
    effectiveness_deflection_rad: FArr   # |deflection| breakpoints
    effectiveness_factor: FArr           # K' = effective / geometric deflection
    profile_drag_factor: float           # McCormick flap-drag factor (0.9)


@dataclass(frozen=True)
class Body:
    """Fuselage stations (Datcom $BODY, converted to geometry axes)."""

    x_m: FArr
    half_width_m: FArr
    z_upper_m: FArr
    z_lower_m: FArr
    crossflow_drag_coefficient: float     # Allen & Perkins c_dc
    crossflow_efficiency: float           # Allen & Perkins eta (finite length)
    side_force_interference: float        # Datcom 5.2.1.1 K_i
    interference_factor: float            # drag build-up Q

    @property
    def length_m(self) -> float:
        """Overall length."""
        return float(self.x_m[-1] - self.x_m[0])

    def area_m2(self) -> FArr:
        """Cross-section areas (elliptic sections)."""
        return math.pi * self.half_width_m * 0.5 * (self.z_upper_m - self.z_lower_m)

    def centerline_z_m(self) -> FArr:
        """Height of the body axis at each station."""
        return 0.5 * (self.z_upper_m + self.z_lower_m)


@dataclass(frozen=True)
class DragData:
    """Viscous drag data of the classic build-up."""

    component_interference: dict[str, float]   # surface name -> Q
    misc_drag_area_m2: float                   # cooling, leaks, excrescences
    profile_k: float                           # section polar: cd = cd_min + k (cl - cl_md)^2
    profile_cl_min_drag: float


@dataclass(frozen=True)
class GearElement:
    """A landing-gear drag element: count x frontal area x drag coefficient."""

    name: str
    count: int
    frontal_area_m2: float
    drag_coefficient: float


@dataclass(frozen=True)
class StallData:
    """Maximum lift and post-stall data."""

    section_cl_max: float
    cl_max_ratio: float
    section_cl_min: float
    flap_deflection_rad: FArr
    flap_section_delta_cl_max: FArr
    rounding_onset: float
    post_stall_lift: float
    post_stall_drag: float
    post_stall_cm: float


@dataclass(frozen=True)
class SweepGrid:
    """Breakpoints of the database."""

    alpha_rad: FArr            # lattice solves (and the derivative and control tables)
    alpha_static_rad: FArr     # breakpoints of the static CL, CD, Cm tables (stall, post-stall)
    flap_rad: FArr
    hb: FArr                   # ground heights (h/b); free air is added as hb_free_air
    hb_free_air: float
    mach: FArr
    deflection_rad: FArr       # control deflection breakpoints
    ground_clearance_m: float  # a lattice point closer to the ground than this is invalid


@dataclass(frozen=True)
class Geometry:
    """A validated airplane geometry for the aero tool."""

    name: str
    description: str
    source: str
    area_m2: float
    span_m: float
    chord_m: float
    moment_reference_m: Vec3          # geometry axes
    ground_effect_reference_m: Vec3   # geometry axes
    surfaces: tuple[Surface, ...]
    controls: tuple[ControlSurface, ...]
    body: Body
    drag: DragData
    gear: tuple[GearElement, ...]
    gear_interference: float
    stall: StallData
    sweep: SweepGrid
    wake_core_fraction: float
    tail_dynamic_pressure_ratio: float = 1.0
    junction_core_fraction: float = 0.25

    def surface(self, name: str) -> Surface:
        """The surface of that name."""
        for s in self.surfaces:
            if s.name == name:
                return s
        raise KeyError(name)

    def control(self, name: str) -> ControlSurface | None:
        """The control of that name, or None."""
        for c in self.controls:
            if c.name == name:
                return c
        return None


def mean_aerodynamic_chord(surface: Surface) -> tuple[float, Vec3]:
    """MAC length and its leading-edge point (right half) of a piecewise-trapezoidal surface."""
    area = 0.0
    c2 = 0.0
    xle = np.zeros(3)
    secs = surface.sections
    for s0, s1 in zip(secs[:-1], secs[1:]):
        y0 = surface.span_coordinate(s0.leading_edge_m)
        y1 = surface.span_coordinate(s1.leading_edge_m)
        ts = np.linspace(0.0, 1.0, 201)
        c = s0.chord_m + (s1.chord_m - s0.chord_m) * ts
        le = np.array(s0.leading_edge_m)[None, :] + np.outer(
            ts, np.subtract(s1.leading_edge_m, s0.leading_edge_m))
        dy = y1 - y0
        area += float(np.trapezoid(c, dx=dy / 200.0))
        c2 += float(np.trapezoid(c * c, dx=dy / 200.0))
        xle += np.trapezoid(c[:, None] * le, dx=dy / 200.0, axis=0)
    mac = c2 / area
    return mac, (float(xle[0] / area), float(xle[1] / area), float(xle[2] / area))


def planform_area_m2(surface: Surface) -> float:
    """Projected area of the whole surface (both halves when mirrored)."""
    a = 0.0
    for s0, s1 in zip(surface.sections[:-1], surface.sections[1:]):
        dy = surface.span_coordinate(s1.leading_edge_m) - surface.span_coordinate(
            s0.leading_edge_m)
        a += 0.5 * (s0.chord_m + s1.chord_m) * dy
    return a * (2.0 if surface.mirror else 1.0)


def chord_at(surface: Surface, span_m: float) -> float:
    """Local chord at a span coordinate."""
    ys = [surface.span_coordinate(s.leading_edge_m) for s in surface.sections]
    cs = [s.chord_m for s in surface.sections]
    return float(np.interp(span_m, ys, cs))


def area_between(surface: Surface, y0: float, y1: float) -> float:
    """Planform area of one half between two span coordinates."""
    ys = np.linspace(y0, y1, 201)
    return float(np.trapezoid([chord_at(surface, y) for y in ys], ys))


# --- loading --------------------------------------------------------------------------------

def _vec3(sec: Section, key: str) -> Vec3:
    v = sec.get_vector(key, 3)
    return (float(v[0]), float(v[1]), float(v[2]))


def _increasing(sec: Section, key: str, default: object = None, *, min_len: int = 1) -> FArr:
    v = sec.get_vector(key) if default is None else sec.get_vector(key, None, default)
    if len(v) < min_len:
        raise sec.error(key, f'needs at least {min_len} values')
    if np.any(np.diff(v) <= 0.0):
        raise sec.error(key, 'must be strictly increasing')
    return v


def _read_surface(name: str, sec: Section) -> Surface:
    vertical = sec.get_bool('vertical', False)
    mirror = sec.get_bool('mirror', not vertical)
    if vertical and mirror:
        raise sec.error('mirror', 'a vertical surface is not mirrored')
    secs = []
    for s in sec.sections('sections'):
        secs.append(SurfaceSection(_vec3(s, 'leading_edge_m'),
                                   s.get_float('chord_m', positive=True),
                                   s.get_float('twist_deg', 0.0, min_value=-20.0,
                                               max_value=20.0) * DEG))
        s.done()
    if len(secs) < 2:
        raise sec.error('sections', 'a surface needs at least two sections')
    camber = sec.get_str('camber', 'flat')
    if camber == 'flat':
        cm, cp = 0.0, 0.5
    elif len(camber) == 8 and camber.startswith('naca') and camber[4:].isdigit():
        cm, cp = int(camber[4]) / 100.0, int(camber[5]) / 10.0
        if cm > 0.0 and not 0.0 < cp < 1.0:
            raise sec.error('camber', 'NACA 4-digit camber position must be 1..9')
    else:
        raise sec.error('camber', f"expected 'flat' or 'nacaXXXX', got {camber!r}")
    panels = sec.get_section('panels')
    n_span = panels.get_int('spanwise', min_value=1, max_value=200)
    n_chord = panels.get_int('chordwise', min_value=1, max_value=40)
    spacing = panels.get_str('spacing', 'uniform', choices=('uniform', 'cosine'))
    panels.done()
    surf = Surface(name, vertical, mirror, tuple(secs), cm, cp, n_span, n_chord, spacing,
                   sec.get_float('thickness_ratio', positive=True, max_value=0.5),
                   sec.get_float('exposed_from_m', 0.0, min_value=0.0))
    ys = [surf.span_coordinate(s.leading_edge_m) for s in secs]
    if ys[0] != 0.0 and not vertical:
        raise sec.error('sections[0].leading_edge_m', 'the root section must be at y = 0')
    if np.any(np.diff(ys) <= 0.0):
        raise sec.error('sections', 'span coordinates (y, or z for the fin) must increase')
    sec.done()
    return surf


def _read_control(name: str, sec: Section, surfaces: dict[str, Surface]) -> ControlSurface:
    if name not in CONTROL_NAMES:
        raise sec.error('', f'unknown control {name!r}; expected one of '
                        f'{", ".join(CONTROL_NAMES)}')
    surface = sec.get_str('surface', choices=tuple(surfaces))
    span = sec.get_vector('span_m', 2)
    surf = surfaces[surface]
    if not 0.0 <= span[0] < span[1] <= surf.span_m + 1e-9:
        raise sec.error('span_m', f'must satisfy 0 <= start < end <= {surf.span_m:.4g} (the '
                        'surface span)')
    hinge = sec.get_float('hinge_chord_fraction', min_value=0.05, max_value=0.95)
    anti = sec.get_bool('antisymmetric', False)
    if anti and not surf.mirror:
        raise sec.error('antisymmetric', 'only a mirrored surface has two halves')
    eff = sec.get_section('effectiveness')
    d = _increasing(eff, 'deflection_deg', min_len=2) * DEG
    k = eff.get_vector('factor', len(d))
    if d[0] != 0.0:
        raise eff.error('deflection_deg', 'must start at 0')
    if np.any(k <= 0.0) or np.any(k > 1.0):
        raise eff.error('factor', 'factors must be in (0, 1]')
    eff.done()
    drag_factor = sec.get_float('profile_drag_factor', 0.9, min_value=0.0)
    sec.done()
    return ControlSurface(name, surface, float(span[0]), float(span[1]), hinge, anti, d, k,
                          drag_factor)


def _read_body(sec: Section) -> Body:
    st = sec.get_section('stations')
    x = _increasing(st, 'x_m', min_len=3)
    hw = st.get_vector('half_width_m', len(x))
    zu = st.get_vector('z_upper_m', len(x))
    zl = st.get_vector('z_lower_m', len(x))
    st.done()
    if np.any(hw < 0.0) or np.any(zu < zl):
        raise sec.error('stations', 'half widths must be >= 0 and z_upper >= z_lower')
    body = Body(x, hw, zu, zl,
                sec.get_float('crossflow_drag_coefficient', positive=True),
                sec.get_float('crossflow_efficiency', positive=True, max_value=1.0),
                sec.get_float('side_force_interference', positive=True),
                sec.get_float('interference_factor', 1.0, positive=True))
    sec.done()
    return body


def _read_drag(sec: Section, surfaces: dict[str, Surface]) -> DragData:
    q_sec = sec.get_section('interference')
    q = {n: q_sec.get_float(n, 1.0, positive=True) for n in surfaces}
    q_sec.done()
    prof = sec.get_section('profile_drag_due_to_lift')
    d = DragData(q, sec.get_float('misc_drag_area_m2', 0.0, min_value=0.0),
                 prof.get_float('k', min_value=0.0), prof.get_float('cl_min_drag'))
    prof.done()
    sec.done()
    return d


def _read_gear(sec: Section) -> tuple[tuple[GearElement, ...], float]:
    elements = []
    for e in sec.sections('elements'):
        elements.append(GearElement(e.get_str('name'), e.get_int('count', 1, min_value=1),
                                    e.get_float('frontal_area_m2', positive=True),
                                    e.get_float('drag_coefficient', positive=True)))
        e.done()
    q = sec.get_float('interference_factor', 1.0, positive=True)
    sec.done()
    return tuple(elements), q


def _read_stall(sec: Section) -> StallData:
    flap = sec.get_section('flap_delta_cl_max')
    fd = _increasing(flap, 'flap_deg', min_len=2) * DEG
    dcl = flap.get_vector('section_delta_cl_max', len(fd))
    flap.done()
    post = sec.get_section('post_stall')
    out = StallData(sec.get_float('section_cl_max', positive=True),
                    sec.get_float('cl_max_ratio', positive=True, max_value=1.2),
                    sec.get_float('section_cl_min', max_value=0.0),
                    fd, dcl,
                    sec.get_float('rounding_onset', 0.85, min_value=0.5, max_value=0.99),
                    post.get_float('lift_amplitude', positive=True),
                    post.get_float('drag_amplitude', positive=True),
                    post.get_float('cm_increment'))
    post.done()
    sec.done()
    return out


def _read_sweep(sec: Section) -> SweepGrid:
    alpha = _increasing(sec, 'alpha_deg', min_len=2) * DEG
    static = _increasing(sec, 'alpha_static_deg', min_len=2) * DEG
    flap = _increasing(sec, 'flap_deg', [0.0]) * DEG
    hb = _increasing(sec, 'hb', min_len=1)
    if np.any(hb <= 0.0):
        raise sec.error('hb', 'heights must be positive')
    free = sec.get_float('hb_free_air', 10.0, positive=True)
    if free <= hb[-1]:
        raise sec.error('hb_free_air', 'must exceed the largest ground height')
    mach = _increasing(sec, 'mach', [0.1])
    if np.any(mach < 0.0) or np.any(mach >= 0.7):
        raise sec.error('mach', 'the Prandtl-Glauert lattice is for 0 <= Mach < 0.7')
    defl = _increasing(sec, 'deflection_deg', min_len=3) * DEG
    if 0.0 not in defl:
        raise sec.error('deflection_deg', 'must contain 0')
    out = SweepGrid(alpha, static, flap, hb, free, mach, defl,
                    sec.get_float('ground_clearance_m', 0.05, min_value=0.0))
    sec.done()
    return out


def load_geometry(path: str | Path) -> Geometry:
    """Read and validate a geometry file."""
    sec = load_versioned(path, SCHEMA_VERSION)
    name = sec.get_str('name')
    description = sec.get_str('description', '')
    surf_sec = sec.get_section('surfaces')
    surfaces: dict[str, Surface] = {}
    for sname in list(surf_sec.keys()):
        surfaces[str(sname)] = _read_surface(str(sname), surf_sec.get_section(str(sname)))
    surf_sec.done()
    if 'wing' not in surfaces:
        raise sec.error('surfaces', "a surface named 'wing' is required")
    ref = sec.get_section('reference')
    area = ref.get_float('area_m2', positive=True)
    span = ref.get_float('span_m', positive=True)
    chord = ref.get_float('chord_m', positive=True)
    mac, mac_le = mean_aerodynamic_chord(surfaces['wing'])
    mrp_sec = ref.get_section('moment_reference')
    frac = mrp_sec.get_float('mac_fraction', min_value=-1.0, max_value=2.0)
    z_mrp = mrp_sec.get_float('z_m')
    mrp_sec.done()
    mrp = (mac_le[0] + frac * mac, 0.0, z_mrp)
    # ground-effect reference: the MAC quarter-chord station, on the centre line, in the
    # plane of the wing-root chord (the classic database's point)
    root_le = surfaces['wing'].sections[0].leading_edge_m
    ge_ref = (mac_le[0] + 0.25 * mac, 0.0, root_le[2])
    ref.done()
    ctl_sec = sec.get_section('controls', {})
    controls = tuple(_read_control(str(n), ctl_sec.get_section(str(n)), surfaces)
                     for n in list(ctl_sec.keys()))
    ctl_sec.done()
    body = _read_body(sec.get_section('body'))
    drag = _read_drag(sec.get_section('drag'), surfaces)
    gear, gear_q = _read_gear(sec.get_section('gear'))
    stall = _read_stall(sec.get_section('stall'))
    sweep = _read_sweep(sec.get_section('sweep'))
    num = sec.get_section('numerics', {})
    core = num.get_float('wake_core_fraction', 1.0, min_value=0.0, max_value=10.0)
    junction = num.get_float('junction_core_fraction', 0.25, min_value=0.0, max_value=10.0)
    num.done()
    eta = sec.get_float('tail_dynamic_pressure_ratio', 1.0, positive=True, max_value=1.5)
    sec.done()
    if 'flap' not in [c.name for c in controls] and np.any(sweep.flap_rad != 0.0):
        raise ConfigError(str(path), 'sweep.flap_deg', 'flap settings given but no flap')
    return Geometry(name, description, str(path), area, span, chord, mrp, ge_ref,
                    tuple(surfaces.values()), controls, body, drag, gear, gear_q, stall,
                    sweep, core, eta, junction)


def resolve_geometry(name: str | Path) -> Path:
    """A geometry file by path, or by the airplane name of a shipped one."""
    from terminal_sim_ros.core.aircraft import config_dirs
    p = Path(name)
    if p.is_file():
        return p
    for base in config_dirs():
        for cand in (base / 'aircraft' / f'{p.name}_geometry.yaml',
                     base / 'aircraft' / p.name):
            if cand.is_file():
                return cand
    raise ConfigError(str(name), '', 'no such geometry file (looked in the working directory '
                      'and the shipped config/aircraft)')
