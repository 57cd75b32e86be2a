#!/usr/bin/env python3
"""Generates takt's built-in demo cells (`takt demo`), deterministically.

    python3 assets/cells/generate.py          # from the repository root (or anywhere)

writes, next to this script:

- p1.cell.json … p4.cell.json: spot-welding stations on a car body-in-white (BIW)
  with the paper's problem sizes (Touzani et al., RA-L 2021: 10, 20, 30 targets for
  3 robots and 50 targets for 6 robots, FANUC R-2000iC/165F);
- shared2.cell.json: two robots facing each other across one welding table, 8 of its
  16 spots in the middle where both may weld (robot–robot coordination decides the
  cycle);
- panel245.cell.json: the RoboTSP "Airbus panel" (245 drilling targets as rays,
  Suárez-Ruiz et al., ICRA 2018, BSD-3-Clause), read from
  ../shared/bench/robotsp/airbus_panel_targets_245.csv (relative to the repository
  root) and mapped onto one R-2000iC/165F.

Only the standard library is used, and the output depends on nothing but this file
and the CSV: running it twice gives byte-identical files. Units are the cell file's:
millimetres and degrees; `wpr` is FANUC's W, P, R with R = Rz(r)·Ry(p)·Rx(w), and a
target's z axis is the tool's approach direction (the direction the gun moves to
weld: it points into the sheet).

# The body-in-white (world frame; x along the car, front at +x; y across; z up)

A simplified car body of 4200 mm × 1700 mm on a fixture: floor pan top at z = 880,
side sills y = ±(700..850), z = 750..950, A/B/C pillars on the sills, roof rails at
z = 1940..2040, front/rear roof headers and a roof bow (no roof panel: the roof is
loaded in a later station), dash panel, front rails and strut towers, rear floor,
rear wheelhouses and back panel, and a central tunnel. Every part is a box (pillars
tilted where the real ones are). Spots sit 10 mm off the sheet on the outside, on
flanges and seams, and approach along the sheet normal.

Robots stand on the floor facing the body: on the −y side at y = −2200 with base
W,P,R = [0, 0, 90] (their x axis points +y), on the +y side at y = +2200 with
[0, 0, −90]. With a 2655 mm reach a robot covers its own side and the middle of the
body but not the far side, so reach splits most of the work; a few spots are also
restricted by a `robots` list.
"""

import csv
import json
import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
PANEL_CSV = os.path.join(REPO, "..", "shared", "bench", "robotsp", "airbus_panel_targets_245.csv")
PANEL_CSV_NAME = "../shared/bench/robotsp/airbus_panel_targets_245.csv"

MODEL = "fanuc-r2000ic-165f"
# A servo spot-welding gun: TCP (fixed electrode tip) 450 mm out along the flange z.
GUN = {"xyz": [0, 0, 450], "wpr": [0, 0, 0]}
# Tucked home: upper arm leaning back, forearm raised, gun pointing forward-down,
# well clear of the body (J2 −30, J3 +15, J5 −105: inside J2 −60/+76, J3 −79/+180,
# J5 ±125).
HOME = [0, -30, 15, 0, -105, 0]
SETTINGS = {"alpha": 1, "beta": 1, "metric": "trapezoid", "safety_margin": 50, "seed": 1, "seconds": 10}
SOURCE = "assets/cells/generate.py"
STANDOFF = 10.0  # mm between a spot and its sheet
SPIN = 45  # most spots: the gun may turn about its electrode axis in 45° steps

ROBOT_Y = 2200.0  # |y| of the robot bases


# --------------------------------------------------------------------------- vectors


def unit(v):
    n = math.sqrt(sum(c * c for c in v))
    return [c / n for c in v]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def dot(a, b):
    return sum(x * y for x, y in zip(a, b))


def add(a, b, k=1.0):
    return [x + k * y for x, y in zip(a, b)]


def wpr_from_axes(x, y, z):
    """W, P, R (deg) of the rotation whose columns are the unit vectors x, y, z."""
    # R = Rz(r)·Ry(p)·Rx(w): R[2][0] = −sin p, R[2][1] = cos p sin w, R[2][2] = cos p cos w,
    # R[1][0] = sin r cos p, R[0][0] = cos r cos p.
    r20, r21, r22, r10, r00 = x[2], y[2], z[2], x[1], x[0]
    p = math.asin(max(-1.0, min(1.0, -r20)))
    if abs(math.cos(p)) > 1e-9:
        w = math.atan2(r21, r22)
        r = math.atan2(r10, r00)
    else:  # gimbal lock (P = ±90°): put everything into R
        w = 0.0
        r = math.atan2(-y[0], y[1])
    return [math.degrees(w), math.degrees(p), math.degrees(r)]


