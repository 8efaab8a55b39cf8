"""Index layout of the pilot law's packed parameters and state, and the mode ids.

Only :mod:`terminal_sim_ros.pilot.config` (packing) and :mod:`terminal_sim_ros.pilot.law`
(the compiled law) index these arrays. Angles rad, speeds m/s, times s, heights m.
"""

from __future__ import annotations

# --- modes (the ids the law returns; names in law.MODE_NAMES) ----------------------------
MODE_NONE = 0
MODE_APPROACH = 1
MODE_FLARE = 2
MODE_DECRAB = 3
MODE_TOUCHDOWN = 4
MODE_DEROTATION = 5
MODE_ROLLOUT = 6
MODE_STOPPED = 7
MODE_TAKEOFF_ROLL = 8
MODE_ROTATION = 9
MODE_LIFTOFF = 10
MODE_CLIMB_OUT = 11
MODE_ABORT = 12

KIND_AUTOLAND = 0.0
KIND_TAKEOFF = 1.0
TECHNIQUE_WING_LOW = 0.0
TECHNIQUE_CRAB = 1.0

# --- packed parameters pp ------------------------------------------------------------------
# airplane (derived from the aircraft data at packing time)
PP_KIND = 0               # KIND_AUTOLAND or KIND_TAKEOFF
PP_TECHNIQUE = 1          # TECHNIQUE_*
PP_G_MPS2 = 2
PP_NOSE_LEG = 3           # leg index of the steerable (nose) leg, -1 if none
PP_LEFT_LEG = 4           # leg index of the left main
PP_RIGHT_LEG = 5          # leg index of the right main
PP_LEFT_M = 6             # 6..8 left main tire point (strut extended) from the CG, body axes
PP_RIGHT_M = 9            # 9..11 right main tire point
PP_WHEELBASE_M = 12       # nose wheel to main axle, along x
PP_TIP_LEFT_M = 13        # 13..15 left wingtip from the CG
PP_TIP_RIGHT_M = 16       # 16..18 right wingtip from the CG
PP_HAS_TIPS = 19
PP_ELEV_MIN = 20
PP_ELEV_MAX = 21
PP_AIL_MAX = 22
PP_RUD_MAX = 23
PP_STEER_MAX = 24
PP_KA_BETA = 25           # steady-sideslip aileron per rad of sideslip (model derivatives)
PP_KR_BETA = 26           # steady-sideslip rudder per rad of sideslip
PP_Q_REF_PA = 27          # dynamic pressure the gains are given at
PP_SCHED_MIN = 28
PP_SCHED_MAX = 29
# inner loops
PP_K_PITCH = 30
PP_K_PITCH_RATE = 31
PP_KI_PITCH = 32
PP_K_ROLL = 33
PP_K_ROLL_RATE = 34
PP_K_HEADING = 35
PP_K_YAW_RATE = 36
PP_KI_HEADING = 37
# approach
PP_V_APP = 38
PP_TAN_GS = 39
PP_X_AIM_M = 40
PP_K_PATH = 41            # 1/s, height error -> climb-rate command
PP_K_GAMMA = 42
PP_KI_GAMMA = 43
PP_K_SPEED = 44           # throttle per m/s
PP_KI_SPEED = 45          # throttle per m/s per s
PP_K_THR_GAMMA = 46       # throttle per rad of flight-path command change
PP_PHI_MAX = 47
PP_K_Y = 48               # lateral path: 1/s^2
PP_K_YDOT = 49            # 1/s
PP_A_LAT_MAX = 50
# crosswind
PP_BETA_MAX = 51
PP_TAU_WIND = 52
PP_H_DECRAB = 53
PP_TAU_DECRAB = 54
PP_TIP_MARGIN_M = 55
PP_TAU_HEADING = 56
# flare
PP_TAU_FLARE = 57
PP_SINK_TD = 58
PP_H_FLARE_MIN = 59
PP_H_FLARE_MAX = 60
PP_V_FLOAT = 61
PP_DV_FLOAT = 62
PP_H_FLOAT = 63
PP_THETA_FLARE_MIN = 64
PP_THETA_FLARE_MAX = 65
PP_THR_RATE_FLARE = 66
# touchdown and rollout
PP_PHI_RELEASE_RATE = 67
PP_DEROT_RATE = 68
PP_THETA_GROUND = 69
PP_ELEV_ROLLOUT = 70
PP_ELEV_RATE = 71
PP_T_CENTERLINE = 72
PP_T_CENTERLINE_I = 73
PP_YDOT_MAX = 74
PP_T_HEADING_G = 75
PP_PSI_G_MAX = 76
PP_K_STEER_RATE = 77
PP_BRAKE_MAX = 78
PP_BRAKE_DELAY = 79
PP_BRAKE_RATE = 80
PP_K_DIFF_BRAKE = 81
PP_V_STOP = 82
# take-off
PP_THR_TO = 83
PP_THR_RATE_TO = 84
PP_ELEV_TO_ROLL = 85
PP_V_ROTATE = 86
PP_THETA_ROT = 87
PP_ROT_RATE = 88
PP_V_CLIMB = 89
PP_GAMMA_CLIMB_MAX = 90
PP_K_CLIMB_SPEED = 91
PP_KI_CLIMB_SPEED = 92
PP_H_CLIMB = 93
PP_ABORT_T = 94           # abort at this time (negative: never)
PP_ABORT_V = 95           # abort at this airspeed (non-positive: never)
PP_THETA_CLIMB_MAX = 96
PP_KI_ROLL = 97
PP_V_BRAKE_TAPER = 98     # below this ground speed the brake eases (no rock-back)
PP_V_THRESHOLD = 99       # speed over the threshold (approach speed reduced to it)
PP_H_SPEED_HIGH = 100     # main-wheel heights over which the reduction happens
PP_H_SPEED_LOW = 101
PP_KNY_BETA = 102         # lateral load factor per rad of steady sideslip per Pa of q
PP_T_BANK_HOLD = 103      # the bank is held this long after the first main touches
PP_GUST_K = 104           # gust additive per m/s of airspeed standard deviation
PP_GUST_MAX = 105         # largest gust additive (m/s)
PP_GUST_DEADBAND = 106    # standard deviation below which nothing is added (m/s)
PP_TAU_GUST = 107         # time constant of the airspeed mean and variance estimates (s)
PP_FLAP_RETRACT_DELAY = 108  # flaps up this long after nose-wheel contact (< 0: never)
PP_T_BOUNCE = 109         # every wheel off this long after a touchdown: a bounce (< 0: never)
PP_H_BOUNCE = 110         # ... with the mains at least this high (m)
PP_ALPHA_MAX = 111        # the most angle of attack a pitch command in the air may ask for
PP_THETA_NOSE_LIFT = 112  # rollout: above this pitch the aft elevator is eased (nose wheel lifting)
N_PP = 113

