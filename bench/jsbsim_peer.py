"""JSBSim peer for the terminal_sim_ros benchmarks (Ryan Navion = JSBSim's ``L17``).

This module is the *peer* side of the benchmarks: it runs the same kinds of
jobs as our simulator (step cost in the air and on the ground, a fixed-control
landing, piloted landings to a full stop, a batch of landings on 1..N
processes) with JSBSim's Python module, so the two can be timed side by side on
the same machine.  It deliberately imports nothing from ``terminal_sim_ros``:
only ``jsbsim`` and the standard library.

JSBSim specifics handled here:

* **Flap property typo (1.3.3).**  ``L17.xml`` normalises ``fcs/flaps-pos-deg``
  while the flap kinematic writes ``fcs/flap-pos-deg``; an unmodified model
  fails in ``run_ic()``.  :func:`make_l17` copies the shipped XML into a
  temporary directory at run time, fixes the name there, loads it, and deletes
  the copy.  Nothing from JSBSim is written into this repository.
* **IC wind sign.**  ``FGInitialCondition`` stores its wind as (air - ground)
  velocity, while ``FGWinds`` uses v_air = v_ground - wind; ``run_ic()`` and the
  trim copy the IC's number over unchanged, so the sign flips at the hand-over.
  :func:`init_approach` therefore enters the wind through the IC with the
  opposite direction, sets the *ground* velocity (NED) explicitly with the crab
  heading, and checks after the trim that airspeed, sideslip and ground track
  are what was asked.  (The IC's own getters are then wrong, e.g. ``ic/beta-deg``
  reads -2 x the crab angle; only the FDM state after ``run_ic()`` counts.)
* **Flaps at the IC.**  The flap kinematic starts at 0 deg and takes 7 s to
  reach 30 deg; the trim sets it to the commanded position in one step.  The
  code asserts the flap angle after the trim.
* **Fuel.**  L17 carries 2 x 10 lb of fuel; a reused FDM burns through it in
  ~55 landings, then the engine starves and the trim fails ("udot doesn't
  appear to be trimmable").  Every IC refuels to the loaded contents, which
  also keeps the mass identical from landing to landing.
* **Console.**  A quiet JSBSim logger hides the banner; ``FGTrim`` still
  prints its "Sorry, ... doesn't appear to be trimmable" notes to stdout when
  a trim mode fails (the full trim is tried first, then the longitudinal one).

Conventions: SI in and out (m, m/s, N, s, deg for angles in the API).  The
runway is flat at elevation 0, heading 000 (x = north), threshold at latitude
0, longitude 0, 30 m wide, :data:`RUNWAY_LENGTH_M` long; x is the distance past
the threshold along the centreline and y the offset to the right (east).
Heights in the API (``height_m``) are CG heights above the runway.  Gear forces
are the per-gear body-axis forces (``FGLGear.get_body_{x,y,z}_force``); "vertical"
means -Fz_body (positive pushing the aircraft up).

Run ``python bench/jsbsim_peer.py`` for the benchmark table (``--help`` for
options), ``python bench/jsbsim_smoke.py`` for a quick functional check.
"""

from __future__ import annotations

import argparse
import datetime as _dt
import math
import multiprocessing as mp
import os
import platform
import random
import shutil
import statistics
import tempfile
import time
from collections.abc import Callable, Sequence
from typing import Any

import jsbsim

__all__ = [
    "APPROACH_AIRSPEED_MPS",
    "PILOTED_AIRSPEED_MPS",
    "RUNWAY_LENGTH_M",
    "AIM_POINT_M",
    "make_l17",
    "init_approach",
    "init_on_ground_at_rest",
    "step_cost_us",
    "fixed_control_landing",
    "piloted_landing",
    "landing_batch",
]

# --- units and constants ---------------------------------------------------
FT = 0.3048  #: m per ft
LBF = 4.4482216152605  #: N per lbf
_M_MERIDIAN_LAT0 = 6378137.0 * (1.0 - 0.00669437999014)  # WGS-84 meridian radius at lat 0, m
_R_PRIME_LAT0 = 6378137.0  # WGS-84 prime-vertical radius at lat 0, m

#: Approach airspeed (true, m/s) of :func:`fixed_control_landing`: the L17 trims with 30 deg
#: flaps at -1 deg and -3 deg from 30 m/s upward (alpha 11.9 deg there; no trim
#: at 29 m/s), and at 33 m/s it flies at alpha 7.8 deg, about 1.1 x the
#: lowest trimmable speed.
APPROACH_AIRSPEED_MPS = 33.0
#: Reference approach speed of the piloted landings, m/s (about 1.2 x the
#: lowest trimmable speed).  From 33 m/s the L17 reaches its CLmax (alpha
#: ~12-13 deg, table peak 13.2 deg) in the idle-power flare and cannot arrest
#: the sink below ~1.1 m/s; from 35 m/s the same flare lands at 0.3-0.4 m/s.
PILOTED_AIRSPEED_MPS = 35.0
#: Runway length used for the "on the runway" checks, m (the JSBSim ground is
#: an endless flat plane; this is bookkeeping only).
RUNWAY_LENGTH_M = 1500.0
RUNWAY_HALF_WIDTH_M = 15.0
#: Where the initial flight path (CG line) meets the runway, m past threshold.
AIM_POINT_M = 300.0

_GEAR_NAMES = ("nose", "left", "right")


# --- model loading -----------------------------------------------------------
def _quiet_logger() -> None:
    """Drop JSBSim log records below ERROR (the start-up banner and notes).

    The logger is thread-local in JSBSim; failures still raise Python
    exceptions.  FGTrim's failure notes bypass the logger (stdout).
    """
    logger = jsbsim.DefaultLogger()
    logger.set_min_level(jsbsim.LogLevel.ERROR)
    jsbsim.set_logger(logger)


