"""Index layout of the flat arrays shared by the compiled hot path.

Only the integrator and the packing code see these arrays; everything else uses the typed
dataclasses of :mod:`terminal_sim_ros.core.simulation`. The names follow the house style
(frame and unit in the name). Integers here are compile-time constants for numba.
"""

from __future__ import annotations

# --- continuous state x (integrated by the Runge-Kutta step) -------------------------------
X_P_RWY_M = 0          # 0..2 position of the CG in the runway frame (x along, y right, z down)
X_V_BODY_MPS = 3       # 3..5 velocity of the CG w.r.t. the ground, body axes
X_EULER_RAD = 6        # 6..8 phi, theta, psi (3-2-1, psi relative to the runway axis)
X_OMEGA_BODY_RADPS = 9  # 9..11 p, q, r
X_LEG0 = 12            # per leg: stroke (m), tire longitudinal and lateral deflection (m)
NX_LEG = 3
XL_STROKE_M = 0
XL_TIRE_X_M = 1
XL_TIRE_Y_M = 2
NX_RIGID = 12

# --- actuator positions / commands (advanced discretely once per step) ---------------------
A_ELEVATOR_RAD = 0
A_AILERON_RAD = 1
A_RUDDER_RAD = 2
A_FLAP_RAD = 3
A_THROTTLE = 4
A_STEER_RAD = 5
A_BRAKE_LEFT = 6
A_BRAKE_RIGHT = 7
N_ACT = 8
ACTUATOR_NAMES = ('elevator', 'aileron', 'rudder', 'flap', 'throttle', 'nose_wheel_steering',
                  'brake_left', 'brake_right')

# --- environment input (held over a step) ---------------------------------------------------
E_WIND_RWY_MPS = 0     # 0..2 air-mass velocity at the CG, runway frame
E_GUST_RATE_RADPS = 3  # 3..5 angular gust rates (runway-aligned axes)
N_ENV = 6

# --- aero variables (table axes and term multipliers) ---------------------------------------
V_ALPHA_RAD = 0
V_BETA_RAD = 1
V_MACH = 2
V_FLAP_RAD = 3
V_HB = 4
V_ELEVATOR_RAD = 5
V_AILERON_RAD = 6
V_RUDDER_RAD = 7
V_PHAT = 8
V_QHAT = 9
V_RHAT = 10
V_ALPHADOT_HAT = 11
V_ONE = 12
V_ADVANCE_RATIO = 13
N_VARS = 14
VARIABLE_NAMES = ('alpha_rad', 'beta_rad', 'mach', 'flap_rad', 'hb', 'elevator_rad',
                  'aileron_rad', 'rudder_rad', 'phat', 'qhat', 'rhat', 'alphadot_hat', 'one',
                  'advance_ratio')
AXIS_VARIABLES = ('alpha_rad', 'beta_rad', 'mach', 'flap_rad', 'hb', 'elevator_rad',
                  'aileron_rad', 'rudder_rad')
MULTIPLIER_VARIABLES = ('one', 'alpha_rad', 'beta_rad', 'elevator_rad', 'aileron_rad',
                        'rudder_rad', 'phat', 'qhat', 'rhat', 'alphadot_hat')

# aero coefficients
C_LIFT = 0
C_DRAG = 1
C_SIDE = 2
C_ROLL = 3
C_PITCH = 4
C_YAW = 5
N_COEF = 6
COEFFICIENT_NAMES = ('CL', 'CD', 'CY', 'Cl', 'Cm', 'Cn')

