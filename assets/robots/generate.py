#!/usr/bin/env python3
"""Generates the built-in robot descriptions (URDF with primitive link geometry + robot
file). A primitive tagged "visual" is drawn but not used for collision (e.g. wrist
forks whose clearance the real robot has and the primitives would not)."""
import math, json, os
# Writes next to this script: python3 assets/robots/generate.py
OUT = os.path.dirname(os.path.abspath(__file__))
PI = math.pi
RX = (PI/2, 0, 0)      # cylinder axis z -> along y
RY = (0, PI/2, 0)      # cylinder axis z -> along x
GREY = ("dark_grey", (0.2, 0.2, 0.2, 1.0))
BLACK = ("black", (0.1, 0.1, 0.1, 1.0))
SILVER = ("silver", (0.7, 0.7, 0.72, 1.0))

def f(x):
    r = repr(float(x))
    return "0" if r in ("0.0", "-0.0") else (r[:-2] if r.endswith(".0") else r)

def v3(t): return " ".join(f(x) for x in t)

def geom(shape, grow=0.0):
    kind = shape[0]
    if kind == "box":
        return '<box size="%s"/>' % v3([round(s + grow, 6) for s in shape[1]])
    if kind == "cyl":
        r, l = shape[1]
        return '<cylinder radius="%s" length="%s"/>' % (f(round(r + grow/2, 6)), f(round(l + grow, 6)))
    if kind == "sph":
        return '<sphere radius="%s"/>' % f(round(shape[1] + grow/2, 6))

def mesh_links(r):
    """Link geometry from real meshes: the vendor's visual mesh drawn in the link's
    material, the convex pieces that assets/robots/fit.sh fitted to it for collision."""
    m = r["meshes"]
    fit = json.load(open(os.path.join(OUT, r["name"], "fit.json")))
    pieces = {l["link"]: l["boxes"] for l in fit["links"]}
    out = []
    for lname, (visual, source_link, mat, *offset) in m.items():
        out.append((lname, "%s/visual/%s" % (r["name"], visual), pieces[source_link], mat, offset[0] if offset else Z))
    return out

def urdf(name, body_mat, links, joints, tool_rpy, meshes=None):
    mats = {body_mat[0]: body_mat[1], GREY[0]: GREY[1], SILVER[0]: SILVER[1]}
    if meshes:
        note = ['<!-- %s: kinematics from the published OPW parameter set; link geometry from the' % name,
                '     vendor\'s real meshes (see %s/SOURCES.md): visual meshes as published,' % name,
                '     collision = boxes fitted around them by takt fit-collision (assets/robots/fit.sh). -->']
    else:
        note = ['<!-- %s: kinematics from the published OPW parameter set; link geometry is the' % name,
                '     takt project\'s own primitive approximation (boxes, cylinders, spheres). -->']
    o = ['<?xml version="1.0"?>'] + note + ['<robot name="%s">' % name]
    for m, c in mats.items():
        o.append('  <material name="%s"><color rgba="%s"/></material>' % (m, v3(c)))
    for lname, visual, pieces, mat, offset in (meshes or []):
        m = body_mat[0] if mat is None else mat[0]
        org = '<origin xyz="%s" rpy="0 0 0"/>' % v3(offset)
        o.append('  <link name="%s">' % lname)
        o.append('    <visual>%s<geometry><mesh filename="%s"/></geometry><material name="%s"/></visual>' % (org, visual, m))
        for b in pieces:
            xyz = [b["xyz"][i] + offset[i] for i in range(3)]
            g = ('<cylinder radius="%r" length="%r"/>' % tuple(b["cylinder"])) if "cylinder" in b else ('<box size="%s"/>' % " ".join(repr(x) for x in b["size"]))
            o.append('    <collision><origin xyz="%s" rpy="%s"/><geometry>%s</geometry></collision>' % (
                " ".join(repr(x) for x in xyz), " ".join(repr(x) for x in b["rpy"]), g))
        o.append('  </link>')
    for lname, prims in ([] if meshes else links):
        o.append('  <link name="%s">' % lname)
        for (shape, xyz, rpy, mat, *_tag) in prims:
            m = body_mat[0] if mat is None else mat[0]
            org = '<origin xyz="%s" rpy="%s"/>' % (v3(xyz), v3(rpy))
            o.append('    <visual>%s<geometry>%s</geometry><material name="%s"/></visual>' % (org, geom(shape), m))
        for (shape, xyz, rpy, mat, *tag) in prims:
            if tag == ["visual"]:
                continue
            org = '<origin xyz="%s" rpy="%s"/>' % (v3(xyz), v3(rpy))
            o.append('    <collision>%s<geometry>%s</geometry></collision>' % (org, geom(shape, 0.01)))
        o.append('  </link>')
    o.append('  <link name="tool0"/>')
    for i, (xyz, axis, lo, hi, vel) in enumerate(joints, 1):
        parent = "base_link" if i == 1 else "link_%d" % (i - 1)
        o += ['  <joint name="joint_%d" type="revolute">' % i,
              '    <parent link="%s"/>' % parent,
              '    <child link="link_%d"/>' % i,
              '    <origin xyz="%s" rpy="0 0 0"/>' % v3(xyz),
              '    <axis xyz="%s"/>' % v3(axis),
              '    <limit lower="%s" upper="%s" effort="0" velocity="%s"/>' % (
                  repr(math.radians(lo)), repr(math.radians(hi)), repr(math.radians(vel))),
              '  </joint>']
    o += ['  <joint name="joint_6-tool0" type="fixed">',
          '    <parent link="link_6"/>',
          '    <child link="tool0"/>',
          '    <origin xyz="0 0 0" rpy="%s"/>' % " ".join(repr(x) if x else "0" for x in tool_rpy),
          '  </joint>',
          '</robot>', '']
    return "\n".join(o)