def frame_wpr(z, x_hint):
    """W, P, R of a frame with z axis `z` and x axis as close to `x_hint` as possible."""
    z = unit(z)
    x = add(x_hint, z, -dot(x_hint, z))
    if math.sqrt(dot(x, x)) < 1e-6:
        x = add([1.0, 0.0, 0.0], z, -z[0])
        if math.sqrt(dot(x, x)) < 1e-6:
            x = add([0.0, 1.0, 0.0], z, -z[1])
    x = unit(x)
    y = cross(z, x)
    return wpr_from_axes(x, y, z)


def num(v, digits):
    """A number rounded to `digits` decimals, as an int when it is integral."""
    v = round(v, digits)
    if v == 0:
        return 0
    if v == int(v) and abs(v) < 1e15:
        return int(v)
    return v


def nums(vs, digits):
    return [num(v, digits) for v in vs]


# --------------------------------------------------------------------------- obstacles


def box(name, center, size, wpr=None):
    shape = {"center": nums(center, 1), "size": nums(size, 1)}
    if wpr is not None and any(abs(a) > 1e-9 for a in wpr):
        shape["wpr"] = nums(wpr, 3)
    return {"name": name, "box": shape}


def beam(name, p0, p1, size_x, size_y, extend=0.0):
    """A box from point p0 to point p1 (its local z axis), cross-section size_x × size_y
    (local x stays in the plane spanned by world x and the beam), lengthened by
    `extend` at both ends so that it overlaps the parts it joins."""
    d = add(p1, p0, -1.0)
    length = math.sqrt(dot(d, d))
    z = unit(d)
    center = [(a + b) / 2 for a, b in zip(p0, p1)]
    return box(name, center, [size_x, size_y, length + 2 * extend], frame_wpr(z, [1.0, 0.0, 0.0]))


# Key dimensions of the body (mm).
SILL_Y0, SILL_Y1 = 700.0, 850.0  # inner / outer face of the sills
SILL_Z0, SILL_Z1 = 750.0, 950.0
FLOOR_Z = 880.0  # floor pan top
PILLAR_Y0, PILLAR_Y1 = 700.0, 820.0  # inner / outer face of the pillars
B_X = 80.0  # B-pillar: x = −80..80
B_TOP = 1940.0
ROOF_Z0, ROOF_Z1 = 1940.0, 2040.0
RAIL_Y0, RAIL_Y1 = 640.0, 800.0  # roof rails, inner / outer face
A_LOW = ((1100.0, SILL_Z1), (1100.0, 1400.0))  # hinge pillar axis (x, z), 200 wide in x
A_UP = ((1100.0, 1400.0), (650.0, ROOF_Z0 + 40.0))  # upper A-pillar axis
C_AX = ((-1400.0, SILL_Z1), (-1050.0, ROOF_Z0 + 40.0))  # C-pillar axis
TUNNEL = (-600.0, 1200.0, 125.0, 1000.0)  # x0, x1, half width, top z
FRONT_RAIL = (1300.0, 2100.0, 450.0, 60.0, 720.0, 880.0)  # x0, x1, y centre, half width, z0, z1
STRUT = (1425.0, 1675.0, 450.0, 650.0, FLOOR_Z, 1220.0)  # x0, x1, y0, y1, z0, z1
REAR_FLOOR = (-2100.0, -1500.0, 650.0, 880.0, 920.0)  # x0, x1, half width, z0, z1
WHEELHOUSE = (-2050.0, -1350.0, 550.0, 750.0, 900.0, 1200.0)  # x0, x1, y0, y1, z0, z1


def sym(v0, v1):
    """Centre and size of the interval v0..v1."""
    return (v0 + v1) / 2, abs(v1 - v0)