# --- the packed aero database (PackedAero.as_tuple in core/aero.py): two flat arrays -------
# floats AF: the variable vector (AF_VARS, N_VARS entries, indexed by the V_* ids), the axis
# weights (AF_WEIGHTS, one per distinct axis), then at offsets the header of AI gives: the
# 2 N_COEF coefficient sums, one value per term, every breakpoint and table value (the
# offsets in AI point into AF itself).
# integers AI: this header, the located axis indices (AI_INDICES, one per distinct axis),
# then the table metadata rows (tables.META_WIDTH each, for the propeller table), the
# distinct axes (tables.AXMETA_WIDTH each), a row per aero term (TR_*), the terms ordered
# by their number of axes (ai[AI_N_BY_DIMS + d] terms with d axes, d = 0..4), and per sum
# (the 2 N_COEF slots) its terms in the order of the database as pairs (term, multiplier
# variable id or -1), ai[AI_N_BY_SLOT + slot] of them.
AF_VARS = 0
AF_WEIGHTS = N_VARS
AI_N_TERMS = 0
AI_N_AXES = 1
AI_META = 2              # offsets into AI of its blocks
AI_AXMETA = 3
AI_TERMS = 4
AI_ORDER = 5
AI_BY_SLOT = 6
AI_SUMS = 7              # offsets into AF of its blocks
AI_TERM_VALUES = 8
AI_N_BY_DIMS = 9         # 9..13
AI_N_BY_SLOT = 14        # 14..25
AI_INDICES = 32
# a term row: number of axes, offset of its values in AF, distinct-axis id, length and
# 0/1 step (1 if the axis has more than one breakpoint) of each axis, the slot of its sum
# (coefficient id, plus N_COEF for an alpha-dot term) and the variable id of its multiplier
# (-1 for an alpha-dot term, summed per unit alpha-dot-hat)
TR_N_DIMS = 0
TR_VALUES = 1
TR_AXES = 2              # 2..5
TR_LENGTHS = 6           # 6..9
TR_STEPS = 10            # 10..13
TR_SLOT = 14
TR_MULTIPLIER = 15
TR_SAME_AXES = 16         # 1: the same axes as the term before it in AI_ORDER
TERM_WIDTH = 17

# --- parameters P (scalars) ------------------------------------------------------------------
P_MASS_KG = 0
P_IXX = 1
P_IYY = 2
P_IZZ = 3
P_IXZ = 4
P_AREA_M2 = 5
P_SPAN_M = 6
P_CHORD_M = 7
P_CG_OFFSET_M = 8        # 8..10 actual CG minus the reference point, body axes
P_MRP_M = 11             # 11..13 aero moment reference point (from the reference point)
P_GE_REF_M = 14          # 14..16 ground-effect reference point (from the reference point)
P_GE_ON = 17
P_HB_FREE = 18
P_GRAVITY_MPS2 = 19
P_GRAVITY_MODEL = 20     # 0 constant, 1 inverse square
P_EARTH_RADIUS_M = 21
P_RUNWAY_ELEVATION_M = 22
P_DT_ISA_K = 23
P_ENGINE_POWER_W = 24
P_PROP_REV_PER_S = 25
P_PROP_DIAMETER_M = 26
P_STATIC_THRUST_N = 27
P_THROTTLE_TAU_S = 28
P_IDLE_FRACTION = 29
P_THRUST_POINT_M = 30    # 30..32
P_THRUST_AXIS = 33       # 33..35
P_PROP_TABLE = 36        # index of the propeller table (-1: no engine)
P_N_TERMS = 37
P_N_LEGS = 38
P_N_POINTS = 39
P_ACT0 = 40              # per actuator: min, max, rate (/s), time constant (s)
NP_ACT = 4
P_BRAKE_TAU_S = P_ACT0 + NP_ACT * N_ACT     # 72
P_V_MIN_MPS = P_BRAKE_TAU_S + 1             # 73 regularising speed of the rate terms
P_STOP_SPEED_MPS = P_V_MIN_MPS + 1          # 74
P_CONTACT_DT_S = P_STOP_SPEED_MPS + 1       # 75 largest sub-step while near the ground
P_LON_PRESSURE = P_CONTACT_DT_S + 1         # 76 0 blended, 1 total, 2 u-w (aero.py)
P_LEG0 = 80

