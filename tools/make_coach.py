#!/usr/bin/env python3
"""Writes models/coach/coach.json: the paper's loaded coach (Noge Touring 345 on a Mercedes-Benz
frame, 17,048 kg, 15 DOF; Callejo et al., section 2 and Table 1). Run from the repository root;
the JSON file is committed, so this is needed only to change it.

Only the data of /work/shared/reference/coach-data.md "Published" are the paper's. Everything else
(hardpoints, mass split, inertias, motion ratios) is an estimate; each one carries its reasoning in a
"description" field of the model and in docs/coach.md. Geometry is written for the left side
(y > 0) and mirrored (y -> -y) for the right side.

The static design is closed here, not by trial and error: the air springs' loaded lengths (their
reference lengths, l0 minus the static deflection) follow from a virtual-work balance of each
suspension at the chosen axle loads, and the sprung centre of mass is placed so that the
whole-vehicle axle loads are the chosen split. `python3 tools/make_coach.py --table` also prints
the hardpoint table and the static design figures used in docs/coach.md.

Conventions: ISO 8855 ground axes (x forward, y left, z up), origin on the ground under the front
axle centre, every point at the reference configuration (all joint coordinates 0), SI units.
"""
import json, math, sys

G = 9.81

def r(x, n=5):
    """Round for the file (0.01 mm, 0.01 g, ...); -0.0 becomes 0."""
    v = round(float(x), n)
    return 0.0 if v == 0 else v

def rv(p, n=5):
    return [r(c, n) for c in p]

def mirror(p):
    return [p[0], -p[1], p[2]]

def add(a, b):
    return [a[i] + b[i] for i in range(3)]

def sub(a, b):
    return [a[i] - b[i] for i in range(3)]

def norm(a):
    return math.sqrt(sum(c * c for c in a))

def box_inertia(m, lx, ly, lz):
    """Uniform box about its centre, edges along x, y, z: [Ixx, Iyy, Izz, 0, 0, 0]."""
    return [m * (ly * ly + lz * lz) / 12, m * (lx * lx + lz * lz) / 12, m * (lx * lx + ly * ly) / 12, 0, 0, 0]

# ---------------------------------------------------------------------------------------------
# Published data (paper) and the chosen targets (coach-data.md "To be estimated")
# ---------------------------------------------------------------------------------------------
M_TOTAL = 17048.0            # kg, loaded (paper)
WB = 6.10                    # m, wheelbase (12 m two-axle coaches: about 6.1 m)
TRACK_F = 2.08               # m, front track (2.05-2.10)
TRACK_R = 1.82               # m, rear dual-wheel centre track (1.80-1.85)
DUAL = 0.33                  # m, spacing of the two tires of a dual set
AXLE_SPLIT_F = 6.3 / 17.0    # front share of the static weight (6.3 t front / 10.7 t rear)
H_CG = 1.40                  # m, whole-vehicle centre of mass height, loaded (1.3-1.5)
I_SPRUNG = {"roll": 2.5e4, "pitch": 2.0e5, "yaw": 1.9e5}  # kg m^2 about the sprung com (ranges 2-3e4, 1.5-2.2e5)
LENGTH, WIDTH, HEIGHT = 12.0, 2.55, 3.45   # m, overall (12 m high-deck coach)
OVERHANG_F = 2.70            # m, front overhang (12.0 = 2.70 + 6.10 + 3.20)
X_SPLIT = -WB / 2            # m, bodywork split (torsion joint) at mid-wheelbase
Z_TORSION = 1.00             # m, torsion joint height: frame level

# Tire (assets/tires/truck_315-80R22.5_pac2002.tir)
TIRE_FILE = "../../assets/tires/truck_315-80R22.5_pac2002.tir"
R0 = 0.548                   # UNLOADED_RADIUS
KZ_TIRE = 1.0e6              # VERTICAL_STIFFNESS

# ---------------------------------------------------------------------------------------------
# Table 1: the 19 design parameters, in the paper's order (names fixed), then the cruise speed
# ---------------------------------------------------------------------------------------------
PARAMS = [
    ("k_f", 555555, "N/m", "Table 1 #1: front air spring stiffness k (linear in elongation, paper Fig. 2a)"),
    ("l0_f", 0.2344, "m", "Table 1 #2: front air spring relaxed length l0 (F = k (L - l0); loaded length = l0 - static deflection)"),
    ("c1_f", 19830, "N s/m", "Table 1 #3: front damper, rebound (extension, v > 0) slope for 0 < v <= v11"),
    ("c2_f", 9915, "N s/m", "Table 1 #4: front damper, rebound slope beyond the knee v > v11"),
    ("c3_f", 9915, "N s/m", "Table 1 #5: front damper, compression (v < 0) slope for v22 <= v < 0"),
    ("c4_f", 4957, "N s/m", "Table 1 #6: front damper, compression slope beyond the knee v < v22"),
    ("v11_f", 0.01, "m/s", "Table 1 #7: front damper rebound knee velocity (> 0)"),
    ("v22_f", -0.01, "m/s", "Table 1 #8: front damper compression knee velocity (< 0)"),
    ("k_r", 555555, "N/m", "Table 1 #9: rear air spring stiffness k"),
    ("l0_r", 0.2344, "m", "Table 1 #10: rear air spring relaxed length l0"),
    ("c1_r", 19830, "N s/m", "Table 1 #11: rear damper, rebound slope for 0 < v <= v11"),
    ("c2_r", 9915, "N s/m", "Table 1 #12: rear damper, rebound slope beyond v11"),
    ("c3_r", 9915, "N s/m", "Table 1 #13: rear damper, compression slope for v22 <= v < 0"),
    ("c4_r", 4957, "N s/m", "Table 1 #14: rear damper, compression slope beyond v22"),
    ("v11_r", 0.01, "m/s", "Table 1 #15: rear damper rebound knee velocity (> 0)"),
    ("v22_r", -0.01, "m/s", "Table 1 #16: rear damper compression knee velocity (< 0)"),
    ("k_stab_f", 216000, "N m/rad", "Table 1 #17: front stabilizer bar, angular stiffness between the two bar ends (printed 'N/rad')"),
    ("k_stab_r", 200000, "N m/rad", "Table 1 #18: rear stabilizer bar, angular stiffness between the two bar ends (printed 'N/rad')"),
    ("k_torsion", 300000, "N m/rad", "Table 1 #19: bodywork torsion stiffness, revolute joint about X between the two bodywork halves (printed 'N/rad')"),
    ("v_target", 16.7, "m/s", "not a design parameter: cruise controller target speed (60 km/h); maneuvers replace it"),
    ("knee_band", 0.005, "m/s", "not a design parameter: half-width of the C2 blend at each damper breakpoint (v22, 0, v11); "
     "changes the force by at most 0.071 band |slope change| (3.5 N) and only within the bands; 0 gives the paper's sharp knees"),
]
NOT_DESIGN = ("v_target", "knee_band")
P = {n: v for n, v, _, _ in PARAMS}