def body_obstacles():
    """The body-in-white and its fixture, as boxes."""
    obs = [
        box("fixture", [0, 0, 360], [3200, 900, 720]),
        box("floor_pan", [0, 0, FLOOR_Z - 20], [3000, 2 * SILL_Y0, 40]),
    ]
    tx0, tx1, thw, ttop = TUNNEL
    obs.append(box("tunnel", [sym(tx0, tx1)[0], 0, sym(FLOOR_Z, ttop)[0]], [tx1 - tx0, 2 * thw, ttop - FLOOR_Z]))
    for s, side in ((-1, "right"), (1, "left")):
        yc, ys = sym(s * SILL_Y0, s * SILL_Y1)
        zc, zs = sym(SILL_Z0, SILL_Z1)
        obs.append(box(f"sill_{side}", [0, yc, zc], [3000, ys, zs]))
        pyc, pys = sym(s * PILLAR_Y0, s * PILLAR_Y1)
        (ax, az0), (_, az1) = A_LOW
        obs.append(box(f"a_pillar_lower_{side}", [ax, pyc, sym(az0, az1)[0]], [200, pys, az1 - az0]))
        (ux0, uz0), (ux1, uz1) = A_UP
        obs.append(beam(f"a_pillar_upper_{side}", [ux0, pyc, uz0], [ux1, pyc, uz1], 130, pys, extend=40))
        obs.append(box(f"b_pillar_{side}", [0, pyc, sym(SILL_Z1, B_TOP)[0]], [2 * B_X, pys, B_TOP - SILL_Z1]))
        (cx0, cz0), (cx1, cz1) = C_AX
        obs.append(beam(f"c_pillar_{side}", [cx0, pyc, cz0], [cx1, pyc, cz1], 180, pys, extend=20))
        ryc, rys = sym(s * RAIL_Y0, s * RAIL_Y1)
        obs.append(box(f"roof_rail_{side}", [-200, ryc, sym(ROOF_Z0, ROOF_Z1)[0]], [1800, rys, ROOF_Z1 - ROOF_Z0]))
        fx0, fx1, fyc, fhw, fz0, fz1 = FRONT_RAIL
        obs.append(box(f"front_rail_{side}", [sym(fx0, fx1)[0], s * fyc, sym(fz0, fz1)[0]], [fx1 - fx0, 2 * fhw, fz1 - fz0]))
        sx0, sx1, sy0, sy1, sz0, sz1 = STRUT
        obs.append(box(f"strut_tower_{side}", [sym(sx0, sx1)[0], s * sym(sy0, sy1)[0], sym(sz0, sz1)[0]], [sx1 - sx0, sy1 - sy0, sz1 - sz0]))
        wx0, wx1, wy0, wy1, wz0, wz1 = WHEELHOUSE
        obs.append(box(f"rear_wheelhouse_{side}", [sym(wx0, wx1)[0], s * sym(wy0, wy1)[0], sym(wz0, wz1)[0]], [wx1 - wx0, wy1 - wy0, wz1 - wz0]))
    obs += [
        box("front_header", [680, 0, 2000], [100, 2 * RAIL_Y1, 60]),
        box("roof_bow", [-200, 0, 2010], [80, 2 * RAIL_Y1, 40]),
        box("rear_header", [-1080, 0, 2000], [100, 2 * RAIL_Y1, 60]),
        box("dash_panel", [1160, 0, 1150], [60, 2 * SILL_Y0, 540]),
        box("radiator_support", [2060, 0, 950], [80, 1100, 300]),
    ]
    rx0, rx1, rhw, rz0, rz1 = REAR_FLOOR
    obs.append(box("rear_floor", [sym(rx0, rx1)[0], 0, sym(rz0, rz1)[0]], [rx1 - rx0, 2 * rhw, rz1 - rz0]))
    obs.append(box("back_panel", [-2080, 0, 1050], [40, 2 * SILL_Y0, 300]))
    return obs


# --------------------------------------------------------------------------- weld spots


def spot(part, on_sheet, normal, spin=SPIN, x_hint=(0.0, 0.0, 1.0), robots=None):
    """A weld spot on the sheet point `on_sheet` whose outward normal (towards the gun)
    is `normal`: the target sits STANDOFF off the sheet and approaches along −normal."""
    n = unit(normal)
    pos = add(on_sheet, n, STANDOFF)
    return {"part": part, "xyz": pos, "z": [-c for c in n], "spin": spin, "x_hint": list(x_hint), "robots": robots}