def make_l17(rate_hz: float, *, flaps_fixed: bool = True) -> jsbsim.FGFDMExec:
    """Build an FDM with JSBSim's L17 (Navion) loaded, ready for an IC.

    Parameters
    ----------
    rate_hz:
        Integration rate; ``dt = 1 / rate_hz``.
    flaps_fixed:
        True (default): load a temporary copy of ``aircraft/L17/L17.xml`` in
        which the 1.3.3 typo ``fcs/flaps-pos-deg`` is corrected to
        ``fcs/flap-pos-deg``, so the flaps act on lift and drag (workaround
        b).  False: load the shipped file unchanged and define
        the misspelt property before ``run_ic()`` (workaround a): the model then
        runs but its flaps have no aerodynamic effect.

    The returned FDM has output disabled and the gear commanded down
    (``gear/gear-cmd-norm`` = 1).  The temporary copy is deleted once the model
    is loaded (the engine and propeller files come from the package root).
    """
    if not rate_hz > 0.0:
        raise ValueError(f"rate_hz must be > 0, got {rate_hz!r}")
    _quiet_logger()
    root = jsbsim.get_default_root_dir()
    src_path = os.path.join(root, "aircraft", "L17", "L17.xml")
    with open(src_path, encoding="utf-8") as f:
        xml = f.read()
    fdm = jsbsim.FGFDMExec(None)
    fdm.set_debug_level(0)
    if flaps_fixed:
        if xml.count("fcs/flaps-pos-deg") != 1:
            raise RuntimeError(
                f"{src_path}: expected exactly one 'fcs/flaps-pos-deg' (the 1.3.3 typo); "
                "the shipped L17 has changed, revisit make_l17()")
        tmp = tempfile.mkdtemp(prefix="jsbsim_l17_")
        try:
            os.makedirs(os.path.join(tmp, "L17"))
            with open(os.path.join(tmp, "L17", "L17.xml"), "w", encoding="utf-8") as f:
                f.write(xml.replace("fcs/flaps-pos-deg", "fcs/flap-pos-deg"))
            fdm.set_aircraft_path(tmp)
            ok = fdm.load_model("L17")
        finally:
            shutil.rmtree(tmp, ignore_errors=True)
    else:
        ok = fdm.load_model("L17")
        # Workaround (a): create the property the normaliser reads.
        fdm["fcs/flaps-pos-deg"] = 0.0
    if not ok:
        raise RuntimeError("JSBSim could not load aircraft L17")
    fdm.disable_output()
    fdm.set_dt(1.0 / rate_hz)
    fdm["gear/gear-cmd-norm"] = 1.0
    # Remember the loaded fuel: L17 carries only 2 x 10 lb, which a reused FDM
    # burns through in ~55 landings (the engine then starves and the trim
    # fails).  _reset_controls() refuels from these on every IC.
    pm = fdm.get_property_manager()
    i = 0
    while pm.hasNode(f"propulsion/tank[{i}]/contents-lbs"):
        fdm[f"peer/tank[{i}]/initial-contents-lbs"] = fdm[f"propulsion/tank[{i}]/contents-lbs"]
        i += 1
    fdm["peer/n-tanks"] = float(i)
    return fdm


# --- initial conditions ------------------------------------------------------
def _set_position(fdm: jsbsim.FGFDMExec, x_m: float, y_m: float) -> None:
    fdm["ic/lat-geod-deg"] = math.degrees(x_m / _M_MERIDIAN_LAT0)
    fdm["ic/long-gc-deg"] = math.degrees(y_m / _R_PRIME_LAT0)


def _runway_xy(fdm: jsbsim.FGFDMExec) -> tuple[float, float]:
    return (fdm["position/lat-geod-rad"] * _M_MERIDIAN_LAT0,
            fdm["position/long-gc-rad"] * _R_PRIME_LAT0)


def _reset_controls(fdm: jsbsim.FGFDMExec) -> None:
    for p in ("fcs/elevator-cmd-norm", "fcs/aileron-cmd-norm", "fcs/rudder-cmd-norm",
              "fcs/pitch-trim-cmd-norm", "fcs/roll-trim-cmd-norm", "fcs/yaw-trim-cmd-norm",
              "fcs/steer-cmd-norm", "fcs/left-brake-cmd-norm", "fcs/right-brake-cmd-norm",
              "fcs/center-brake-cmd-norm", "fcs/throttle-cmd-norm", "fcs/speedbrake-cmd-norm",
              "ic/p-rad_sec", "ic/q-rad_sec", "ic/r-rad_sec", "ic/phi-deg", "ic/beta-deg"):
        fdm[p] = 0.0
    fdm["fcs/mixture-cmd-norm"] = 1.0
    fdm["gear/gear-cmd-norm"] = 1.0
    for i in range(int(fdm["peer/n-tanks"])):
        fdm[f"propulsion/tank[{i}]/contents-lbs"] = fdm[f"peer/tank[{i}]/initial-contents-lbs"]


def _init_approach(fdm: jsbsim.FGFDMExec, *, height_m: float, airspeed_mps: float,
                   gamma_deg: float, flap_deg: float, crosswind_mps: float = 0.0,
                   y0_m: float = 0.0) -> dict[str, Any]:
    """:func:`init_approach`, returning what the trim did (see there)."""
    if not 0.0 <= flap_deg <= 30.0:
        raise ValueError(f"flap_deg must be within 0..30, got {flap_deg!r}")
    if not height_m > 0.0 or not airspeed_mps > 0.0:
        raise ValueError("height_m and airspeed_mps must be > 0")
    if abs(crosswind_mps) >= airspeed_mps:
        raise ValueError("crosswind must be smaller than the airspeed")
    g = math.radians(gamma_deg)
    # Ground-referenced flight path along the runway (track 000).  The
    # crosswind is from the right (east) when positive: physical wind blows
    # towards the west, wind_east = -crosswind.  With zero sideslip the air
    # velocity is v_ground - wind = (vn, +crosswind, vd), so the nose is
    # crabbed right by atan(crosswind / vn).
    v_ground = math.sqrt(airspeed_mps ** 2 - crosswind_mps ** 2)
    vn, vd = v_ground * math.cos(g), -v_ground * math.sin(g)
    crab_deg = math.degrees(math.atan2(crosswind_mps, vn))
    x0 = AIM_POINT_M - height_m / math.tan(-g) if gamma_deg < -0.05 else 0.0

    _reset_controls(fdm)
    fdm["ic/terrain-elevation-ft"] = 0.0
    _set_position(fdm, x0, y0_m)
    fdm["ic/h-agl-ft"] = height_m / FT
    fdm["ic/psi-true-deg"] = crab_deg
    fdm["ic/vn-fps"] = vn / FT
    fdm["ic/ve-fps"] = 0.0
    fdm["ic/vd-fps"] = vd / FT
    # IC-wind sign gotcha: the number the IC holds is handed
    # to FGWinds unchanged but read with the opposite sign.  We want the
    # physical wind to blow towards 270 (from 090), so we give the IC the
    # direction 270 ("from 270" in its own convention), i.e. the IC stores
    # vw-east = -crosswind, which FGWinds then uses as wind-east = -crosswind.
    fdm["ic/vw-mag-fps"] = abs(crosswind_mps) / FT
    fdm["ic/vw-dir-deg"] = 270.0 if crosswind_mps >= 0.0 else 90.0
    fdm["fcs/flap-cmd-norm"] = flap_deg / 30.0
    fdm.get_propulsion().init_running(-1)
    fdm.run_ic()

    trim = None
    for mode, name in ((1, "full"), (0, "longitudinal")):
        try:
            fdm["simulation/do_simple_trim"] = mode
        except jsbsim.TrimFailureError:
            continue
        trim = name
        break
    if trim is None:
        raise RuntimeError(
            f"L17 does not trim at V={airspeed_mps} m/s, gamma={gamma_deg} deg, "
            f"flaps={flap_deg} deg, crosswind={crosswind_mps} m/s")

    vt = fdm["velocities/vt-fps"] * FT
    beta = fdm["aero/beta-deg"]
    v_east = fdm["velocities/v-east-fps"] * FT
    gam = fdm["flight-path/gamma-deg"]
    wind_e = fdm["atmosphere/wind-east-fps"] * FT
    flap = fdm["fcs/flap-pos-deg"]
    problems = []
    if abs(vt - airspeed_mps) > 0.05:
        problems.append(f"airspeed {vt:.3f} m/s")
    if trim == "full" and abs(beta) > 0.1:
        problems.append(f"sideslip {beta:.3f} deg")
    if abs(v_east) > 0.05:
        problems.append(f"east ground speed {v_east:.3f} m/s")
    if abs(gam - gamma_deg) > 0.1:
        problems.append(f"flight path {gam:.3f} deg")
    if abs(wind_e + crosswind_mps) > 0.01:
        problems.append(f"wind-east {wind_e:.3f} m/s (wanted {-crosswind_mps:.3f})")
    if abs(flap - flap_deg) > 0.01:
        problems.append(f"flaps {flap:.2f} deg")
    if problems:
        raise RuntimeError("JSBSim L17 IC/trim is not what was asked: " + ", ".join(problems))
    return {"trim": trim, "x0_m": x0, "crab_deg": crab_deg,
            "alpha_deg": fdm["aero/alpha-deg"], "theta_deg": fdm["attitude/theta-deg"],
            "throttle": fdm["fcs/throttle-cmd-norm"]}