# ---------------------------------------------------------------------------------------------
# Masses of everything that is not bodywork (estimates, coach-data.md ranges)
# ---------------------------------------------------------------------------------------------
M_LOWER_ARM = 45.0     # forged lower wishbone of a 7.5 t independent front axle
M_UPPER_ARM = 25.0     # upper wishbone
M_UPRIGHT = 140.0      # steering knuckle, hub bearing unit, brake caliper and carrier
M_WHEEL_F = 170.0      # tire + steel rim 110 kg (coach-data), brake disc and hub flange 60 kg
M_PITMAN = 5.0         # steering-box drop (pitman) arm
M_RELAY = 8.0          # steering relay (bell-crank) lever on the front crossmember
M_STAB_ARM_F = 15.0    # half of the front bar (tube + one arm)
M_AXLE = 1000.0        # rear axle with differential, hubs and brakes (coach-data)
M_WHEELSET = 220.0     # two wheels with tires of 110 kg (coach-data)
M_TRAIL_ARM = 30.0     # rear lower longitudinal link (it carries the front air spring seat)
M_STAB_ARM_R = 15.0    # half of the rear bar

# Unloaded and loaded tire geometry: reference wheel-centre heights at the static tire deflection.
FZ_F = AXLE_SPLIT_F * M_TOTAL * G / 2             # N per front tire
FZ_R = (1 - AXLE_SPLIT_F) * M_TOTAL * G / 4       # N per rear tire (4 tires)
Z_WF = R0 - FZ_F / KZ_TIRE
Z_WR = R0 - FZ_R / KZ_TIRE
X_R = -WB

# ---------------------------------------------------------------------------------------------
# Front hardpoints (left side), double wishbone, kingpin inclination 7 deg, caster 3 deg
# ---------------------------------------------------------------------------------------------
YW_F = TRACK_F / 2
KPI = math.radians(7.0)
CASTER = math.radians(3.0)
LBJ = [0.0, 0.90, 0.36]                 # lower ball joint: inside the rim (rim radius 0.28 m)
KP_LEN = 0.40                           # lower to upper ball joint, vertical span
UBJ = [LBJ[0] - KP_LEN * math.tan(CASTER), LBJ[1] - KP_LEN * math.tan(KPI), LBJ[2] + KP_LEN]
LA_AXIS = [0.0, 0.42, 0.36]             # lower wishbone inner axis (along x): arm horizontal, 0.48 m
LA_PIVOTS = (0.22, -0.22)               # x of its two bushings (display)
UA_AXIS = [0.0, 0.50, 0.72]             # upper wishbone inner axis (along x): 0.35 m, rising outboard
UA_PIVOTS = (0.18, -0.18)
WC_F = [0.0, YW_F, Z_WF]                # wheel centre
SPRING_F_LO = [0.0, 0.74, 0.40]         # air spring seat on the lower wishbone (pedestal), MR ~ 0.64
DAMPER_F_LO = [0.16, 0.80, 0.38]        # damper eye on the lower wishbone, MR ~ 0.76
DAMPER_F_UP = [0.18, 0.72, 0.95]        # damper top on the bodywork (slightly inclined inboard)
PITMAN_PIVOT = [0.85, 0.64, 0.90]       # steering box output shaft (axis +y: positive angle steers left)
PITMAN_END = [0.85, 0.64, 0.68]         # drop-arm ball: 0.22 m below the shaft, drag link fore-aft
STAB_F_PIVOT = [0.52, 0.63, 0.55]       # front bar tube axis (along y), ahead of the axle
STAB_F_END = [0.12, 0.63, 0.55]         # bar arm end (0.40 m lever, pointing rearward)
STAB_F_DROP = [0.12, 0.63, 0.40]        # drop-link eye on the lower wishbone (MR ~ 0.42)

def kingpin_at(z):
    """Point of the kingpin axis (LBJ -> UBJ) at height z."""
    t = (z - LBJ[2]) / (UBJ[2] - LBJ[2])
    return [LBJ[i] + t * (UBJ[i] - LBJ[i]) for i in range(3)]

# Lower steering arms (both uprights) behind the axle, pointing at the rear axle centre (Ackermann).
Z_TRACK_ROD = 0.42
KP_TR = kingpin_at(Z_TRACK_ROD)
ARM_TR = 0.30
_d = [X_R - KP_TR[0], -KP_TR[1]]
_dn = math.hypot(*_d)
STEER_L = [KP_TR[0] + ARM_TR * _d[0] / _dn, KP_TR[1] + ARM_TR * _d[1] / _dn, Z_TRACK_ROD]
# Relay lever on the vehicle centre line (independent front suspensions of coaches steer through a
# bell crank): pivot axis z; a rearward arm whose end carries the inner balls of both track rods,
# so the two wheels see the same linkage (no left/right asymmetry in bump steer); a lateral arm
# driven fore-aft by the drag link from the pitman arm. Both drag-link ends are on the bodywork.
RELAY_PIVOT = [STEER_L[0] + 0.25, 0.0, Z_TRACK_ROD]
RELAY_TIP = [STEER_L[0], 0.0, Z_TRACK_ROD]        # 0.25 m rearward arm: track rods' inner balls
RELAY_DRAG = [STEER_L[0] + 0.25, 0.25, Z_TRACK_ROD]  # 0.25 m arm to the left: drag link eye

# ---------------------------------------------------------------------------------------------
# Rear hardpoints (left side): rigid axle, 2 lower links + V (A) upper links, 4 air springs
# ---------------------------------------------------------------------------------------------
YW_R = TRACK_R / 2
TIRE_IN = YW_R - DUAL / 2
TIRE_OUT = YW_R + DUAL / 2
WC_R = [X_R, YW_R, Z_WR]
AXLE_COM = [X_R, 0.0, Z_WR]
TA_FRONT = [X_R + 0.70, 0.43, 0.30]     # lower link front eye on the bodywork, 0.70 m ahead
TA_REAR = [X_R, 0.43, 0.30]             # lower link eye under the axle tube
SPRING_RA_LO = [X_R + 0.40, 0.43, 0.36] # front air spring seat on the lower link: MR = 0.30/0.70
SPRING_RB_LO = [X_R - 0.45, 0.43, 0.50] # rear air spring seat on the axle carrier behind the axle: MR = 1
VL_BODY = [X_R + 0.75, 0.50, 0.80]      # V-link front eyes on the bodywork
VL_AXLE = [X_R, 0.0, 0.80]              # V apex on top of the differential housing
DAMPER_R = [([X_R + 0.20, 0.52, 0.42], [X_R + 0.22, 0.48, 0.95]),   # (axle eye, bodywork eye)
            ([X_R - 0.20, 0.52, 0.42], [X_R - 0.22, 0.48, 0.95])]
STAB_R_PIVOT = [X_R - 1.15, 0.60, 0.75] # rear bar tube behind the axle
STAB_R_END = [X_R - 0.60, 0.60, 0.75]   # bar arm end (0.55 m lever, pointing forward)
STAB_R_DROP = [X_R - 0.60, 0.60, 0.50]  # drop-link eye on the axle carrier
MR_RA = (TA_FRONT[0] - SPRING_RA_LO[0]) / (TA_FRONT[0] - TA_REAR[0])