# per leg parameters
LP_ATTACH_M = 0          # 0..2 tire contact point, strut extended, tire unloaded
LP_AXIS = 3              # 3..5 unit vector the wheel moves along when the strut compresses
LP_STROKE_M = 6
LP_GAS_PRELOAD_N = 7
LP_GAS_LENGTH_M = 8      # gas volume at full extension over the pneumatic area
LP_GAS_EXPONENT = 9
LP_KH_COMPRESSION = 10   # N s^2/m^2
LP_KH_REBOUND = 11
LP_DAMPING_LINEAR = 12   # N s/m
LP_SEAL_FRICTION = 13    # fraction of the gas force
LP_FRICTION_SPEED_MPS = 14
LP_TIRE_K = 15
LP_TIRE_C = 16
LP_TIRE_BOTTOM_M = 17
LP_TIRE_K_BOTTOM = 18
LP_MU_PEAK = 19
LP_MU_ROLL = 20
LP_MU_BRAKE = 21
LP_CORNERING = 22        # lateral friction per radian of slip
LP_RELAX_Y_M = 23
LP_LONG_STIFFNESS = 24   # longitudinal friction per unit slip
LP_RELAX_X_M = 25
LP_FRICTION_DAMPING = 26  # s/m
LP_BRAKE_GROUP = 27      # 0 none, 1 left, 2 right
LP_STEERABLE = 28
NP_LEG = 30

# per structure point parameters (after the legs)
SP_POINT_M = 0
SP_STIFFNESS = 3
SP_DAMPING = 4
SP_MU = 5
NP_POINT = 6

# --- outputs y ---------------------------------------------------------------------------------
Y_ALPHA_RAD = 0
Y_BETA_RAD = 1
Y_AIRSPEED_MPS = 2
Y_QBAR_PA = 3
Y_MACH = 4
Y_HB = 5
Y_HEIGHT_CG_M = 6
Y_LOAD_FACTOR = 7        # 7..9 specific force over g0 in body axes, sign flipped (nz=1 level)
Y_OMEGA_DOT = 10         # 10..12 body angular acceleration
Y_V_RWY_MPS = 13         # 13..15 ground velocity in the runway frame
Y_FORCE_AERO_BODY_N = 16  # 16..18
Y_MOMENT_AERO_BODY_NM = 19  # 19..21
Y_THRUST_N = 22
Y_V_AIR_BODY_MPS = 23    # 23..25
Y_GROUND_SPEED_MPS = 26
Y_FORCE_GEAR_BODY_N = 27  # 27..29 sum over legs and points
Y_MOMENT_GEAR_BODY_NM = 30  # 30..32
Y_ALPHADOT_RADPS = 33
Y_LEG0 = 40
# per leg
YL_STROKE_M = 0
YL_STROKE_RATE_MPS = 1
YL_STRUT_FORCE_N = 2
YL_TIRE_DEFLECTION_M = 3
YL_FORCE_VERTICAL_N = 4   # ground normal force (up positive)
YL_FORCE_LONG_N = 5       # along the wheel heading, positive forward on the airplane
YL_FORCE_LAT_N = 6        # across the wheel, positive to the right on the airplane
YL_CONTACT = 7
YL_FORCE_BODY_N = 8       # 8..10 ground force on the tire in body axes
YL_POINT_RWY_M = 11       # 11..13 contact point in the runway frame
NY_LEG = 14
# per structure point
YP_CLEARANCE_M = 0
YP_FORCE_N = 1
YP_POINT_RWY_M = 2       # 2..4
NY_POINT = 5

# --- events -----------------------------------------------------------------------------------
EV_TOUCHDOWN = 1
EV_LIFTOFF = 2
EV_STRIKE = 3
EV_STRIKE_END = 4
EV_STOP = 5
EVENT_NAMES = {EV_TOUCHDOWN: 'touchdown', EV_LIFTOFF: 'liftoff', EV_STRIKE: 'strike',
               EV_STRIKE_END: 'strike_end', EV_STOP: 'stop'}
EVENT_WIDTH = 4          # time (s), type, index, value


def n_state(n_legs: int) -> int:
    """Length of the continuous state vector."""
    return NX_RIGID + NX_LEG * n_legs


def n_params(n_legs: int, n_points: int) -> int:
    """Length of the parameter vector."""
    return P_LEG0 + NP_LEG * n_legs + NP_POINT * n_points


def n_outputs(n_legs: int, n_points: int) -> int:
    """Length of the output vector."""
    return Y_LEG0 + NY_LEG * n_legs + NY_POINT * n_points