Z = (0, 0, 0)
robots = []

# ---------------- FANUC R-2000iC/165F ----------------
robots.append(dict(
    name="fanuc-r2000ic-165f", display="FANUC R-2000iC/165F", vendor="fanuc",
    payload=165, reach=2655, mat=("fanuc_yellow", (0.96, 0.80, 0.0, 1.0)),
    links=[
        ("base_link", [(("cyl", (0.45, 0.45)), (0, 0, 0.225), Z, GREY)]),
        ("link_1", [(("box", (0.80, 0.70, 0.50)), (0.10, 0, 0.03), Z, None),
                    (("cyl", (0.13, 0.22)), (-0.15, 0.30, 0.08), RX, GREY)]),     # J2 motor
        ("link_2", [(("box", (0.30, 0.16, 1.20)), (0, -0.25, 0.54), Z, None),    # side arm
                    (("cyl", (0.18, 0.16)), (0, -0.25, 0), RX, None)]),           # J2 hub
        ("link_3", [(("box", (0.45, 0.45, 0.45)), (0, 0, 0.10), Z, None),
                    (("cyl", (0.15, 0.40)), (-0.25, 0, 0.225), RY, GREY)]),       # J4-J6 motor pack
        ("link_4", [(("cyl", (0.14, 0.90)), (0.55, 0, 0), RY, None),
                    (("box", (0.32, 0.05, 0.22)), (1.16, 0.155, 0), Z, None, "visual"),   # wrist fork
                    (("box", (0.32, 0.05, 0.22)), (1.16, -0.155, 0), Z, None, "visual")]),
        ("link_5", [(("cyl", (0.10, 0.24)), (0, 0, 0), RX, None),
                    (("box", (0.165, 0.18, 0.18)), (0.1025, 0, 0), Z, None)]),
        ("link_6", [(("cyl", (0.10, 0.03)), (-0.015, 0, 0), RY, SILVER)]),
    ],
    joints=[((0, 0, 0.670), (0, 0, 1), -185, 185, 130),
            ((0.312, 0, 0), (0, 1, 0), -60, 76, 115),
            ((0, 0, 1.075), (0, -1, 0), -79, 180, 125),
            ((0, 0, 0.225), (-1, 0, 0), -360, 360, 180),
            ((1.280, 0, 0), (0, -1, 0), -125, 125, 180),
            ((0.215, 0, 0), (-1, 0, 0), -360, 360, 260)],
    meshes={"base_link": ("base.dae", "base_link", GREY), "link_1": ("j1.dae", "J1_link", None),
            "link_2": ("j2.dae", "J2_link", None), "link_3": ("j3.dae", "J3_link", None),
            "link_4": ("j4.dae", "J4_link", None), "link_5": ("j5.dae", "J5_link", None),
            # FANUC's J6_link frame is at the wrist centre, takt's link_6 at the flange.
            "link_6": ("j6.dae", "J6_link", GREY, (-0.215, 0, 0))},
    geometry="real: FANUC's own meshes (fanuc_description, Apache-2.0); collision = boxes fitted around them, every mesh vertex inside",
    tool_rpy=(PI, -PI/2, 0),
    opw=dict(a1=312, a2=-225, b=0, c1=670, c2=1075, c3=1280, c4=215,
             offsets=[0, 0, -90, 0, 0, 180], signs=[1, 1, -1, -1, -1, -1]),
    color=[0.96, 0.80, 0.0]))