# ---------------------------------------------------------------------------------------------
# Front hardpoints as named parameters (not design parameters: the paper's 19 stay the default
# set). The left corner's coordinates; the right corner mirrors them ("-$hp_..._y"), so one
# parameter moves both sides symmetrically. Values rounded as the file rounds points, so the
# model is the same as with literal points.
# ---------------------------------------------------------------------------------------------
HP_WINDOW = 0.02  # m: each hardpoint's design window (bounds) is +-20 mm about its reference value
HARDPOINTS = [  # (parameter prefix, point, coordinates that are parameters, what it is)
    ("hp_lbj", LBJ, "xyz", "lower ball joint (lower wishbone / upright)"),
    ("hp_ubj", UBJ, "xyz", "upper ball joint (upper wishbone / upright)"),
    ("hp_la", LA_AXIS, "yz", "lower wishbone inner axis, a point on it (the axis stays along x)"),
    ("hp_ua", UA_AXIS, "yz", "upper wishbone inner axis, a point on it (the axis stays along x)"),
    ("hp_tro", STEER_L, "xyz", "track rod outer ball (steering arm of the upright)"),
    ("hp_tri", RELAY_TIP, "xz", "track rods' inner ball (relay lever, on the centre line; both rods)"),
]
for prefix, point, coords, what in HARDPOINTS:
    for c in coords:
        i = "xyz".index(c)
        PARAMS.append((prefix + "_" + c, r(point[i]), "m",
                       "front hardpoint, left side (the right mirrors it): " + what + ", " + c + " coordinate "
                       "in ground axes at the reference configuration"))
        NOT_DESIGN = NOT_DESIGN + (prefix + "_" + c,)

# The wishbones' inner axes' inclination in the side view [rad], positive with the axis's front end
# up, as parameters: the axis is [cos, 0, sin] of it (along x at the reference, 0). Inclined
# axes give anti-dive (the wheel centre's path tilts rearward under bump); the window is +-0.05 rad.
HP_ANGLE_WINDOW = 0.05
AXIS_PARAMS = [("hp_la_incl", "lower"), ("hp_ua_incl", "upper")]
for n, which in AXIS_PARAMS:
    PARAMS.append((n, 0.0, "rad", "front hardpoint, both sides: the " + which + " wishbone's inner axis inclination in "
                   "the side view, positive with its front end up (axis [cos, 0, sin] of it in ground axes at the "
                   "reference configuration)"))
    NOT_DESIGN = NOT_DESIGN + (n,)


def incl_axis(name):
    return ["cos($" + name + ")", 0, "sin($" + name + ")"]


def hp(point, side="l"):
    """The point with its hardpoint coordinates as parameter references (mirrored for side r)."""
    for prefix, p, coords, _ in HARDPOINTS:
        if p is point:
            out = rv(point) if side == "l" else rv(mirror(point))
            for c in coords:
                i = "xyz".index(c)
                ref = "$" + prefix + "_" + c
                out[i] = ("-" + ref) if (side == "r" and c == "y") else ref
            return out
    raise KeyError(point)

# ---------------------------------------------------------------------------------------------
# Static design of the front corner: planar (y-z) four-bar kinematics of the double wishbone and
# virtual work for a rotation of the lower wishbone, body fixed, tire load FZ_F at the contact point.
# ---------------------------------------------------------------------------------------------
def rot_x(p, c, a):
    """Rotate point p about the axis along x through c by angle a (y-z plane)."""
    dy, dz = p[1] - c[1], p[2] - c[2]
    return [p[0], c[1] + dy * math.cos(a) - dz * math.sin(a), c[2] + dy * math.sin(a) + dz * math.cos(a)]

def front_pose(theta):
    """Lower-arm angle theta -> functions mapping lower-arm, upper-arm and upright points."""
    L = rot_x(LBJ, LA_AXIS, theta)
    ru = math.hypot(UBJ[1] - UA_AXIS[1], UBJ[2] - UA_AXIS[2])
    d = math.hypot(UBJ[1] - LBJ[1], UBJ[2] - LBJ[2])
    # upper ball joint: circle about UA_AXIS of radius ru at distance d from L (branch near UBJ)
    cy, cz = UA_AXIS[1], UA_AXIS[2]
    dx, dz = L[1] - cy, L[2] - cz
    D = math.hypot(dx, dz)
    a = (ru * ru - d * d + D * D) / (2 * D)
    h = math.sqrt(max(ru * ru - a * a, 0.0))
    my, mz = cy + a * dx / D, cz + a * dz / D
    cands = [(my + h * dz / D, mz - h * dx / D), (my - h * dz / D, mz + h * dx / D)]
    U = min(cands, key=lambda q: math.hypot(q[0] - UBJ[1], q[1] - UBJ[2]))
    phi_u = math.atan2(U[1] - cz, U[0] - cy) - math.atan2(UBJ[2] - cz, UBJ[1] - cy)
    phi = math.atan2(U[1] - L[2], U[0] - L[1]) - math.atan2(UBJ[2] - LBJ[2], UBJ[1] - LBJ[1])
    lower = lambda p: rot_x(p, LA_AXIS, theta)
    upper = lambda p: rot_x(p, UA_AXIS, phi_u)
    def upright(p):
        """Upright point: translate LBJ to L, rotate by phi about x."""
        dy, dz = p[1] - LBJ[1], p[2] - LBJ[2]
        return [p[0], L[1] + dy * math.cos(phi) - dz * math.sin(phi), L[2] + dy * math.sin(phi) + dz * math.cos(phi)]
    return lower, upper, upright

COM_LOWER_ARM = [0.0, 0.62, 0.37]
COM_UPPER_ARM = [-0.01, 0.66, 0.74]
COM_UPRIGHT = [0.0, 0.93, 0.52]

def front_rates(eps=1e-6):
    """Derivatives wrt the lower-arm angle: spring length, damper length, drop point z, contact z, ..."""
    def state(th):
        lo, up, ur = front_pose(th)
        s = norm(sub(lo(SPRING_F_LO), [SPRING_F_LO[0], SPRING_F_LO[1], SPRING_F_LO[2] + 0.15]))
        dmp = norm(sub(DAMPER_F_UP, lo(DAMPER_F_LO)))
        cp = ur([0.0, YW_F, 0.0])[2]
        wc = ur(WC_F)[2]
        return dict(spring=s, damper=dmp, cp=cp, wc=wc, la=lo(COM_LOWER_ARM)[2], ua=up(COM_UPPER_ARM)[2],
                    ur=ur(COM_UPRIGHT)[2], drop=lo(STAB_F_DROP)[2],
                    upright_angle=math.atan2(ur(UBJ)[1] - ur(LBJ)[1], ur(UBJ)[2] - ur(LBJ)[2]))
    a, b = state(eps), state(-eps)
    return {k: (a[k] - b[k]) / (2 * eps) for k in a}