def init_approach(fdm: jsbsim.FGFDMExec, *, height_m: float, airspeed_mps: float,
                  gamma_deg: float, flap_deg: float, crosswind_mps: float = 0.0) -> None:
    """Put the L17 on a trimmed straight approach to the runway.

    The CG is ``height_m`` above the runway, the true airspeed is
    ``airspeed_mps`` and the ground-referenced flight path is ``gamma_deg``
    (negative = descending) along the centreline, heading 000.  The start is
    placed so that the CG line meets the runway :data:`AIM_POINT_M` past the
    threshold (for |gamma| < 0.05 deg the start is over the threshold).
    ``crosswind_mps`` > 0 is a steady wind from the right (090); the aircraft
    is crabbed into it with zero sideslip so the ground track is 000.  Flaps
    are set to ``flap_deg`` (0..30).

    Trim: full (``do_simple_trim`` 1) if it converges, else longitudinal (0).
    The IC wind is entered with the flipped direction (module docstring); after
    the trim the function checks airspeed (+-0.05 m/s), sideslip (+-0.1 deg,
    full trim), east ground speed (+-0.05 m/s), flight path (+-0.1 deg), the
    resulting FGWinds wind and the flap angle, and raises ``RuntimeError`` if
    any is off or if neither trim converges.
    """
    _init_approach(fdm, height_m=height_m, airspeed_mps=airspeed_mps, gamma_deg=gamma_deg,
                   flap_deg=flap_deg, crosswind_mps=crosswind_mps)


def init_on_ground_at_rest(fdm: jsbsim.FGFDMExec) -> None:
    """Park the L17 on the runway centreline, 100 m past the threshold.

    Heading 000, calm air, engine running at idle (throttle 0), flaps up,
    brakes fully on.  The FDM is dropped from 1 cm above static gear contact
    and run for 3 s so it is at rest with all three wheels loaded when this
    returns (checked: ground speed < 0.01 m/s, all WOW).
    """
    _reset_controls(fdm)
    fdm["ic/terrain-elevation-ft"] = 0.0
    _set_position(fdm, 100.0, 0.0)
    fdm["ic/vw-mag-fps"] = 0.0
    fdm["ic/vn-fps"] = 0.0
    fdm["ic/ve-fps"] = 0.0
    fdm["ic/vd-fps"] = 0.0
    fdm["ic/psi-true-deg"] = 0.0
    fdm["ic/theta-deg"] = 0.0
    fdm["ic/alpha-deg"] = 0.0
    fdm["fcs/flap-cmd-norm"] = 0.0
    # CG height with the wheels just touching the ground, measured on the model
    # (CG AGL minus the lowest wheel AGL after a first IC 10 ft up), not hard-coded.
    fdm["ic/h-agl-ft"] = 10.0
    fdm.get_propulsion().init_running(-1)
    fdm.run_ic()
    agl_wheels = min(fdm[f"gear/unit[{i}]/AGL-ft"] for i in range(3))
    h_touch_ft = fdm["position/h-agl-ft"] - agl_wheels
    fdm["ic/h-agl-ft"] = h_touch_ft + 0.01 / FT
    fdm.run_ic()
    fdm["fcs/throttle-cmd-norm"] = 0.0
    fdm["fcs/left-brake-cmd-norm"] = 1.0
    fdm["fcs/right-brake-cmd-norm"] = 1.0
    fdm["fcs/center-brake-cmd-norm"] = 1.0
    n = int(round(3.0 / fdm.get_delta_t()))
    for _ in range(n):
        fdm.run()
    vg = fdm["velocities/vg-fps"] * FT
    wow = [fdm[f"gear/unit[{i}]/WOW"] for i in range(3)]
    if vg > 0.01 or not all(w > 0.5 for w in wow):
        raise RuntimeError(f"L17 did not come to rest on its gear: vg={vg:.4f} m/s, WOW={wow}")


# --- step cost ---------------------------------------------------------------
def step_cost_us(rate_hz: float, n_steps: int, *, on_ground: bool,
                 repeats: int = 5) -> list[float]:
    """Microseconds per ``fdm.run()`` call, one value per repeat.

    One FDM is built (outside any timing).  Before every repeat it is put back
    in the same state (outside the timing): airborne = trimmed level flight at
    1 000 m, 50 m/s, flaps up; ground = :func:`init_on_ground_at_rest`.  Each
    repeat times a bare ``for _ in range(n_steps): fdm.run()`` loop with
    ``time.perf_counter``.
    """
    if n_steps < 1 or repeats < 1:
        raise ValueError("n_steps and repeats must be >= 1")
    fdm = make_l17(rate_hz)
    run = fdm.run
    out: list[float] = []
    for _ in range(repeats):
        if on_ground:
            init_on_ground_at_rest(fdm)
        else:
            init_approach(fdm, height_m=1000.0, airspeed_mps=50.0, gamma_deg=0.0, flap_deg=0.0)
        rng = range(n_steps)
        t0 = time.perf_counter()
        for _ in rng:
            run()
        t1 = time.perf_counter()
        out.append((t1 - t0) / n_steps * 1e6)
        if not on_ground and fdm["gear/wow"] > 0.5:
            raise RuntimeError("airborne step-cost run touched the ground")
    return out