def tilt(n_main, n_side, deg):
    """`n_main` turned by `deg` towards `n_side` (both unit, perpendicular)."""
    a = math.radians(deg)
    return add([c * math.cos(a) for c in n_main], n_side, math.sin(a))


def sill_side(s, x, z=850.0, **kw):
    """Outer face of the sill (rocker) at x: horizontal approach into the body."""
    return spot(f"sill_{side_name(s)}", [x, s * SILL_Y1, z], [0, s, 0], **kw)


def sill_top(s, x, **kw):
    """Door-opening flange on top of the sill, welded from above and outside."""
    return spot(f"sill_{side_name(s)}", [x, s * 790.0, SILL_Z1], tilt([0, 0, 1], [0, s, 0], 35), **kw)


def floor_seam(s, x, **kw):
    """Floor pan to sill seam inside the cabin, reached through a door opening."""
    return spot("floor_pan", [x, s * 500.0, FLOOR_Z], tilt([0, 0, 1], [0, s, 0], 45), **kw)


def tunnel_flange(s, x, **kw):
    """Tunnel to floor flange on the near side of the tunnel (from inside the cabin)."""
    _, _, thw, ttop = TUNNEL
    return spot("tunnel", [x, s * (thw - 30.0), ttop], tilt([0, 0, 1], [0, s, 0], 40), **kw)


def b_pillar_edge(s, front, z, **kw):
    """Door-ring flange on the front (front=True, facing +x) or rear edge of the
    B-pillar, reached inside the door opening: pillars between such pairs."""
    sx = 1.0 if front else -1.0
    n = tilt([sx, 0, 0], [0, s, 0], 30)
    return spot(f"b_pillar_{side_name(s)}", [sx * B_X, s * 760.0, z], n, **kw)


def b_pillar_face(s, x, z, **kw):
    """Outer face of the B-pillar."""
    return spot(f"b_pillar_{side_name(s)}", [x, s * PILLAR_Y1, z], [0, s, 0], **kw)


def a_pillar_face(s, t, **kw):
    """Outer face of the A-pillar: t in 0..1 along hinge pillar (t < 0.5) and upper
    A-pillar (t ≥ 0.5)."""
    if t < 0.5:
        (x, z0), (_, z1) = A_LOW
        p = [x, s * PILLAR_Y1, z0 + (z1 - z0) * (0.2 + 1.4 * t)]
    else:
        (x0, z0), (x1, z1) = A_UP
        u = 0.15 + 1.3 * (t - 0.5)
        p = [x0 + (x1 - x0) * u, s * PILLAR_Y1, z0 + (z1 - z0) * u]
    return spot(f"a_pillar_{side_name(s)}", p, [0, s, 0], **kw)


def c_pillar_face(s, u, **kw):
    """Outer face of the C-pillar at u in 0..1 along it."""
    (x0, z0), (x1, z1) = C_AX
    return spot(f"c_pillar_{side_name(s)}", [x0 + (x1 - x0) * u, s * PILLAR_Y1, z0 + (z1 - z0) * u], [0, s, 0], **kw)


def roof_rail_top(s, x, **kw):
    """Roof rail flange (roof-to-side seam), welded from above and outside."""
    return spot(f"roof_rail_{side_name(s)}", [x, s * 760.0, ROOF_Z1], tilt([0, 0, 1], [0, s, 0], 35), **kw)


def roof_rail_side(s, x, **kw):
    """Outer face of the roof rail."""
    return spot(f"roof_rail_{side_name(s)}", [x, s * RAIL_Y1, sym(ROOF_Z0, ROOF_Z1)[0]], [0, s, 0], **kw)


def front_rail_top(s, x, **kw):
    """Top flange of a front rail (engine compartment), from above."""
    _, _, yc, _, _, z1 = FRONT_RAIL
    return spot(f"front_rail_{side_name(s)}", [x, s * (yc + 30.0), z1], tilt([0, 0, 1], [0, s, 0], 20), **kw)


def strut_tower_top(s, x, **kw):
    """Strut tower top, from above."""
    _, _, y0, y1, _, z1 = STRUT
    return spot(f"strut_tower_{side_name(s)}", [x, s * (y0 + y1) / 2, z1], [0, 0, 1], **kw)