FR = front_rates()
MR_F_SPRING = -FR["spring"] / FR["cp"]   # spring shortening per wheel (contact) rise
MR_F_DAMPER = -FR["damper"] / FR["cp"]
MR_F_DROP = FR["drop"] / FR["cp"]
# 0 = Fz dcp - g sum(m dz) + C_f dl_spring  (C_f: spring compression, > 0)
_work_gravity = G * (M_LOWER_ARM * FR["la"] + M_UPPER_ARM * FR["ua"] + M_UPRIGHT * FR["ur"] + M_WHEEL_F * FR["wc"])
C_F = (_work_gravity - FZ_F * FR["cp"]) / FR["spring"]
L_REF_F = P["l0_f"] - C_F / P["k_f"]
SPRING_F_UP = [SPRING_F_LO[0], SPRING_F_LO[1], SPRING_F_LO[2] + L_REF_F]

# Rear: pure bounce of the axle (links horizontal at the reference, so it is admissible); both
# springs of a side get the same compression C_R (same loaded length).
# 4 FZ_R = g (axle + 2 wheel sets + half of the 2 lower links) + 2 C_R (1 + MR_RA)
C_R = (4 * FZ_R - G * (M_AXLE + 2 * M_WHEELSET + M_TRAIL_ARM)) / (2 * (1 + MR_RA))
L_REF_R = P["l0_r"] - C_R / P["k_r"]
SPRING_RA_UP = [SPRING_RA_LO[0], SPRING_RA_LO[1], SPRING_RA_LO[2] + L_REF_R]
SPRING_RB_UP = [SPRING_RB_LO[0], SPRING_RB_LO[1], SPRING_RB_LO[2] + L_REF_R]

# ---------------------------------------------------------------------------------------------
# Bodies other than the bodywork: (name, mass, com, inertia, shape, description)
# ---------------------------------------------------------------------------------------------
def cyl(radius, length, axis, center):
    return {"type": "cylinder", "radius": r(radius), "length": r(length), "axis": axis, "center": rv(center)}

def box(size, center):
    return {"type": "box", "size": rv(size), "center": rv(center)}

def rod_shape(a, b, t=0.05):
    """Box between two points whose main direction is x, y or z."""
    d = sub(b, a)
    return box([abs(d[0]) or t, abs(d[1]) or t, abs(d[2]) or t], [(a[i] + b[i]) / 2 for i in range(3)])

others = []   # non-bodywork bodies

def side_bodies_front(s):
    m = (lambda p: p) if s == "l" else mirror
    yl = lambda p: m(p)
    wc = m(WC_F)
    return [
        ("lower_arm_f" + s, M_LOWER_ARM, yl(COM_LOWER_ARM), box_inertia(M_LOWER_ARM, 0.30, 0.48, 0.06),
         box([0.44, 0.48, 0.06], yl([0.0, 0.66, 0.36])),
         "lower wishbone (triangle: bushings at x = +-0.22 on the inner axis, ball joint outboard); 45 kg forged arm, estimate"),
        ("upper_arm_f" + s, M_UPPER_ARM, yl(COM_UPPER_ARM), box_inertia(M_UPPER_ARM, 0.25, 0.35, 0.05),
         box([0.36, 0.35, 0.05], yl([-0.01, 0.675, 0.74])),
         "upper wishbone (triangle); 25 kg, estimate"),
        ("upright_f" + s, M_UPRIGHT, yl(COM_UPRIGHT), box_inertia(M_UPRIGHT, 0.25, 0.25, 0.50),
         box([0.20, 0.16, 0.50], yl([-0.01, 0.90, 0.56])),
         "steering knuckle with hub bearing and brake caliper; 140 kg, estimate (corner total 380 kg with wheel and arms, coach-data 350-450)"),
        ("wheel_f" + s, M_WHEEL_F, wc, [11.0, 19.5, 11.0, 0, 0, 0], cyl(R0, 0.318, [0, 1, 0], wc),
         "wheel: 315/80 R22.5 tire on a steel rim (110 kg, coach-data) plus brake disc and hub flange (60 kg); spin inertia 19.5 kg m^2 (tire+rim 18 from a radius of gyration of 0.40 m, disc/hub 1.5), transverse 11 kg m^2"),
    ]

for s in ("l", "r"):
    others += side_bodies_front(s)
others.append(("relay_lever", M_RELAY, [(RELAY_PIVOT[i] * 2 + RELAY_TIP[i] + RELAY_DRAG[i]) / 4 for i in range(3)],
               [0.05, 0.05, 0.08, 0, 0, 0], rod_shape(RELAY_TIP, RELAY_DRAG, 0.04),
               "steering relay (bell-crank) lever on the front crossmember, two 0.25 m arms at right angles; 8 kg, estimate"))
others.append(("pitman_arm", M_PITMAN, [(PITMAN_PIVOT[i] + PITMAN_END[i]) / 2 for i in range(3)], [0.02, 0.02, 0.001, 0, 0, 0],
               rod_shape(PITMAN_PIVOT, PITMAN_END, 0.04),
               "steering box drop (pitman) arm, 0.22 m; its angle is the paper's steering coordinate delta (kinematically driven)"))
for s in ("l", "r"):
    m = (lambda p: p) if s == "l" else mirror
    others.append(("stab_arm_f" + s, M_STAB_ARM_F, m([STAB_F_PIVOT[0], STAB_F_PIVOT[1] / 2, STAB_F_PIVOT[2]]),
                   [0.46, 0.01, 0.46, 0, 0, 0], box([0.05, STAB_F_PIVOT[1], 0.05], m([STAB_F_PIVOT[0], STAB_F_PIVOT[1] / 2, STAB_F_PIVOT[2]])),
                   "half of the front stabilizer bar (tube from the centre to the bushing plus the 0.40 m arm); 15 kg; com on the bar axis (the arm's own offset neglected), so gravity puts no load on the drop link"))
others.append(("rear_axle", M_AXLE, AXLE_COM, [330.0, 40.0, 330.0, 0, 0, 0],
               box([0.30, 2 * (YW_R - 0.05), 0.25], AXLE_COM),
               "rigid rear axle with differential, hubs, drums and brakes (1000 kg, coach-data); carrier brackets for the rear air springs and bar drop links; roll/yaw inertia 330 kg m^2 (hubs and brakes, 2 x 150 kg at 0.85 m, dominate), 40 kg m^2 about its own axis"))
for s in ("l", "r"):
    m = (lambda p: p) if s == "l" else mirror
    wc = m(WC_R)
    others.append(("wheelset_r" + s, M_WHEELSET, wc, [25.8, 36.0, 25.8, 0, 0, 0], cyl(R0, DUAL + 0.318, [0, 1, 0], wc),
                   "dual wheel set: two 315/80 R22.5 tires on steel rims, 2 x 110 kg (coach-data); spin inertia 2 x 18 kg m^2, transverse 2 x (9.9 + 110 x 0.165^2)"))