# ---------------- ABB IRB 2400/10 ----------------
robots.append(dict(
    name="abb-irb2400-10", display="ABB IRB 2400/10", vendor="abb",
    payload=10, reach=1550, mat=("abb_orange", (0.95, 0.45, 0.1, 1.0)),
    links=[
        ("base_link", [(("cyl", (0.25, 0.25)), (0, 0, 0.125), Z, GREY)]),
        ("link_1", [(("box", (0.45, 0.40, 0.45)), (0.05, 0, 0.475), Z, None),
                    (("cyl", (0.07, 0.12)), (-0.10, 0.20, 0.55), RX, GREY)]),     # J2 motor
        ("link_2", [(("box", (0.15, 0.20, 0.80)), (0, 0, 0.35), Z, None),
                    (("cyl", (0.12, 0.24)), (0, 0, 0), RX, None)]),               # J2 hub
        ("link_3", [(("box", (0.30, 0.25, 0.30)), (0, 0, 0.08), Z, None),
                    (("cyl", (0.09, 0.46)), (0.03, 0, 0.135), RY, None),
                    (("cyl", (0.07, 0.12)), (-0.20, 0, 0.135), RY, GREY)]),       # J4 motor
        ("link_4", [(("cyl", (0.07, 0.38)), (0.21, 0, 0), RY, None),
                    (("box", (0.12, 0.03, 0.11)), (0.47, 0.075, 0), Z, None, "visual"),   # wrist fork
                    (("box", (0.12, 0.03, 0.11)), (0.47, -0.075, 0), Z, None, "visual")]),
        ("link_5", [(("cyl", (0.055, 0.13)), (0, 0, 0), RX, None),
                    (("box", (0.075, 0.09, 0.09)), (0.0325, 0, 0), Z, None)]),
        ("link_6", [(("cyl", (0.04, 0.015)), (-0.0075, 0, 0), RY, SILVER)]),
    ],
    joints=[((0, 0, 0), (0, 0, 1), -180, 180, 150),
            ((0.1, 0, 0.615), (0, 1, 0), -100, 110, 150),
            ((0, 0, 0.705), (0, 1, 0), -60, 65, 150),
            ((0.258, 0, 0.135), (1, 0, 0), -200, 200, 360),
            ((0.497, 0, 0), (0, 1, 0), -120, 120, 360),
            ((0.085, 0, 0), (1, 0, 0), -400, 400, 450)],
    meshes={"base_link": ("base_link.dae", "base_link", GREY), "link_1": ("link_1.dae", "link_1", None),
            "link_2": ("link_2.dae", "link_2", None), "link_3": ("link_3.dae", "link_3", None),
            "link_4": ("link_4.dae", "link_4", None), "link_5": ("link_5.dae", "link_5", None),
            "link_6": ("link_6.dae", "link_6", GREY)},
    geometry="real: ROS-Industrial abb_irb2400_support meshes (Apache-2.0); collision = boxes fitted around them, every mesh vertex inside",
    tool_rpy=(0, PI/2, 0),
    opw=dict(a1=100, a2=-135, b=0, c1=615, c2=705, c3=755, c4=85,
             offsets=[0, 0, -90, 0, 0, 0], signs=[1, 1, 1, 1, 1, 1]),
    color=[0.95, 0.45, 0.1]))