# --- gear monitoring helpers ----------------------------------------------------
class _Gear:
    """Cached per-gear accessors (FGLGear objects and property nodes)."""

    def __init__(self, fdm: jsbsim.FGFDMExec) -> None:
        gr = fdm.get_ground_reactions()
        if gr.get_num_gear_units() != 3:
            raise RuntimeError("expected 3 gear units on L17")
        pm = fdm.get_property_manager()
        self.units = [gr.get_gear_unit(i) for i in range(3)]
        self.fz = [u.get_body_z_force for u in self.units]
        self.fy = [u.get_body_y_force for u in self.units]
        self.wow = [pm.get_node(f"gear/unit[{i}]/WOW").get_double_value for i in range(3)]
        self.agl = [pm.get_node(f"gear/unit[{i}]/AGL-ft").get_double_value for i in range(3)]
        self.any_wow = pm.get_node("gear/wow").get_double_value


def _node_get(fdm: jsbsim.FGFDMExec, path: str) -> Callable[[], float]:
    """Bound getter of a cached property node (0.07 us a call vs 0.11 us for ``fdm[path]``)."""
    node = fdm.get_property_manager().get_node(path)
    if node is None:
        raise KeyError(path)
    return node.get_double_value


def _node_set(fdm: jsbsim.FGFDMExec, path: str) -> Callable[[float], None]:
    """Bound setter of a cached property node (0.07 us a call vs 0.44 us for ``fdm[path] = v``)."""
    node = fdm.get_property_manager().get_node(path)
    if node is None:
        raise KeyError(path)
    return node.set_double_value


# --- fixed-control landing -------------------------------------------------------
def fixed_control_landing(rate_hz: float, *, height_m: float = 30.0,
                          airspeed_mps: float = APPROACH_AIRSPEED_MPS,
                          gamma_deg: float = -1.0, flap_deg: float = 30.0,
                          duration_s: float = 60.0) -> dict[str, Any]:
    """JSBSim analogue of our ``calm_no_flare`` scenario.

    Calm air, trimmed on a straight ``gamma_deg`` path from ``height_m`` (CG)
    at ``airspeed_mps`` with ``flap_deg`` flaps, then every control is held at
    its trim value for ``duration_s`` of simulated time: the aircraft flies
    into the runway without a flare and rolls on (throttle stays at the trim
    setting).  The run loop is ``fdm.run()`` plus, each step, one read of the
    any-WOW flag and, while a wheel is in contact, the three body z forces.

    Returns a dict: ``wall_s`` (perf_counter time of the run loop only),
    ``build_s`` and ``init_s`` (FDM build, IC + trim), ``steps``, ``sim_s``,
    ``touched_down``, ``t_touchdown_s`` (first main-gear contact, sim time from
    the start), ``x_touchdown_m``, ``on_runway``, ``sink_mps`` (CG sink rate at
    first contact), ``peak_main_fz_n`` (max over both mains of -Fz_body),
    ``peak_fz_n`` (per leg: nose/left/right), ``trim``, ``rate_hz``.
    """
    t0 = time.perf_counter()
    fdm = make_l17(rate_hz)
    t1 = time.perf_counter()
    info = _init_approach(fdm, height_m=height_m, airspeed_mps=airspeed_mps,
                          gamma_deg=gamma_deg, flap_deg=flap_deg)
    t2 = time.perf_counter()
    gear = _Gear(fdm)
    any_wow = gear.any_wow
    fz0, fz1, fz2 = gear.fz
    wow1, wow2 = gear.wow[1], gear.wow[2]
    hdot = _node_get(fdm, "velocities/h-dot-fps")
    lat = _node_get(fdm, "position/lat-geod-rad")
    sim_time = _node_get(fdm, "simulation/sim-time-sec")
    x_td = float("nan")
    run = fdm.run
    n = int(round(duration_s * rate_hz))
    pk0 = pk1 = pk2 = 0.0
    td_step = -1
    sink = float("nan")
    ts = time.perf_counter()
    for k in range(n):
        run()
        if any_wow() > 0.5:
            f0, f1, f2 = -fz0(), -fz1(), -fz2()
            if f0 > pk0:
                pk0 = f0
            if f1 > pk1:
                pk1 = f1
            if f2 > pk2:
                pk2 = f2
            if td_step < 0 and (wow1() > 0.5 or wow2() > 0.5):
                td_step = k
                sink = -hdot() * FT
                x_td = lat() * _M_MERIDIAN_LAT0
    te = time.perf_counter()
    out: dict[str, Any] = {
        "rate_hz": rate_hz, "wall_s": te - ts, "build_s": t1 - t0, "init_s": t2 - t1,
        "steps": n, "sim_s": sim_time(), "touched_down": td_step >= 0,
        "t_touchdown_s": (td_step + 1) / rate_hz if td_step >= 0 else None,
        "sink_mps": sink, "peak_fz_n": {k: v * LBF for k, v in zip(_GEAR_NAMES, (pk0, pk1, pk2))},
        "peak_main_fz_n": max(pk1, pk2) * LBF, "trim": info["trim"],
    }
    x, y = _runway_xy(fdm)
    out["x_touchdown_m"] = x_td if td_step >= 0 else None
    out["on_runway"] = bool(td_step >= 0 and 0.0 <= out["x_touchdown_m"] <= RUNWAY_LENGTH_M)
    out["x_end_m"], out["y_end_m"] = x, y
    return out