for s in ("l", "r"):
    m = (lambda p: p) if s == "l" else mirror
    c = [(TA_FRONT[i] + TA_REAR[i]) / 2 for i in range(3)]
    others.append(("lower_link_r" + s, M_TRAIL_ARM, m(c), [0.05, 1.23, 1.23, 0, 0, 0], rod_shape(m(TA_FRONT), m(TA_REAR), 0.08),
                   "rear lower longitudinal link (0.70 m); a body (universal eye on the bodywork, ball eye on the axle: kinematically the massless rod of the layout) only because it carries the front air spring of its side at motion ratio 0.43; 30 kg, estimate"))
for s in ("l", "r"):
    m = (lambda p: p) if s == "l" else mirror
    c = m([STAB_R_PIVOT[0], STAB_R_PIVOT[1] / 2, STAB_R_PIVOT[2]])
    others.append(("stab_arm_r" + s, M_STAB_ARM_R, c, [0.46, 0.01, 0.46, 0, 0, 0], box([0.05, STAB_R_PIVOT[1], 0.05], c),
                   "half of the rear stabilizer bar (tube plus the 0.55 m arm); 15 kg; com on the bar axis"))

M_OTHERS = sum(b[1] for b in others)
M_SPRUNG = M_TOTAL - M_OTHERS

# ---------------------------------------------------------------------------------------------
# Bodywork halves: sprung com from the axle-load split and the com height, then the split.
# ---------------------------------------------------------------------------------------------
X_CG = -WB * (1 - AXLE_SPLIT_F)   # whole vehicle, from the moment balance about the rear axle
XS = (M_TOTAL * X_CG - sum(b[1] * b[2][0] for b in others)) / M_SPRUNG
ZS = (M_TOTAL * H_CG - sum(b[1] * b[2][2] for b in others)) / M_SPRUNG
X_FRONT_END = OVERHANG_F
X_REAR_END = OVERHANG_F - LENGTH
X1 = -0.35    # front half com (driver, entrance, front passengers; geometric middle -0.175)
X2 = -6.45    # rear half com (passengers, luggage, rear engine and gearbox; geometric middle -6.175)
M1 = M_SPRUNG * (XS - X2) / (X1 - X2)
M2 = M_SPRUNG - M1
# inertias: the halves' own moments add to the whole sprung targets minus the parallel-axis terms
PAR = M1 * (X1 - XS) ** 2 + M2 * (X2 - XS) ** 2
L1 = OVERHANG_F - X_SPLIT
L2 = X_SPLIT - X_REAR_END
w1, w2 = M1 * L1 ** 2, M2 * L2 ** 2
I1 = [I_SPRUNG["roll"] * M1 / M_SPRUNG, (I_SPRUNG["pitch"] - PAR) * w1 / (w1 + w2), (I_SPRUNG["yaw"] - PAR) * w1 / (w1 + w2)]
I2 = [I_SPRUNG["roll"] * M2 / M_SPRUNG, (I_SPRUNG["pitch"] - PAR) * w2 / (w1 + w2), (I_SPRUNG["yaw"] - PAR) * w2 / (w1 + w2)]
for I in (I1, I2):
    assert min(I) > 0 and I[0] + I[2] >= I[1] and I[0] + I[1] >= I[2] and I[1] + I[2] >= I[0], I
Z_BODY_BOTTOM = 0.35
BODY_H = HEIGHT - Z_BODY_BOTTOM

bodywork = [
    ("body_front", M1, [X1, 0.0, ZS], I1 + [0, 0, 0],
     box([L1, WIDTH, BODY_H], [(OVERHANG_F + X_SPLIT) / 2, 0, Z_BODY_BOTTOM + BODY_H / 2]),
     f"front half of the bodywork and frame, x from {OVERHANG_F} to {X_SPLIT} m (the paper splits the body in two at a revolute joint about X for its torsion). Mass and com: the sprung mass {M_SPRUNG:.0f} kg (17048 kg minus {M_OTHERS:.0f} kg of suspension, wheels, bars, links) is placed so that the static axle loads are 6.3 t / 10.7 t (of 17.0 t, scaled to 17.048 t) and the whole-vehicle com is {H_CG} m high; the split puts the front-half com at x = {X1} m (estimate). Inertias: the two halves together have roll {I_SPRUNG['roll']:.3g}, pitch {I_SPRUNG['pitch']:.3g}, yaw {I_SPRUNG['yaw']:.3g} kg m^2 about the sprung com (coach-data ranges); roll split by mass, pitch/yaw own parts by m L^2"),
    ("body_rear", M2, [X2, 0.0, ZS], I2 + [0, 0, 0],
     box([L2, WIDTH, BODY_H], [(X_SPLIT + X_REAR_END) / 2, 0, Z_BODY_BOTTOM + BODY_H / 2]),
     f"rear half of the bodywork and frame with the rear engine and gearbox, x from {X_SPLIT} to {X_REAR_END} m; com at x = {X2} m (estimate, behind the geometric middle {r((X_SPLIT + X_REAR_END) / 2, 3)} m because of the engine); see body_front for the mass and inertia reasoning"),
]

def body_json(b):
    name, mass, com, I, shape, desc = b
    return {"name": name, "mass": r(mass, 2), "com": rv(com), "inertia": [r(v, 3) for v in I], "shape": shape, "description": desc}

# ---------------------------------------------------------------------------------------------
# Joints
# ---------------------------------------------------------------------------------------------
joints = [
    {"name": "chassis", "type": "free", "parent": "ground", "child": "body_front",
     "description": "the front bodywork half on a free joint (x, y, z, yaw, pitch, roll of its com)"},
    {"name": "torsion", "type": "revolute", "parent": "body_front", "child": "body_rear",
     "point": rv([X_SPLIT, 0, Z_TORSION]), "axis": [1, 0, 0],
     "description": "bodywork torsion (paper section 2): revolute about X at mid-wheelbase, frame height (estimate), with the torsion spring k_torsion"},
]
for s in ("l", "r"):
    m = (lambda p: p) if s == "l" else mirror
    joints += [
        {"name": "lower_arm_f" + s, "type": "revolute", "parent": "body_front", "child": "lower_arm_f" + s,
         "point": hp(LA_AXIS, s), "axis": incl_axis("hp_la_incl"), "description": "lower wishbone inner axis (bushings at x = +-0.22 m)"},
        {"name": "upper_arm_f" + s, "type": "revolute", "parent": "body_front", "child": "upper_arm_f" + s,
         "point": hp(UA_AXIS, s), "axis": incl_axis("hp_ua_incl"), "description": "upper wishbone inner axis (bushings at x = +-0.18 m)"},
        {"name": "lower_ball_f" + s, "type": "spherical", "parent": "lower_arm_f" + s, "child": "upright_f" + s,
         "point": hp(LBJ, s), "description": "lower ball joint (tree joint of the upright)"},
        {"name": "upper_ball_f" + s, "type": "spherical", "parent": "upper_arm_f" + s, "child": "upright_f" + s,
         "point": hp(UBJ, s), "description": "upper ball joint (cut joint: closes the wishbone loop); kingpin inclination 7 deg, caster 3 deg"},
        {"name": "spin_f" + s, "type": "revolute", "parent": "upright_f" + s, "child": "wheel_f" + s,
         "point": rv(m(WC_F)), "axis": [0, 1, 0], "description": "wheel spin (positive rolls forward)"},
    ]
