"""Quick functional check of the JSBSim peer (``bench/jsbsim_peer.py``), ~1 s.

Run ``python bench/jsbsim_smoke.py`` (or ``pytest bench/jsbsim_smoke.py``).  It
checks that the peer still does what the benchmarks assume: the L17 loads with
working flaps, the IC/trim (crosswind sign included) is what was asked, the
parked aircraft is at rest, the fixed-control landing touches down on the
runway, piloted landings stop in calm air and in an 8 m/s crosswind, and a
small batch runs on two processes.  It times nothing that matters: the
figures come from ``jsbsim_peer.py`` itself.
"""

from __future__ import annotations

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import jsbsim_peer as jp

FT = jp.FT


def test_flaps_act_only_with_the_typo_fixed() -> None:
    fixed = jp.make_l17(120.0)
    shipped = jp.make_l17(120.0, flaps_fixed=False)
    for fdm in (fixed, shipped):
        jp.init_approach(fdm, height_m=300.0, airspeed_mps=45.0, gamma_deg=-3.0, flap_deg=30.0)
        assert abs(fdm["fcs/flap-pos-deg"] - 30.0) < 1e-6
    # 30 deg flaps add dCL 0.40: the trimmed alpha drops by several degrees.
    assert fixed["aero/alpha-deg"] < shipped["aero/alpha-deg"] - 4.0
    assert fixed["fcs/flap-pos-norm"] == 1.0 and shipped["fcs/flap-pos-norm"] == 0.0


def test_crosswind_ic_sign_and_track() -> None:
    fdm = jp.make_l17(120.0)
    jp.init_approach(fdm, height_m=100.0, airspeed_mps=35.0, gamma_deg=-3.0, flap_deg=30.0,
                     crosswind_mps=8.0)
    # physical wind from the east (blowing west), nose crabbed right, no slip
    assert abs(fdm["atmosphere/wind-east-fps"] * FT + 8.0) < 1e-6
    assert fdm["attitude/psi-deg"] > 12.0
    assert abs(fdm["aero/beta-deg"]) < 0.1
    for _ in range(600):  # 5 s with the trimmed controls held
        fdm.run()
    assert abs(fdm["velocities/v-east-fps"] * FT) < 0.2
    assert abs(fdm["velocities/vt-fps"] * FT - 35.0) < 0.2


def test_parked_at_rest() -> None:
    fdm = jp.make_l17(120.0)
    jp.init_on_ground_at_rest(fdm)
    for _ in range(1200):
        fdm.run()
    assert fdm["velocities/vg-fps"] * FT < 0.01
    assert all(fdm[f"gear/unit[{i}]/WOW"] > 0.5 for i in range(3))


def test_step_cost_is_plausible() -> None:
    for on_ground in (False, True):
        us = jp.step_cost_us(120.0, 1200, on_ground=on_ground, repeats=2)
        assert len(us) == 2 and all(0.5 < u < 200.0 for u in us)


def test_fixed_control_landing() -> None:
    r = jp.fixed_control_landing(120.0)
    assert r["touched_down"] and r["on_runway"]
    assert r["steps"] == 7200 and abs(r["sim_s"] - 60.0) < 1e-6
    assert 0.3 < r["sink_mps"] < 0.9  # 33 m/s x sin(1 deg) = 0.58 m/s
    assert r["peak_main_fz_n"] > 5000.0


def test_piloted_landings_stop() -> None:
    fdm = jp.make_l17(120.0)
    for xw in (0.0, 8.0):
        r = jp.piloted_landing(120.0, crosswind_mps=xw, seed=1, fdm=fdm)
        assert r["touched_down"] and r["stopped"] and r["on_runway"], (xw, r["phase"])
        assert not math.isnan(r["sink_mps"]) and r["sink_mps"] < (0.6 if xw == 0.0 else 1.5)
    # seeds vary the start; the same seed on a reused FDM repeats exactly
    a = jp.piloted_landing(120.0, seed=2, fdm=fdm)
    b = jp.piloted_landing(120.0, seed=3, fdm=fdm)
    c = jp.piloted_landing(120.0, seed=2)
    assert a["start"] != b["start"]
    assert a["steps"] == c["steps"] and abs(a["sink_mps"] - c["sink_mps"]) < 1e-9


def test_batch_two_processes() -> None:
    r = jp.landing_batch(6, 120.0, 2, crosswinds_mps=(0.0, 5.0))
    assert r["count"] == 6 and r["all_stopped"], r["n_stopped"]
    assert [x["seed"] for x in r["results"]] == list(range(6))


def main() -> int:
    tests = [v for k, v in sorted(globals().items()) if k.startswith("test_") and callable(v)]
    failed = 0
    for t in tests:
        try:
            t()
        except Exception as e:  # noqa: BLE001 - report every failing check
            failed += 1
            print(f"FAIL {t.__name__}: {type(e).__name__}: {e}")
        else:
            print(f"ok   {t.__name__}")
    print(f"{len(tests) - failed}/{len(tests)} passed")
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