def strut_tower_side(s, z, **kw):
    """Outer (fender-side) face of a strut tower."""
    x0, x1, _, y1, _, _ = STRUT
    return spot(f"strut_tower_{side_name(s)}", [(x0 + x1) / 2, s * y1, z], [0, s, 0], **kw)


def wheelhouse_side(s, x, z=1080.0, **kw):
    """Outer face of a rear wheelhouse."""
    _, _, _, y1, _, _ = WHEELHOUSE
    return spot(f"rear_wheelhouse_{side_name(s)}", [x, s * y1, z], [0, s, 0], **kw)


def rear_floor_top(s, x, **kw):
    """Rear floor to rear rail seam, from above."""
    return spot("rear_floor", [x, s * 380.0, REAR_FLOOR[4]], [0, 0, 1], **kw)


def side_name(s):
    return "left" if s > 0 else "right"


R, L = -1, 1  # the −y (right) and +y (left) sides of the car
FIXED = {"spin": None}  # a spot whose gun orientation is fixed (the jaw must straddle the flange)


# Spot lists per problem, in id order (W001, …).
# Sill spots on the robots' side stand at least 500 mm along x from the nearest robot
# (R1 at x = -900, R2 at x = 900). Closer, that robot's wrist cannot fold so far, and
# the other robot reaches the spot only across its base (within the margin of its
# link_1 whatever it does): no interlock can make that safe, and `takt validate` warns.
def p1_spots():
    return [
        c_pillar_face(R, 0.3), sill_side(R, -1400), b_pillar_edge(R, False, 1250, **FIXED),
        b_pillar_edge(R, True, 1250, **FIXED), a_pillar_face(R, 0.3), sill_side(R, 400), floor_seam(R, -500),
        sill_side(L, -700), b_pillar_edge(L, True, 1500), roof_rail_top(L, -300),
    ]


def p2_spots():
    return [
        # right side, rear half of the cabin
        c_pillar_face(R, 0.3), sill_side(R, -1400), b_pillar_edge(R, False, 1150, **FIXED), b_pillar_edge(R, False, 1600),
        floor_seam(R, -550), roof_rail_top(R, -700),
        # right side, front half of the cabin
        b_pillar_edge(R, True, 1150, **FIXED), b_pillar_edge(R, True, 1600), sill_side(R, 300), a_pillar_face(R, 0.25),
        a_pillar_face(R, 0.8), floor_seam(R, 500),
        # middle
        tunnel_flange(R, -450, robots=["R1", "R2"]), tunnel_flange(R, 450), tunnel_flange(L, 500),
        # left side
        sill_side(L, -800), sill_side(L, 800), b_pillar_edge(L, False, 1300), c_pillar_face(L, 0.5), roof_rail_top(L, 300),
    ]


def p3_spots():
    return [
        # right side, rear half of the cabin
        c_pillar_face(R, 0.2), c_pillar_face(R, 0.6), sill_side(R, -1400), sill_top(R, -600),
        b_pillar_edge(R, False, 1200, **FIXED), b_pillar_edge(R, False, 1500), b_pillar_edge(R, False, 1800),
        floor_seam(R, -700), roof_rail_top(R, -800),
        # right side, front half of the cabin
        b_pillar_edge(R, True, 1200, **FIXED), b_pillar_edge(R, True, 1500), b_pillar_edge(R, True, 1800),
        sill_side(R, 300), sill_top(R, 500), a_pillar_face(R, 0.2), a_pillar_face(R, 0.7), floor_seam(R, 600),
        roof_rail_top(R, 300),
        # middle
        tunnel_flange(R, -500, robots=["R1", "R2"]), tunnel_flange(R, 400), tunnel_flange(L, -450, robots=["R3"]),
        tunnel_flange(L, 550),
        # left side
        sill_side(L, -1000), sill_side(L, 600), sill_side(L, 1100), b_pillar_edge(L, False, 1250),
        b_pillar_edge(L, True, 1700), c_pillar_face(L, 0.4), a_pillar_face(L, 0.75), roof_rail_side(L, -700),
    ]