joints.append({"name": "relay", "type": "revolute", "parent": "body_front", "child": "relay_lever",
               "point": rv(RELAY_PIVOT), "axis": [0, 0, 1],
               "description": "relay lever pivot on the vehicle centre line (axis z)"})
joints.append({"name": "pitman", "type": "revolute", "parent": "body_front", "child": "pitman_arm",
               "point": rv(PITMAN_PIVOT), "axis": [0, 1, 0],
               "description": "steering box output: the paper's steering coordinate delta; axis +y so that a positive angle swings the arm end rearward, which through the drag link and the relay lever steers left (positive yaw)"})
for s in ("l", "r"):
    m = (lambda p: p) if s == "l" else mirror
    joints.append({"name": "stab_f" + s, "type": "revolute", "parent": "body_front", "child": "stab_arm_f" + s,
                   "point": rv(m(STAB_F_PIVOT)), "axis": [0, 1, 0], "description": "front stabilizer bar bushing (common axis along y)"})
joints.append({"name": "axle", "type": "free", "parent": "body_rear", "child": "rear_axle",
               "description": "rear axle relative to the rear bodywork half; the four links leave bounce and roll"})
for s in ("l", "r"):
    m = (lambda p: p) if s == "l" else mirror
    joints += [
        {"name": "lower_link_front_r" + s, "type": "universal", "parent": "body_rear", "child": "lower_link_r" + s,
         "point": rv(m(TA_FRONT)), "axis": [0, 1, 0], "x_axis": [0, 0, 1],
         "description": "lower link front eye on the bodywork: pitch then yaw (no spin about the link axis, so the link body adds no freedom)"},
        {"name": "lower_link_rear_r" + s, "type": "spherical", "parent": "lower_link_r" + s, "child": "rear_axle",
         "point": rv(m(TA_REAR)), "description": "lower link ball eye under the axle tube (cut joint)"},
    ]
for s in ("l", "r"):
    m = (lambda p: p) if s == "l" else mirror
    joints.append({"name": "spin_r" + s, "type": "revolute", "parent": "rear_axle", "child": "wheelset_r" + s,
                   "point": rv(m(WC_R)), "axis": [0, 1, 0], "description": "dual wheel set spin (positive rolls forward)"})
for s in ("l", "r"):
    m = (lambda p: p) if s == "l" else mirror
    joints.append({"name": "stab_r" + s, "type": "revolute", "parent": "body_rear", "child": "stab_arm_r" + s,
                   "point": rv(m(STAB_R_PIVOT)), "axis": [0, 1, 0], "description": "rear stabilizer bar bushing (common axis along y)"})

# ---------------------------------------------------------------------------------------------
# Constraints (massless rods)
# ---------------------------------------------------------------------------------------------
constraints = [
    {"name": "drag_link", "type": "distance", "body_a": "pitman_arm", "point_a": rv(PITMAN_END),
     "body_b": "relay_lever", "point_b": rv(RELAY_DRAG),
     "description": "drag link, fore-aft, from the pitman arm ball to the lateral arm of the relay lever (both ends on the bodywork: no bump steer from it)"},
    {"name": "track_rod_l", "type": "distance", "body_a": "relay_lever", "point_a": hp(RELAY_TIP),
     "body_b": "upright_fl", "point_b": hp(STEER_L),
     "description": "left track rod from the relay lever's rearward arm to the lower steering arm (0.30 m behind the kingpin, aimed at the rear axle centre: Ackermann)"},
    {"name": "track_rod_r", "type": "distance", "body_a": "relay_lever", "point_a": hp(RELAY_TIP),
     "body_b": "upright_fr", "point_b": hp(STEER_L, "r"),
     "description": "right track rod, the mirror image of the left one"},
]
for s in ("l", "r"):
    m = (lambda p: p) if s == "l" else mirror
    constraints.append({"name": "drop_link_f" + s, "type": "distance", "body_a": "stab_arm_f" + s, "point_a": rv(m(STAB_F_END)),
                        "body_b": "lower_arm_f" + s, "point_b": rv(m(STAB_F_DROP)), "description": "front bar drop link"})
for s in ("l", "r"):
    m = (lambda p: p) if s == "l" else mirror
    constraints.append({"name": "v_link_r" + s, "type": "distance", "body_a": "body_rear", "point_a": rv(m(VL_BODY)),
                        "body_b": "rear_axle", "point_b": rv(VL_AXLE),
                        "description": "upper V-link (A-link) arm: from the bodywork ahead and outboard to the top of the differential housing; lateral and pitch location"})
for s in ("l", "r"):
    m = (lambda p: p) if s == "l" else mirror
    constraints.append({"name": "drop_link_r" + s, "type": "distance", "body_a": "stab_arm_r" + s, "point_a": rv(m(STAB_R_END)),
                        "body_b": "rear_axle", "point_b": rv(m(STAB_R_DROP)), "description": "rear bar drop link"})

# ---------------------------------------------------------------------------------------------
# Forces
# ---------------------------------------------------------------------------------------------
def knee(axle):
    return dict({k: f"${k}_{axle}" for k in ("c1", "c2", "c3", "c4", "v11", "v22")}, smoothing="$knee_band")

forces = []
for s in ("l", "r"):
    m = (lambda p: p) if s == "l" else mirror
    forces.append({"name": "spring_f" + s, "type": "spring_damper", "body_a": "body_front", "point_a": rv(m(SPRING_F_UP)),
                   "body_b": "lower_arm_f" + s, "point_b": rv(m(SPRING_F_LO)), "stiffness": "$k_f", "free_length": "$l0_f",
                   "description": f"front air spring on the lower wishbone, motion ratio {MR_F_SPRING:.3f} (wheel rate {P['k_f'] * MR_F_SPRING ** 2:.0f} N/m); reference length {L_REF_F:.4f} m = l0 - static deflection ({C_F:.0f} N static compression, virtual-work balance in tools/make_coach.py)"})
    forces.append({"name": "damper_f" + s, "type": "spring_damper", "body_a": "body_front", "point_a": rv(m(DAMPER_F_UP)),
                   "body_b": "lower_arm_f" + s, "point_b": rv(m(DAMPER_F_LO)), "damper": knee("f"),
                   "description": f"front damper (paper Fig. 2b knee damper), motion ratio {MR_F_DAMPER:.3f}"})