# ---------------- KUKA KR 6 R700 sixx ----------------
robots.append(dict(
    name="kuka-kr6-r700-sixx", display="KUKA KR 6 R700 sixx", vendor="kuka",
    payload=6, reach=706, mat=("kuka_orange", (1.0, 0.4, 0.0, 1.0)),
    links=[
        ("base_link", [(("cyl", (0.11, 0.20)), (0, 0, 0.10), Z, GREY)]),
        ("link_1", [(("box", (0.22, 0.20, 0.25)), (0, 0, -0.075), Z, None),
                    (("cyl", (0.04, 0.08)), (-0.06, -0.12, -0.03), RX, GREY)]),   # A2 motor
        ("link_2", [(("box", (0.33, 0.06, 0.10)), (0.1575, -0.08, 0), Z, None),  # side arm
                    (("cyl", (0.06, 0.06)), (0, -0.08, 0), RX, None)]),           # A2 hub
        ("link_3", [(("box", (0.14, 0.11, 0.13)), (0, 0, 0.02), Z, None),
                    (("cyl", (0.035, 0.05)), (-0.09, 0, 0.035), RY, GREY)]),      # A4 motor
        ("link_4", [(("cyl", (0.035, 0.255)), (0.1725, 0, 0), RY, None)]),
        ("link_5", [(("cyl", (0.035, 0.08)), (0, 0, 0), RX, None),
                    (("box", (0.06, 0.06, 0.06)), (0.038, 0, 0), Z, None)]),
        ("link_6", [(("cyl", (0.025, 0.012)), (-0.006, 0, 0), RY, SILVER)]),
    ],
    joints=[((0, 0, 0.400), (0, 0, -1), -170, 170, 360),
            ((0.025, 0, 0), (0, 1, 0), -190, 45, 300),
            ((0.315, 0, 0), (0, 1, 0), -120, 156, 360),
            ((0, 0, 0.035), (-1, 0, 0), -185, 185, 381),
            ((0.365, 0, 0), (0, 1, 0), -120, 120, 388),
            ((0.080, 0, 0), (-1, 0, 0), -350, 350, 615)],
    geometry="approximate: takt's own boxes and cylinders (no real mesh available), grown 5 mm for collision",
    tool_rpy=(0, PI/2, 0),
    opw=dict(a1=25, a2=-35, b=0, c1=400, c2=315, c3=365, c4=80,
             offsets=[0, -90, 0, 0, 0, 0], signs=[-1, 1, 1, -1, 1, -1]),
    color=[1.0, 0.4, 0.0]))

# Vendors publish speeds, not accelerations or jerks: say so in every robot file.
LIMITS_SOURCE = ("assumed: acceleration 2 × the data sheet's joint speed per second, "
                 "jerk 10 × acceleration per second (no published values)")

for r in robots:
    with open(os.path.join(OUT, r["name"] + ".urdf"), "w") as fh:
        fh.write(urdf(r["name"], r["mat"], r["links"], r["joints"], r["tool_rpy"], mesh_links(r) if "meshes" in r else None))
    d = {"format": "takt-robot/1", "name": r["name"], "display_name": r["display"],
         "vendor": r["vendor"], "urdf": r["name"] + ".urdf", "tip": "tool0",
         "payload_kg": r["payload"], "reach_mm": r["reach"], "opw": r["opw"],
         "accel": [2 * j[4] for j in r["joints"]],
         "jerk": [20 * j[4] for j in r["joints"]],
         "limits_source": LIMITS_SOURCE, "color": r["color"]}
    d["geometry_source"] = r["geometry"]
    # compact arrays, one key per line
    txt = json.dumps(d, indent=2, ensure_ascii=False)
    import re
    txt = re.sub(r"\[\s+([^\[\]]*?)\s+\]", lambda m: "[" + " ".join(m.group(1).split()) + "]", txt)
    with open(os.path.join(OUT, r["name"] + ".robot.json"), "w") as fh:
        fh.write(txt + "\n")