# --- pilot state ps -----------------------------------------------------------------------
PS_MODE = 0
PS_T_MODE = 1             # time the current mode was entered
PS_INIT = 2               # 0 until the first call has initialised filters and integrators
PS_I_ELEV = 3             # pitch-loop integrator (elevator, rad)
PS_I_THR = 4              # speed-loop integrator (throttle)
PS_I_GAMMA = 5            # flight-path integrator (rad)
PS_I_RUD = 6              # heading-loop integrator (rudder, rad)
PS_I_Y = 7                # centerline integrator on the ground (m s)
PS_WIND_X = 8             # filtered wind estimate, runway frame
PS_WIND_Y = 9
PS_NY = 10                # filtered lateral specific force (g)
PS_NZ = 11                # filtered normal load factor (g)
PS_AOA = 12               # filtered pitch-minus-flight-path term (alpha cos phi + beta sin phi)
PS_PSI_CMD = 13           # filtered heading command
PS_THETA_CMD = 14         # ramped pitch command (touchdown, derotation, rotation)
PS_THR_CMD = 15           # ramped throttle command
PS_BRAKE = 16             # ramped symmetric brake
PS_PHI_CMD = 17           # ramped bank command on the ground
PS_ELEV_CMD = 18          # ramped elevator command on the ground
PS_T_NOSE = 19            # time of nose-wheel contact
PS_I_CLIMB = 20           # climb speed-on-pitch integrator (rad)
PS_ABORTED = 21           # 1 once an abort was commanded
PS_LAST_THETA_CMD = 22    # last pitch command of the attitude loop (for logs)
PS_LAST_PHI_CMD = 23      # last bank command in the air (for logs)
PS_I_AIL = 24             # bank-loop integrator (aileron, rad)
PS_H_FLARE = 25           # main-wheel height at the flare entry
PS_THR_FLARE = 26         # throttle at the flare entry
PS_V_MEAN = 27            # airspeed low-passed over the gust filter time (m/s)
PS_V_VAR = 28             # low-passed squared deviation from it (m^2/s^2)
PS_GUST_ADD = 29          # the gust additive now (held from the flare entry)
PS_T_CONTACT = 30         # last time a wheel touched the ground
PS_T_FLARE = 31           # time of the flare entry
N_PS = 32