for s in ("l", "r"):
    m = (lambda p: p) if s == "l" else mirror
    forces.append({"name": "spring_r" + s + "_front", "type": "spring_damper", "body_a": "body_rear", "point_a": rv(m(SPRING_RA_UP)),
                   "body_b": "lower_link_r" + s, "point_b": rv(m(SPRING_RA_LO)), "stiffness": "$k_r", "free_length": "$l0_r",
                   "description": f"rear air spring ahead of the axle, on the lower link at motion ratio {MR_RA:.3f}; reference length {L_REF_R:.4f} m = l0 - static deflection ({C_R:.0f} N)"})
    forces.append({"name": "spring_r" + s + "_rear", "type": "spring_damper", "body_a": "body_rear", "point_a": rv(m(SPRING_RB_UP)),
                   "body_b": "rear_axle", "point_b": rv(m(SPRING_RB_LO)), "stiffness": "$k_r", "free_length": "$l0_r",
                   "description": f"rear air spring behind the axle, on the axle carrier (motion ratio 1); reference length {L_REF_R:.4f} m ({C_R:.0f} N)"})
    for k, (lo, up) in enumerate(DAMPER_R):
        forces.append({"name": "damper_r" + s + ("_front", "_rear")[k], "type": "spring_damper", "body_a": "body_rear",
                       "point_a": rv(m(up)), "body_b": "rear_axle", "point_b": rv(m(lo)), "damper": knee("r"),
                       "description": "rear damper (knee damper), on the axle, nearly vertical"})
forces += [
    {"name": "stab_f", "type": "torsion_spring", "body_a": "stab_arm_fl", "body_b": "stab_arm_fr", "axis": [0, 1, 0],
     "stiffness": "$k_stab_f", "description": "front stabilizer bar: angular spring between the two bar ends (bending neglected, paper section 2)"},
    {"name": "stab_r", "type": "torsion_spring", "body_a": "stab_arm_rl", "body_b": "stab_arm_rr", "axis": [0, 1, 0],
     "stiffness": "$k_stab_r", "description": "rear stabilizer bar: angular spring between the two bar ends"},
    {"name": "torsion", "type": "joint_spring_damper", "joint": "torsion", "coordinate": "angle", "stiffness": "$k_torsion",
     "neutral": 0, "damping": 4000,
     "description": "bodywork torsion spring; damping 4000 N m s/rad is about 5 % of critical for the relative roll of the halves (estimate)"},
]
TIRES = [("fl", "wheel_fl", WC_F, "left"), ("fr", "wheel_fr", mirror(WC_F), "right"),
         ("rl_inner", "wheelset_rl", [X_R, TIRE_IN, Z_WR], "left"), ("rl_outer", "wheelset_rl", [X_R, TIRE_OUT, Z_WR], "left"),
         ("rr_inner", "wheelset_rr", [X_R, -TIRE_IN, Z_WR], "right"), ("rr_outer", "wheelset_rr", [X_R, -TIRE_OUT, Z_WR], "right")]
for name, body, c, side in TIRES:
    forces.append({"name": name, "type": "tire", "body": body, "center": rv(c), "axis": [0, 1, 0], "side": side,
                   "property_file": TIRE_FILE})
for s in ("l", "r"):
    forces.append({"name": "drive_r" + s, "type": "drive_torque", "controller": "cruise", "wheel": "wheelset_r" + s,
                   "carrier": "rear_axle", "axis": [0, 1, 0], "description": "half of the cruise controller torque (open differential)"})

# ---------------------------------------------------------------------------------------------
# Model
# ---------------------------------------------------------------------------------------------
doc = {
    "name": "coach (Noge Touring 345, loaded)",
    "description": "The loaded coach of Callejo, Garcia de Jalon, Luque, Alvarez (section 2, Table 1): 17,048 kg, 15 DOF. Two-half bodywork with a torsion spring, front double wishbones with air springs, dampers and a stabilizer bar, steering by a driven pitman arm, drag link, relay lever and two track rods, rigid rear axle on four links with four air springs, four dampers and a bar, dual rear wheels, six PAC2002 tires, PI cruise control. Written by tools/make_coach.py; estimates and checks in docs/coach.md.",
    "units": "SI",
    "gravity": [0, 0, -9.81],
    "parameters": {n: dict({"value": v, "unit": u, "description": d}, **({"design": False} if n in NOT_DESIGN else {}),
                           **({"lower": r(v - HP_ANGLE_WINDOW), "upper": r(v + HP_ANGLE_WINDOW)} if n.endswith("_incl")
                              else {"lower": r(v - HP_WINDOW), "upper": r(v + HP_WINDOW)} if n.startswith("hp_") else {}))
                   for n, v, u, d in PARAMS},
    "bodies": [body_json(b) for b in bodywork + others],
    "joints": joints,
    "constraints": constraints,
    "drivers": [{"name": "steering", "joint": "pitman", "function": {"type": "constant", "value": 0},
                 "description": "steering actuator angle delta [rad]; maneuvers replace the function"}],
    "forces": forces,
    "road": {"mu": 1.0, "description": "flat road; maneuvers add the speed bumps"},
    "controllers": [{"name": "cruise", "type": "speed_pi", "body": "body_front", "target_speed": "$v_target",
                     "kp": 20000, "ki": 10000, "torque_limit": 30000,
                     "description": "PI speed control (paper: constant speed in both maneuvers); torque at the rear axle: kp 2e4 N m/(m/s) is a 0.45 s time constant for 17 t on 0.53 m wheels, ki 1e4 N m/m makes it about critically damped; limit 3e4 N m (about 0.33 g)"}],
    "vehicle": {"bodywork": "body_front",
                "steering": {"joint": "pitman", "coordinate": "angle"},
                "cyclic": [{"joint": "chassis", "coordinate": "x"}, {"joint": "chassis", "coordinate": "y"},
                           {"joint": "chassis", "coordinate": "yaw"}, {"joint": "spin_fl"}, {"joint": "spin_fr"},
                           {"joint": "spin_rl"}, {"joint": "spin_rr"}],
                "spin": [{"joint": "spin_fl"}, {"joint": "spin_fr"}, {"joint": "spin_rl"}, {"joint": "spin_rr"}],
                "steering_ratio": 18.0,
                "sprung": ["body_front", "body_rear"],
                "description": "bodywork = front half (its motion is reported); cyclic = coordinates free in steady running; sprung = the two halves (vehicle.sprung.roll|pitch); steering_ratio = steering-wheel angle per pitman-arm angle of the steering box (estimate: recirculating-ball boxes of coaches 17-22; with the linkage's 1.36 the overall ratio is about 24.5)"},
    # Measuring points (docs/coach.md, "Measuring points"): positions of a 12 m high-decker coach
    # (bodywork from x = 2.7 m to -9.3 m), estimates; the driver sits on the left (y > 0).
    "points": [
        {"name": "cg", "body": "body_rear", "position": "cg", "accelerometer": True,
         "description": "the whole vehicle's centre of mass at the reference configuration (computed from the bodies), fixed to the rear half, where it lies; an accelerometer there reads specific force in body_rear's axes"},
        {"name": "driver_seat", "body": "body_front", "position": [2.0, 0.65, 1.55],
         "description": "driver's seat H-point (estimate): 0.7 m behind the front end, 2.0 m ahead of the front axle, left of the centre line, 1.55 m above the road (driver floor about 1.0 m)"},
        {"name": "front_passenger", "body": "body_front", "position": [1.2, -0.75, 2.25],
         "description": "first passenger row, right window seat, H-point (estimate): passenger floor about 1.8 m above the road on a high-decker"},
        {"name": "rear_passenger", "body": "body_rear", "position": [-8.3, 0.75, 2.25],
         "description": "last passenger row, left window seat, H-point (estimate): 2.2 m behind the rear axle, 1.0 m ahead of the rear end"},
    ],
    "run": {"t_end": 2.0, "dt_out": 0.01, "rtol": 1e-6, "atol": 1e-8},
}