# --- piloted landing --------------------------------------------------------------
def _wrap_pi(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def _clip(v: float, lo: float, hi: float) -> float:
    return lo if v < lo else hi if v > hi else v


# pilot phases
_APPROACH, _FLARE, _MAINS, _ROLLOUT, _STOPPED = range(5)
_PHASE_NAMES = ("approach", "flare", "mains", "rollout", "stopped")


def _fly_pilot(fdm: jsbsim.FGFDMExec, rate_hz: float, *, gs_deg: float, v_ref: float,
               flare_h_m: float, decrab_h_m: float,
               td_sink_mps: float, brake: float, max_time_s: float,
               hold_after_stop_s: float,
               trace: list[tuple[float, ...]] | None = None,
               flare_kp: float = 0.05, flare_ki: float = 0.15,
               pitch_kp: float = 5.0, pitch_ki: float = 1.0,
               pitch_kq: float = 2.0) -> dict[str, Any]:
    """Fly the pilot from the current (trimmed) state; see :func:`piloted_landing`.

    The pilot sees only the aircraft state (no knowledge of the wind).  With
    ``trace`` a list, one tuple per step is appended (diagnostics; see the
    tuple built below for its fields).
    """
    dt = 1.0 / rate_hz
    g = lambda p: _node_get(fdm, p)  # noqa: E731 - one-letter accessors keep the pilot law short
    s = lambda p: _node_set(fdm, p)  # noqa: E731
    lat, lon = g("position/lat-geod-rad"), g("position/long-gc-rad")
    hdot_n, vt_n, vg_n = g("velocities/h-dot-fps"), g("velocities/vt-fps"), g("velocities/vg-fps")
    ve_n = g("velocities/v-east-fps")
    th_n, ph_n, ps_n = g("attitude/theta-rad"), g("attitude/phi-rad"), g("attitude/psi-rad")
    p_n, q_n, r_n = g("velocities/p-rad_sec"), g("velocities/q-rad_sec"), g("velocities/r-rad_sec")
    beta_n = g("aero/beta-rad")
    al_n = g("aero/alpha-rad")
    set_el, set_ail, set_rud = (s("fcs/elevator-cmd-norm"), s("fcs/aileron-cmd-norm"),
                                s("fcs/rudder-cmd-norm"))
    set_thr, set_steer = s("fcs/throttle-cmd-norm"), s("fcs/steer-cmd-norm")
    set_bl, set_br = s("fcs/left-brake-cmd-norm"), s("fcs/right-brake-cmd-norm")
    gear = _Gear(fdm)
    any_wow = gear.any_wow
    wow0, wow1, wow2 = gear.wow
    agl1, agl2 = gear.agl[1], gear.agl[2]
    fz0, fz1, fz2 = gear.fz
    fy0, fy1, fy2 = gear.fy
    run = fdm.run

    # trim values: the pitch trim stays where the trim put it; the pilot works
    # on top of the trimmed elevator/aileron/rudder/throttle commands.
    el0 = fdm["fcs/elevator-cmd-norm"]
    ail0 = fdm["fcs/aileron-cmd-norm"]
    rud0 = fdm["fcs/rudder-cmd-norm"]
    thr0 = fdm["fcs/throttle-cmd-norm"]
    ptrim = fdm["fcs/pitch-trim-cmd-norm"]
    th_trim = th_n()
    M, R = _M_MERIDIAN_LAT0, _R_PRIME_LAT0
    x = lat() * M
    h_w = min(agl1(), agl2()) * FT
    tan_gs = math.tan(math.radians(gs_deg))
    x_aim = x + h_w / tan_gs  # glide path through the initial wheel position
    deg = math.pi / 180.0

    phase = _APPROACH
    th_cmd = th_trim
    el_i = 0.0
    thr_i = 0.0
    th_cmd_fl = th_trim
    tau = 1.0
    fl_i = 0.0
    t = 0.0
    k = 0
    n_max = int(round(max_time_s * rate_hz))
    pk = [0.0, 0.0, 0.0]
    pky = [0.0, 0.0, 0.0]
    pki = [0.0, 0.0, 0.0]  # impact window: first 1.5 s after the first main contact
    t_imp_end = -1.0
    td: dict[str, Any] = {}
    t_nose = t_stop = -1.0  # sim times of nose-wheel contact and of the stop (-1: not yet)
    th_hold = 0.0
    t_dec: float | None = None
    ps_dec = 0.0
    max_abs_y_roll = 0.0
    bounced = False
    airborne_after_td_s = 0.0
    thr_cmd = thr0

    ts = time.perf_counter()
    while k < n_max:
        # ---- read state (SI) ----
        x = lat() * M
        y = lon() * R
        hd = hdot_n() * FT
        vt = vt_n() * FT
        th = th_n()
        ph = ph_n()
        ps = ps_n()
        if ps > math.pi:
            ps -= 2.0 * math.pi
        q = q_n()
        p = p_n()
        r = r_n()
        vy = ve_n() * FT
        w1 = wow1() > 0.5
        w2 = wow2() > 0.5

        if phase <= _FLARE:
            h = min(agl1(), agl2()) * FT
            if w1 or w2:
                phase = _MAINS
                td = {"t_s": t, "sink_mps": -hd, "x_m": x, "y_m": y,
                      "theta_deg": th / deg, "phi_deg": ph / deg, "psi_deg": ps / deg,
                      "airspeed_mps": vt, "beta_deg": beta_n() / deg}
                th_hold = th
                t_imp_end = t + 1.5
            elif phase == _APPROACH and h < flare_h_m:
                phase = _FLARE
                tau = max(0.5, h / max(0.3, -hd - td_sink_mps))
                th_cmd_fl = th
                fl_i = 0.0

        # ---- longitudinal ----
        if phase == _APPROACH:
            h_gs = (x_aim - x) * tan_gs
            hd_gs = -vg_n() * FT * tan_gs
            th_cmd = th_trim + _clip(0.04 * (h_gs - h) + 0.06 * (hd_gs - hd), -5 * deg, 5 * deg)
            thr_i += 0.05 * (v_ref - vt) * dt
            thr_i = _clip(thr_i, -0.5, 0.5)
            thr_cmd = _clip(thr0 + 0.15 * (v_ref - vt) + thr_i, 0.0, 1.0)
        elif phase == _FLARE:
            hd_cmd = -h / tau - td_sink_mps
            e = hd_cmd - hd
            fl_i += e * dt
            th_cmd = _clip(th_cmd_fl + flare_kp * e + flare_ki * fl_i,
                           th_cmd_fl - 2 * deg, 14 * deg)
            thr_cmd = max(0.0, thr_cmd - 0.5 * dt)
        if phase <= _FLARE:
            # pitch-attitude loop: PI on theta + pitch-rate damping
            e_th = th_cmd - th
            el_i = _clip(el_i - pitch_ki * e_th * dt, -0.6, 0.6)
            el = el0 + el_i - pitch_kp * e_th + pitch_kq * q
        elif phase == _MAINS:
            # lower the nose: pitch command ramps down at 5 deg/s
            th_hold -= 5.0 * deg * dt
            el = el0 + el_i - pitch_kp * (th_hold - th) + pitch_kq * q
            thr_cmd = 0.0
            if wow0() > 0.5:
                phase = _ROLLOUT
                t_nose = t
        else:
            # nose wheel down: elevator neutral overall (cancel the pitch trim)
            el = -ptrim
            thr_cmd = 0.0
        set_el(_clip(el, -1.0, 1.0))
        set_thr(thr_cmd)

        # ---- lateral / directional ----
        # beta feed-forwards: rudder and aileron that cancel Cn_beta and Cl_beta
        # (a pilot's "known" pedal and stick per degree of slip), limited so the
        # huge sideslip at walking speed in a crosswind does not saturate them.
        b = beta_n()
        b_c = _clip(b, -0.3, 0.3)
        if phase <= _FLARE:
            if h >= decrab_h_m and t_dec is None:
                # crab on the ground track: bank to null cross-track error and
                # rate, rudder keeps the sideslip at zero.
                ph_cmd = _clip(-0.02 * y - 0.10 * vy, -15 * deg, 15 * deg)
                ail = ail0 + 1.5 * (ph_cmd - ph) - 0.3 * p
                rud = rud0 + 3.0 * b + 0.3 * r
            else:
                # de-crab: heading command ramps from the crab angle to the
                # runway heading over 1 s (rudder), wing low into the wind holds
                # the track (aileron; bank feed-forward ~ side force from slip).
                if t_dec is None:
                    t_dec, ps_dec = t, ps
                ps_cmd = ps_dec * max(0.0, 1.0 - (t - t_dec) / 1.0)
                ph_cmd = _clip(0.45 * b_c - 0.03 * y - 0.20 * vy, -10 * deg, 10 * deg)
                ail = ail0 + 1.6 * b_c + 2.0 * (ph_cmd - ph) - 0.3 * p
                rud = 2.8 * b_c + 3.0 * (ps - ps_cmd) + 2.8 * r
            steer = 0.0
        else:
            # on the ground: heading command that brings the aircraft back to
            # the centreline in ~3 s, rudder + nose-wheel steering to it,
            # aileron into the wind.
            vg = vg_n() * FT
            ps_cmd = _clip(-y / (3.0 * max(vg, 5.0)), -5 * deg, 5 * deg)
            e_ps = ps - ps_cmd
            rud = 2.8 * b_c + 3.0 * e_ps + 2.8 * r
            steer = _clip(-6.0 * e_ps - 1.0 * r, -1.0, 1.0) if wow0() > 0.5 else 0.0
            ail = ail0 + 1.6 * b_c + 2.0 * (0.0 - ph) - 0.3 * p
            yy = abs(y)
            if yy > max_abs_y_roll:
                max_abs_y_roll = yy
        set_ail(_clip(ail, -1.0, 1.0))
        set_rud(_clip(rud, -1.0, 1.0))
        set_steer(steer)

        # ---- brakes ----
        if phase >= _ROLLOUT:
            if t - t_nose >= 1.0:
                set_bl(brake)
                set_br(brake)
            if phase == _ROLLOUT and vg < 0.1:
                phase = _STOPPED
                t_stop = t
            elif phase == _STOPPED and t - t_stop >= hold_after_stop_s:
                break

        if trace is not None:
            trace.append((t, phase, x, y, h if phase <= _FLARE else 0.0, hd, vt, th / deg,
                          ph / deg, ps / deg, el, thr_cmd, ail, rud, steer,
                          -fz0() * LBF, -fz1() * LBF, -fz2() * LBF, vg_n() * FT,
                          beta_n() / deg, al_n() / deg, th_cmd / deg))
        run()
        k += 1
        t += dt
        if any_wow() > 0.5:
            f0, f1, f2 = -fz0(), -fz1(), -fz2()
            if f0 > pk[0]:
                pk[0] = f0
            if f1 > pk[1]:
                pk[1] = f1
            if f2 > pk[2]:
                pk[2] = f2
            a0, a1, a2 = abs(fy0()), abs(fy1()), abs(fy2())
            if a0 > pky[0]:
                pky[0] = a0
            if a1 > pky[1]:
                pky[1] = a1
            if a2 > pky[2]:
                pky[2] = a2
            if t <= t_imp_end:
                if f0 > pki[0]:
                    pki[0] = f0
                if f1 > pki[1]:
                    pki[1] = f1
                if f2 > pki[2]:
                    pki[2] = f2
        elif phase >= _MAINS:
            bounced = True
            airborne_after_td_s += dt
    te = time.perf_counter()

    vg_end = fdm["velocities/vg-fps"] * FT
    x_end, y_end = _runway_xy(fdm)
    return {
        "wall_s": te - ts, "steps": k, "sim_s": k * dt, "phase": _PHASE_NAMES[phase],
        "touched_down": bool(td), "touchdown": td,
        "sink_mps": td.get("sink_mps", float("nan")),
        "t_touchdown_s": td.get("t_s"), "t_nose_down_s": t_nose if t_nose >= 0.0 else None,
        "t_stop_s": t_stop if t_stop >= 0.0 else None,
        "stopped": phase == _STOPPED and vg_end < 0.2,
        "peak_fz_n": {n_: v * LBF for n_, v in zip(_GEAR_NAMES, pk)},
        "peak_abs_fy_n": {n_: v * LBF for n_, v in zip(_GEAR_NAMES, pky)},
        "peak_fz_impact_n": {n_: v * LBF for n_, v in zip(_GEAR_NAMES, pki)},
        "bounced": bounced, "airborne_after_touchdown_s": airborne_after_td_s,
        "x_end_m": x_end, "y_end_m": y_end,
        "roll_m": (x_end - td["x_m"]) if td else None,
        "max_abs_y_rollout_m": max_abs_y_roll,
        "on_runway": bool(td) and 0.0 <= td["x_m"] and x_end <= RUNWAY_LENGTH_M
        and max_abs_y_roll <= RUNWAY_HALF_WIDTH_M,
        "aim_point_m": x_aim,
    }


def piloted_landing(rate_hz: float, *, crosswind_mps: float = 0.0, seed: int = 0,
                    height_m: float = 30.0, airspeed_mps: float = PILOTED_AIRSPEED_MPS,
                    glide_path_deg: float = 3.0, flap_deg: float = 30.0,
                    randomize: bool = True, max_time_s: float = 120.0,
                    fdm: jsbsim.FGFDMExec | None = None) -> dict[str, Any]:
    """Land the L17 to a full stop with a small Python pilot called every step.

    Start: trimmed on a ``glide_path_deg`` path (descending) from ``height_m``
    (CG) at ``airspeed_mps``, flaps ``flap_deg``, crabbed into a steady
    ``crosswind_mps`` from the right.  With ``randomize`` (default) the start is
    varied by ``seed``: airspeed +-1 m/s, height +-2 m (uniform), so a batch of
    landings is not one run repeated.  The approach reference speed stays
    ``airspeed_mps``.

    Pilot (successive loop closure, gains tuned for the L17; it reads
    only the aircraft state, never the wind):

    * approach: glide-path tracking on pitch attitude (the path runs through
      the initial wheel position and meets the runway ~285 m past the
      threshold), PI pitch-attitude loop with pitch-rate damping on the
      elevator, airspeed on throttle (PI);
    * flare below 7 m main-wheel height: h_dot_cmd = -h/tau - 0.2 m/s with tau
      set at flare entry, pitch command from the h_dot error (PI), throttle
      ramped to idle in 1-2 s;
    * lateral: crab on the ground track (bank from cross-track error and rate,
      rudder nulls the sideslip); below 2.5 m de-crab: the heading command ramps
      to the runway heading in 1 s (rudder with sideslip feed-forward), wing low
      into the wind holds the track (aileron with sideslip feed-forward);
    * after main-gear contact: throttle idle, pitch command lowered at 5 deg/s;
      after nose-wheel contact: elevator neutral, rudder + nose-wheel steering
      to a heading that returns to the centreline in ~3 s, aileron into the
      wind, brakes 0.6 from 1 s after nose-down; "stopped" when the ground
      speed is below 0.1 m/s, then held 1 s with brakes.

    The default reference speed is :data:`PILOTED_AIRSPEED_MPS` (35 m/s, not
    the 33 m/s of :func:`fixed_control_landing`): from 33 m/s the L17 runs out
    of lift (CLmax) in an idle flare.

    ``fdm``: an FDM from :func:`make_l17` at the same rate to reuse (it is
    re-initialised); None builds one.

    Returns a dict: ``sink_mps`` (CG sink rate at the first main-gear
    contact), ``peak_fz_n`` (per leg nose/left/right, -Fz_body, whole run),
    ``peak_fz_impact_n`` (same, first 1.5 s after the first main contact),
    ``peak_abs_fy_n`` (per leg, |Fy_body|, whole run),
    ``stopped``, ``sim_s``, ``steps``, ``wall_s`` (pilot + run loop only),
    ``init_s`` (IC + trim), ``touchdown`` (time, x, y, attitude, airspeed at
    contact), ``t_stop_s``, ``roll_m``, ``bounced``, ``on_runway``, the start
    actually flown (``start``) and the trim used.
    """
    rng = random.Random(seed)
    v0 = airspeed_mps + (rng.uniform(-1.0, 1.0) if randomize else 0.0)
    h0 = height_m + (rng.uniform(-2.0, 2.0) if randomize else 0.0)
    if fdm is None:
        fdm = make_l17(rate_hz)
    elif abs(fdm.get_delta_t() * rate_hz - 1.0) > 1e-9:
        raise ValueError("fdm was built for a different rate")
    t0 = time.perf_counter()
    info = _init_approach(fdm, height_m=h0, airspeed_mps=v0, gamma_deg=-glide_path_deg,
                          flap_deg=flap_deg, crosswind_mps=crosswind_mps)
    t1 = time.perf_counter()
    res = _fly_pilot(fdm, rate_hz, gs_deg=glide_path_deg,
                     v_ref=airspeed_mps, flare_h_m=7.0, decrab_h_m=2.5, td_sink_mps=0.2,
                     brake=0.6, max_time_s=max_time_s, hold_after_stop_s=1.0)
    res.update({"rate_hz": rate_hz, "seed": seed, "crosswind_mps": crosswind_mps,
                "init_s": t1 - t0, "trim": info["trim"],
                "start": {"height_m": h0, "airspeed_mps": v0, "x_m": info["x0_m"],
                          "crab_deg": info["crab_deg"]}})
    return res


# --- batch -------------------------------------------------------------------------
_WORKER_FDM: jsbsim.FGFDMExec | None = None
_WORKER_RATE: float = 0.0


def _worker_init(rate_hz: float) -> None:
    global _WORKER_FDM, _WORKER_RATE
    _WORKER_FDM = make_l17(rate_hz)
    _WORKER_RATE = rate_hz


def _worker_land(job: tuple[int, float]) -> dict[str, Any]:
    seed, xw = job
    assert _WORKER_FDM is not None
    r = piloted_landing(_WORKER_RATE, crosswind_mps=xw, seed=seed, fdm=_WORKER_FDM)
    return {k: r[k] for k in ("seed", "crosswind_mps", "sink_mps", "stopped", "sim_s", "steps",
                              "wall_s", "init_s", "peak_fz_n", "touched_down", "on_runway",
                              "bounced")}


def landing_batch(count: int, rate_hz: float, processes: int, *,
                  crosswinds_mps: Sequence[float] = (0.0,),
                  start_method: str | None = None) -> dict[str, Any]:
    """``count`` piloted landings (seeds 0..count-1) on ``processes`` processes.

    Landing ``i`` uses seed ``i`` and crosswind ``crosswinds_mps[i % len]``
    (default: all calm).  Each worker builds its FDM once
    (:func:`make_l17`) and reuses it for all its landings (re-initialised for
    each by :func:`init_approach`).  ``processes == 1`` runs in this process,
    without a pool; otherwise a ``multiprocessing`` pool with the ``fork``
    context (``spawn`` where fork is unavailable, or ``start_method``).

    ``wall_s`` is the whole batch: pool start-up, FDM builds, ICs and trims,
    all landings, results collected.  Returns also ``landing_loop_s_sum`` (sum of
    the per-landing pilot+run loops), ``all_stopped``, ``n_stopped``,
    ``n_touched_down``, ``sink_mps_min/max/median``, ``peak_main_fz_n_max``,
    ``sim_s_total``, ``steps_total`` and ``results`` (per landing).
    """
    if count < 1 or processes < 1:
        raise ValueError("count and processes must be >= 1")
    xws = list(crosswinds_mps) or [0.0]
    jobs = [(i, float(xws[i % len(xws)])) for i in range(count)]
    t0 = time.perf_counter()
    if processes == 1:
        _worker_init(rate_hz)
        results = [_worker_land(j) for j in jobs]
    else:
        method = start_method or ("fork" if "fork" in mp.get_all_start_methods() else "spawn")
        ctx = mp.get_context(method)
        chunk = max(1, count // (processes * 4))
        with ctx.Pool(processes, initializer=_worker_init, initargs=(rate_hz,)) as pool:
            results = pool.map(_worker_land, jobs, chunksize=chunk)
    wall = time.perf_counter() - t0
    sinks = [r["sink_mps"] for r in results if r["touched_down"]]
    mains = [max(r["peak_fz_n"]["left"], r["peak_fz_n"]["right"]) for r in results]
    return {
        "count": count, "rate_hz": rate_hz, "processes": processes, "wall_s": wall,
        "per_landing_ms": wall / count * 1e3,
        "landing_loop_s_sum": sum(r["wall_s"] for r in results),
        "all_stopped": all(r["stopped"] for r in results),
        "n_stopped": sum(bool(r["stopped"]) for r in results),
        "n_touched_down": len(sinks),
        "n_bounced": sum(bool(r["bounced"]) for r in results),
        "sink_mps_min": min(sinks) if sinks else float("nan"),
        "sink_mps_max": max(sinks) if sinks else float("nan"),
        "sink_mps_median": statistics.median(sinks) if sinks else float("nan"),
        "peak_main_fz_n_max": max(mains),
        "sim_s_total": sum(r["sim_s"] for r in results),
        "steps_total": sum(r["steps"] for r in results),
        "results": results,
    }


# --- command line ------------------------------------------------------------------
def _fmt_reps(v: Sequence[float], fmt: str = "{:.2f}") -> str:
    return ", ".join(fmt.format(x) for x in v)


def _n(v: Any, spec: str = ".1f") -> str:
    """Format a number, or 'n/a' for None/NaN (runs that did not touch down/stop)."""
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return "n/a"
    return format(v, spec)


def _loadavg() -> str:
    try:
        return ", ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "n/a"


def main(argv: Sequence[str] | None = None) -> int:
    """Print the peer benchmark table (see module docstring); optionally write JSON."""
    ap = argparse.ArgumentParser(description="JSBSim (L17 Navion) peer benchmarks")
    ap.add_argument("--reps", type=int, default=5, help="repeats per step-cost figure (5)")
    ap.add_argument("--batch-count", type=int, default=100, help="landings per batch (100)")
    ap.add_argument("--batch-reps", type=int, default=3, help="repeats per batch figure (3)")
    ap.add_argument("--processes", type=int, nargs="+", default=[1, 2],
                    help="process counts for the batch (1 2)")
    ap.add_argument("--crosswinds", type=float, nargs="+", default=[0.0],
                    help="batch crosswinds, m/s, cycled over the seeds (0)")
    ap.add_argument("--rate", type=float, default=120.0, help="rate for landings (120 Hz)")
    ap.add_argument("--json", metavar="PATH", help="also write all figures to PATH as JSON")
    ap.add_argument("--quick", action="store_true", help="small counts, for a fast check")
    a = ap.parse_args(argv)
    if a.quick:
        a.reps, a.batch_count, a.batch_reps = 2, 10, 1
    report: dict[str, Any] = {
        "jsbsim": jsbsim.__version__, "python": platform.python_version(),
        "cpus": os.cpu_count(), "date": _dt.datetime.now().isoformat(timespec="seconds"),
        "loadavg_start": _loadavg(),
    }
    print(f"# JSBSim peer (L17 Navion), jsbsim {jsbsim.__version__}, "
          f"Python {platform.python_version()}, {os.cpu_count()} CPUs, {report['date']}")
    print(f"# load average at start: {report['loadavg_start']}")

    print("\n## fdm.run() cost, us/step (bare run() loop, 60 s of simulated time per rep)")
    print(f"{'state':7} {'rate Hz':>7} {'median':>7} {'RT factor':>10}  reps")
    report["step_cost_us"] = {}
    for on_ground in (False, True):
        for rate in (120.0, 1000.0):
            reps = step_cost_us(rate, int(60 * rate), on_ground=on_ground, repeats=a.reps)
            med = statistics.median(reps)
            key = f"{'ground' if on_ground else 'air'}_{rate:.0f}hz"
            report["step_cost_us"][key] = {"median": med, "reps": reps}
            print(f"{'ground' if on_ground else 'air':7} {rate:7.0f} {med:7.2f} "
                  f"{1e6 / (med * rate):9.0f}x  {_fmt_reps(reps)}")

    print(f"\n## fixed-control landing (calm_no_flare analogue): {a.rate:.0f} Hz, 30 m, "
          f"{APPROACH_AIRSPEED_MPS} m/s, -1 deg, flaps 30, controls fixed, 60 s simulated")
    walls: list[float] = []
    r: dict[str, Any] = {}
    for _ in range(a.reps):
        r = fixed_control_landing(a.rate)
        walls.append(r["wall_s"])
    report["fixed_control_landing"] = {"wall_s_median": statistics.median(walls),
                                       "wall_s_reps": walls, "last": r}
    print(f"run loop: median {statistics.median(walls) * 1e3:.1f} ms, reps "
          f"{_fmt_reps([w * 1e3 for w in walls], '{:.1f}')} ms ({r['steps']} steps, "
          f"{r['sim_s']:.1f} s simulated)")
    print(f"touchdown {r['touched_down']} at {_n(r['t_touchdown_s'], '.2f')} s, "
          f"x {_n(r['x_touchdown_m'], '.0f')} m past threshold, "
          f"sink {_n(r['sink_mps'], '.2f')} m/s, peak main-gear Fz "
          f"{r['peak_main_fz_n']:.0f} N (L/R {r['peak_fz_n']['left']:.0f}/"
          f"{r['peak_fz_n']['right']:.0f}, nose {r['peak_fz_n']['nose']:.0f}); "
          f"FDM build {r['build_s'] * 1e3:.1f} ms, IC+trim {r['init_s'] * 1e3:.1f} ms")

    print(f"\n## piloted landings to a stop, seed 0, {a.rate:.0f} Hz "
          f"(Vref {PILOTED_AIRSPEED_MPS} m/s, 3 deg, 30 m, flaps 30)")
    report["piloted_landing"] = {}
    for xw in (0.0, 5.0, 8.0):
        p = piloted_landing(a.rate, crosswind_mps=xw, seed=0)
        report["piloted_landing"][f"crosswind_{xw:.0f}"] = p
        f, fi = p["peak_fz_n"], p["peak_fz_impact_n"]
        td = p["touchdown"]
        print(f"crosswind {xw:.0f} m/s: stopped {p['stopped']}, sink {_n(p['sink_mps'], '.2f')} "
              f"m/s, TD at {_n(p['t_touchdown_s'])} s x {_n(td.get('x_m'), '.0f')} m "
              f"(theta {_n(td.get('theta_deg'))}, phi {_n(td.get('phi_deg'))}, "
              f"psi {_n(td.get('psi_deg'))} deg), "
              f"impact Fz N/L/R {fi['nose']:.0f}/{fi['left']:.0f}/{fi['right']:.0f} N, "
              f"run peak {f['nose']:.0f}/{f['left']:.0f}/{f['right']:.0f} N, "
              f"stop at {_n(p['t_stop_s'])} s, roll {_n(p['roll_m'], '.0f')} m, "
              f"max |y| {p['max_abs_y_rollout_m']:.1f} m, bounced {p['bounced']}, "
              f"loop {p['wall_s'] * 1e3:.0f} ms")

    xws = ", ".join(f"{x:g}" for x in a.crosswinds)
    print(f"\n## {a.batch_count} piloted landings (seeds 0..{a.batch_count - 1}, crosswind "
          f"{xws} m/s), {a.rate:.0f} Hz; reps interleaved over the process counts")
    batch: dict[int, list[dict[str, Any]]] = {pr: [] for pr in a.processes}
    for _ in range(a.batch_reps):
        for procs in a.processes:
            b = landing_batch(a.batch_count, a.rate, procs, crosswinds_mps=a.crosswinds)
            batch[procs].append(b)
    report["landing_batch"] = {}
    for procs, bs in batch.items():
        w = [b["wall_s"] for b in bs]
        last = bs[-1]
        us_step = [x["landing_loop_s_sum"] / x["steps_total"] * 1e6 for x in bs]
        report["landing_batch"][f"{procs}_proc"] = {
            "wall_s_median": statistics.median(w), "wall_s_reps": w,
            "loop_us_per_step_reps": us_step,
            **{k: v for k, v in last.items() if k != "results"}}
        print(f"{procs} process(es): median {statistics.median(w):.2f} s, reps {_fmt_reps(w)} s; "
              f"stopped {min(x['n_stopped'] for x in bs)}/{a.batch_count} (every rep), sink "
              f"{last['sink_mps_min']:.2f}..{last['sink_mps_max']:.2f} m/s (median "
              f"{last['sink_mps_median']:.2f}), {last['sim_s_total']:.0f} s simulated, "
              f"{last['steps_total']} steps; pilot+run() per step in the workers "
              f"{_fmt_reps(us_step, '{:.1f}')} us")
    report["loadavg_end"] = _loadavg()
    print(f"# load average at end: {report['loadavg_end']}")
    if a.json:
        import json
        with open(a.json, "w", encoding="utf-8") as fh:
            json.dump(report, fh, indent=1, default=str)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