def p4_spots():
    spots = []
    for s in (R, L):
        spots += [
            # rear zone
            wheelhouse_side(s, -1700), c_pillar_face(s, 0.25), c_pillar_face(s, 0.65), rear_floor_top(s, -1800),
            roof_rail_top(s, -850),
            # middle zone: door openings, the B-pillar between spot pairs
            b_pillar_edge(s, False, 1200, **FIXED), b_pillar_edge(s, True, 1200, **FIXED), b_pillar_edge(s, False, 1700),
            b_pillar_edge(s, True, 1700), floor_seam(s, -600), floor_seam(s, 550), sill_side(s, -700),
            sill_top(s, 400), b_pillar_face(s, 0, 1450),
            # front zone
            a_pillar_face(s, 0.3), a_pillar_face(s, 0.8), strut_tower_top(s, 1550), strut_tower_side(s, 1050),
            front_rail_top(s, 1900), roof_rail_side(s, 400),
        ]
    # the tunnel, from inside the door openings: whichever robots reach it
    spots += [
        tunnel_flange(R, -500, robots=["R1", "R2"]), tunnel_flange(R, 450), tunnel_flange(R, 620),
        tunnel_flange(L, -450, robots=["R4", "R5"]), tunnel_flange(L, 400), tunnel_flange(L, 600),
        # dash panel (cowl) seam, from inside the front door openings
        spot("dash_panel", [1130, -450, 1250], tilt([-1, 0, 0], [0, -1, 0], 30)),
        spot("dash_panel", [1130, 450, 1250], tilt([-1, 0, 0], [0, 1, 0], 30)),
        # back panel, from behind the car
        spot("back_panel", [-2100, -350, 1050], [-1, 0, 0]), spot("back_panel", [-2100, 350, 1050], [-1, 0, 0]),
    ]
    return spots


# --------------------------------------------------------------------------- cells


def robot(name, x, side, home=HOME, tool=GUN):
    """A robot on side −1 (y < 0, facing +y) or +1 (y > 0, facing −y)."""
    return {
        "name": name,
        "model": MODEL,
        "base": {"xyz": [num(x, 1), num(side * ROBOT_Y, 1), 0], "wpr": [0, 0, 90 if side < 0 else -90]},
        "home": list(home),
        "tool": tool,
    }


def targets_from_spots(spots):
    out = []
    for i, sp in enumerate(spots):
        t = {
            "id": f"W{i + 1:03d}",
            "xyz": nums(sp["xyz"], 1),
            "wpr": nums(frame_wpr(sp["z"], sp["x_hint"]), 3),
            "process_time": 0,
        }
        if sp["robots"]:
            t["robots"] = sp["robots"]
        if sp["spin"]:
            t["spin_step"] = sp["spin"]
        out.append(t)
    return out


def car_cell(name, description, robots, spots, seconds):
    targets = targets_from_spots(spots)
    settings = dict(SETTINGS, seconds=seconds)
    parts = sorted({sp["part"] for sp in spots})
    return {
        "format": "takt-cell/1",
        "name": name,
        "meta": {
            "description": description,
            "generated_by": SOURCE,
            "body": "simplified body-in-white on a fixture, 4200 mm long (x, front at +x), 1700 mm wide (y), "
            "floor pan top z = 880, sills y = ±(700..850), roof rails z = 1940..2040; all parts boxes",
            "robot_layout": "FANUC R-2000iC/165F on the floor facing the body: " + ", ".join(
                f"{r['name']} at x = {r['base']['xyz'][0]}, y = {r['base']['xyz'][1]}" for r in robots)
            + "; servo spot-welding gun, TCP 450 mm along the flange z",
            "welded_parts": parts,
            "units": "mm, deg; wpr = FANUC W,P,R; target z = gun approach direction (into the sheet)",
        },
        "robots": robots,
        "targets": targets,
        "obstacles": body_obstacles(),
        "settings": settings,
    }


def three_robots():
    return [robot("R1", -900, R), robot("R2", 900, R), robot("R3", 0, L)]


def six_robots():
    return [
        robot("R1", -1400, R), robot("R2", 0, R), robot("R3", 1400, R),
        robot("R4", -1400, L), robot("R5", 0, L), robot("R6", 1400, L),
    ]


def p1():
    return car_cell(
        "Problem 1: 10 spot welds, 3 robots",
        "The paper's problem 1 size: 10 spot welds on a car body-in-white, 3 FANUC R-2000iC/165F "
        "(two on the right side, one on the left)",
        three_robots(), p1_spots(), 10)