def design_summary():
    f_front_sprung = (2 * FZ_F / G - 2 * (M_UPRIGHT + M_WHEEL_F) - M_LOWER_ARM - M_UPPER_ARM)  # rough
    kw_f = P["k_f"] * MR_F_SPRING ** 2
    kr_f = 1 / (1 / kw_f + 1 / KZ_TIRE)
    kw_r = P["k_r"] * (1 + MR_RA ** 2)               # per side: 2 springs
    kr_r = 1 / (1 / kw_r + 1 / (2 * KZ_TIRE))
    m_r_sprung = 4 * FZ_R / G - M_AXLE - 2 * M_WHEELSET - M_TRAIL_ARM
    lines = [
        f"sprung mass {M_SPRUNG:.1f} kg (front half {M1:.1f}, rear half {M2:.1f}); other bodies {M_OTHERS:.1f} kg",
        f"sprung com x {XS:.4f} z {ZS:.4f}; whole-vehicle com x {X_CG:.4f} z {H_CG}",
        f"static tire loads: front {FZ_F:.1f} N each, rear {FZ_R:.1f} N each; wheel centres z {Z_WF:.5f} / {Z_WR:.5f}",
        f"front MR spring {MR_F_SPRING:.4f}, damper {MR_F_DAMPER:.4f}, drop link {MR_F_DROP:.4f}; spring compression {C_F:.1f} N, loaded length {L_REF_F:.5f}",
        f"rear MR front spring {MR_RA:.4f}; compression per spring {C_R:.1f} N, loaded length {L_REF_R:.5f}",
        f"front ride rate per side {kr_f:.0f} N/m, sprung {f_front_sprung / 2:.0f} kg -> {math.sqrt(kr_f / (f_front_sprung / 2)) / (2 * math.pi):.2f} Hz (uncoupled)",
        f"rear ride rate per side {kr_r:.0f} N/m, sprung {m_r_sprung / 2:.0f} kg -> {math.sqrt(kr_r / (m_r_sprung / 2)) / (2 * math.pi):.2f} Hz (uncoupled)",
        f"half inertias front {[round(v) for v in I1]}, rear {[round(v) for v in I2]}, parallel-axis {PAR:.0f}",
        f"kingpin: LBJ {rv(LBJ, 4)} UBJ {rv(UBJ, 4)}; steering arm lower {rv(STEER_L, 4)}",
    ]
    return lines

def hardpoint_table():
    rows = [("wheel centre front", "wheel_f / upright_f", WC_F), ("lower wishbone inner axis (along x)", "body_front / lower_arm_f", LA_AXIS),
            ("upper wishbone inner axis (along x)", "body_front / upper_arm_f", UA_AXIS), ("lower ball joint", "lower_arm_f / upright_f", LBJ),
            ("upper ball joint", "upper_arm_f / upright_f", UBJ), ("front air spring, lower seat", "lower_arm_f", SPRING_F_LO),
            ("front air spring, upper seat", "body_front", SPRING_F_UP), ("front damper, lower eye", "lower_arm_f", DAMPER_F_LO),
            ("front damper, upper eye", "body_front", DAMPER_F_UP), ("relay lever pivot (axis z)", "body_front / relay_lever", RELAY_PIVOT),
            ("relay lever rearward arm end (track rods)", "relay_lever", RELAY_TIP), ("relay lever lateral arm end (drag link)", "relay_lever", RELAY_DRAG),
            ("pitman shaft (axis +y)", "body_front / pitman_arm", PITMAN_PIVOT), ("pitman arm ball", "pitman_arm", PITMAN_END),
            ("lower steering arm (track rod)", "upright_f", STEER_L), ("front bar bushing (axis y)", "body_front / stab_arm_f", STAB_F_PIVOT),
            ("front bar arm end", "stab_arm_f", STAB_F_END), ("front drop link eye", "lower_arm_f", STAB_F_DROP),
            ("bodywork torsion joint (axis x)", "body_front / body_rear", [X_SPLIT, 0, Z_TORSION]),
            ("rear wheel set centre", "rear_axle / wheelset_r", WC_R), ("rear inner tire centre", "wheelset_r", [X_R, TIRE_IN, Z_WR]),
            ("rear outer tire centre", "wheelset_r", [X_R, TIRE_OUT, Z_WR]),
            ("lower link front eye (universal)", "body_rear / lower_link_r", TA_FRONT), ("lower link rear eye (ball)", "lower_link_r / rear_axle", TA_REAR),
            ("V-link front eye", "body_rear", VL_BODY), ("V-link apex (both links)", "rear_axle", VL_AXLE),
            ("rear air spring ahead, lower seat", "lower_link_r", SPRING_RA_LO), ("rear air spring ahead, upper seat", "body_rear", SPRING_RA_UP),
            ("rear air spring behind, lower seat", "rear_axle", SPRING_RB_LO), ("rear air spring behind, upper seat", "body_rear", SPRING_RB_UP),
            ("rear damper ahead, axle / body eye", "rear_axle / body_rear", DAMPER_R[0][0] + DAMPER_R[0][1]),
            ("rear damper behind, axle / body eye", "rear_axle / body_rear", DAMPER_R[1][0] + DAMPER_R[1][1]),
            ("rear bar bushing (axis y)", "body_rear / stab_arm_r", STAB_R_PIVOT), ("rear bar arm end", "stab_arm_r", STAB_R_END),
            ("rear drop link eye", "rear_axle", STAB_R_DROP)]
    out = ["| point | body | x [m] | y [m] | z [m] |", "|---|---|---|---|---|"]
    for name, body, p in rows:
        if len(p) == 6:
            out.append(f"| {name} | {body} | {p[0]:.3f} / {p[3]:.3f} | {p[1]:.3f} / {p[4]:.3f} | {p[2]:.3f} / {p[5]:.3f} |")
        else:
            out.append(f"| {name} | {body} | {p[0]:.4f} | {p[1]:.4f} | {p[2]:.4f} |")
    return out

if __name__ == "__main__":
    with open("models/coach/coach.json", "w") as f:
        json.dump(doc, f, indent=1, ensure_ascii=False)
        f.write("\n")
    if "--table" in sys.argv:
        print("\n".join(design_summary()))
        print()
        print("\n".join(hardpoint_table()))