def p2():
    return car_cell(
        "Problem 2: 20 spot welds, 3 robots",
        "The paper's problem 2 size: 20 spot welds on a car body-in-white, 3 FANUC R-2000iC/165F "
        "(two on the right side, one on the left)",
        three_robots(), p2_spots(), 10)


def p3():
    return car_cell(
        "Problem 3: 30 spot welds, 3 robots",
        "The paper's problem 3 size: 30 spot welds on a car body-in-white, 3 FANUC R-2000iC/165F "
        "(two on the right side, one on the left)",
        three_robots(), p3_spots(), 10)


def p4():
    return car_cell(
        "Problem 4: 50 spot welds, 6 robots",
        "The paper's problem 4 size: 50 spot welds on a car body-in-white, 6 FANUC R-2000iC/165F "
        "(three on each side)",
        six_robots(), p4_spots(), 20)


# --------------------------------------------------------------------------- panel245

PANEL_SCALE = 3.0  # the VS060 panel (450 × 550 mm) scaled up for the 2.65 m robot
PANEL_X = 1800.0  # panel front face, in front of the robot
PANEL_Z = 1200.0  # height of the panel centre
DRILL = {"xyz": [0, 0, 300], "wpr": [0, 0, 0]}
PANEL_HOME = [0, -20, 10, 0, -80, 0]


def read_panel(path):
    rows = []
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            rows.append((int(row["id"]), [float(row[k]) for k in ("px_m", "py_m", "pz_m")], [float(row[k]) for k in ("dx", "dy", "dz")]))
    rows.sort(key=lambda r: r[0])
    return rows


def panel245():
    rows = read_panel(PANEL_CSV)
    pts = [[1000.0 * c for c in p] for _, p, _ in rows]
    centre = [(min(p[i] for p in pts) + max(p[i] for p in pts)) / 2 for i in range(3)]
    offset = [PANEL_X - PANEL_SCALE * centre[0], -PANEL_SCALE * centre[1], PANEL_Z - PANEL_SCALE * centre[2]]
    targets = []
    for (i, p, d), pm in zip(rows, pts):
        pos = [PANEL_SCALE * c + o for c, o in zip(pm, offset)]
        z = unit(d)
        targets.append({
            "id": f"H{i + 1:03d}",
            "xyz": nums(pos, 1),
            "wpr": nums(frame_wpr(z, [0.0, 0.0, 1.0]), 3),
            "process_time": 0,
            "spin_step": 30,
        })
    xs = [t["xyz"] for t in targets]
    lo = [min(p[i] for p in xs) for i in range(3)]
    hi = [max(p[i] for p in xs) for i in range(3)]
    # a thin panel just behind the targets (all rays point +x), STANDOFF off them
    thickness = 20.0
    panel = box("panel", [hi[0] + STANDOFF + thickness / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2],
                [thickness, hi[1] - lo[1] + 200.0, hi[2] - lo[2] + 200.0])
    return {
        "format": "takt-cell/1",
        "name": "RoboTSP Airbus panel: 245 drilling targets, 1 robot",
        "meta": {
            "description": "The RoboTSP benchmark's 245 drilling targets on an aircraft panel (Suárez-Ruiz et al., "
            "ICRA 2018), scaled ×3 for one FANUC R-2000iC/165F; free rotation about each hole's axis",
            "generated_by": SOURCE,
            "source": "crigroup/robotsp @ 30b3b292b054771fe1ce16f0e4b98f24a3e367d9, data/benchmarks.hdf5 dataset "
            "'targets' (originally for a Denso VS060), via " + PANEL_CSV_NAME,
            "license": "targets: BSD-3-Clause, Copyright (c) 2017, CRI Group (RoboTSP)",
            "mapping": f"positions (m) × 1000 × {PANEL_SCALE:g} (scale {PANEL_SCALE:g}), panel centre moved to "
            f"x = {PANEL_X:g}, y = 0, z = {PANEL_Z:g} mm in front of the robot; ray direction = approach (target z); "
            "ids H001… follow the CSV ids 0…",
            "scale": PANEL_SCALE,
            "tool": "drilling spindle, TCP 300 mm along the flange z",
        },
        "robots": [{
            "name": "R1",
            "model": MODEL,
            "base": {"xyz": [0, 0, 0], "wpr": [0, 0, 0]},
            "home": PANEL_HOME,
            "tool": DRILL,
        }],
        "targets": targets,
        "obstacles": [panel],
        "settings": dict(SETTINGS),
    }


# --------------------------------------------------------------------------- shared2

SHARED_Y = 1800.0  # |y| of the two bases, facing each other across the table
TABLE_TOP = 880.0
SHARED_PROCESS = 0.5  # s per spot (squeeze and weld)


def shared2():
    """Two robots facing each other across one welding table: a row of 4 spots only
    the near robot may do on each side, and a seam of 8 spots along the middle both
    may do — where the robots meet: who welds which part of the seam when decides the
    cycle."""
    side = (-450.0, -150.0, 150.0, 450.0)
    middle = tuple(-525.0 + 150.0 * k for k in range(8))
    rows = [(-500.0, ["R1"], side), (0.0, None, middle), (500.0, ["R2"], side)]
    targets = []
    for y, robots, xs in rows:
        for x in xs:
            t = {
                "id": f"S{len(targets) + 1:02d}",
                "xyz": nums([x, y, TABLE_TOP + STANDOFF], 1),
                "wpr": nums(frame_wpr([0.0, 0.0, -1.0], [1.0, 0.0, 0.0]), 3),
                "process_time": SHARED_PROCESS,
                "spin_step": SPIN,
            }
            if robots:
                t["robots"] = robots
            targets.append(t)
    base = lambda name, side: {
        "name": name,
        "model": MODEL,
        "base": {"xyz": [0, num(side * SHARED_Y, 1), 0], "wpr": [0, 0, 90 if side < 0 else -90]},
        "home": list(HOME),
        "tool": GUN,
    }
    return {
        "format": "takt-cell/1",
        "name": "Shared table: 16 spot welds, 2 robots facing each other",
        "meta": {
            "description": "Two FANUC R-2000iC/165F facing each other across one welding table: 4 spots only R1 "
            "may do, 4 only R2, a seam of 8 along the middle both may do; where the two meet, coordination decides the cycle",
            "generated_by": SOURCE,
            "robot_layout": f"R1 at y = {-SHARED_Y:g} facing +y, R2 at y = {SHARED_Y:g} facing −y; servo "
            "spot-welding gun, TCP 450 mm along the flange z",
            "units": "mm, deg; wpr = FANUC W,P,R; target z = gun approach direction (down, into the sheet)",
        },
        "robots": [base("R1", -1), base("R2", 1)],
        "targets": targets,
        "obstacles": [
            box("table_top", [0, 0, TABLE_TOP - 20], [1400, 1500, 40]),
            box("table_frame", [0, 0, (TABLE_TOP - 40) / 2], [1000, 1100, TABLE_TOP - 40]),
        ],
        "settings": dict(SETTINGS, seconds=10),
    }


# --------------------------------------------------------------------------- output


def dumps(cell):
    """The cell as JSON: top-level keys one per line, each robot, target and obstacle on
    one line."""
    def compact(v):
        return json.dumps(v, ensure_ascii=False, separators=(", ", ": "))

    lines = ["{"]
    keys = list(cell.keys())
    for k_i, key in enumerate(keys):
        value = cell[key]
        comma = "," if k_i + 1 < len(keys) else ""
        if isinstance(value, list):
            lines.append(f"  {json.dumps(key)}: [")
            for i, item in enumerate(value):
                lines.append("    " + compact(item) + ("," if i + 1 < len(value) else ""))
            lines.append("  ]" + comma)
        elif isinstance(value, dict) and key == "meta":
            lines.append(f"  {json.dumps(key)}: {{")
            items = list(value.items())
            for i, (mk, mv) in enumerate(items):
                lines.append(f"    {json.dumps(mk)}: {compact(mv)}" + ("," if i + 1 < len(items) else ""))
            lines.append("  }" + comma)
        else:
            lines.append(f"  {json.dumps(key)}: {compact(value)}{comma}")
    lines.append("}")
    return "\n".join(lines) + "\n"


CELLS = {"p1": p1, "p2": p2, "p3": p3, "p4": p4, "panel245": panel245, "shared2": shared2}


def main():
    for name, build in CELLS.items():
        path = os.path.join(HERE, f"{name}.cell.json")
        text = dumps(build())
        tmp = path + ".tmp"
        with open(tmp, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        os.replace(tmp, path)
        print(f"wrote {os.path.relpath(path, REPO)}")


if __name__ == "__main__":
    main()
