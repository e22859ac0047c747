#!/usr/bin/env python3
"""Writes the benchmark mechanisms of models/benchmarks/ (IFToMM library problems and analytic
cases, see docs/benchmarks.md). Run from the repository root; the JSON files are committed,
so this is needed only to change them."""
import json, math

def rod_inertia(m, L, a, axis):
    """Slender prism of length L and square section a x a along unit `axis`, about its com."""
    il = m * (2 * a * a) / 12.0
    it = m * (L * L + a * a) / 12.0
    e = axis
    I = [[it + (il - it) * e[i] * e[j] if i == j else (il - it) * e[i] * e[j] for j in range(3)] for i in range(3)]
    return [I[0][0], I[1][1], I[2][2], I[0][1], I[0][2], I[1][2]]

def write(name, doc):
    with open(f"models/benchmarks/{name}.json", "w") as f:
        json.dump(doc, f, indent=1)
        f.write("\n")

def r(x):
    return round(x, 12)

# A01 simple pendulum.
write("a01-pendulum", {
    "name": "A01 simple pendulum",
    "description": "IFToMM A01: 1 kg point mass on a massless 1 m rod, released at rest with the rod horizontal.",
    "units": "SI",
    "gravity": [0, -9.81, 0],
    "parameters": {"L": {"value": 1.0, "unit": "m", "description": "rod length"}},
    "bodies": [{"name": "bob", "mass": 1.0, "com": ["$L", 0, 0], "inertia": [0, 0, 0, 0, 0, 0],
                "shape": {"type": "sphere", "radius": 0.05}}],
    "joints": [{"name": "pivot", "type": "revolute", "parent": "ground", "child": "bob",
                "point": [0, 0, 0], "axis": [0, 0, 1]}],
    "run": {"t_end": 2000.0, "study_t_end": 10.0, "dt_out": 0.01, "rtol": 1e-10, "atol": 1e-12}})

# A02 N four-bar mechanism.
def fourbar(N):
    bodies, joints = [], []
    for i in range(N + 1):
        bodies.append({"name": f"v{i}", "mass": 1.0, "com": [i, 0.5, 0], "inertia": rod_inertia(1, 1, 0.0, [0, 1, 0]),
                       "shape": {"type": "box", "size": [0.02, 1, 0.02]}})
        joints.append({"name": f"pin{i}", "type": "revolute", "parent": "ground", "child": f"v{i}",
                       "point": [i, 0, 0], "axis": [0, 0, 1]})
    for j in range(N):
        bodies.append({"name": f"h{j}", "mass": 1.0, "com": [j + 0.5, 1, 0], "inertia": rod_inertia(1, 1, 0.0, [1, 0, 0]),
                       "shape": {"type": "box", "size": [1, 0.02, 0.02]}})
        joints.append({"name": f"top{j}", "type": "revolute", "parent": f"v{j}", "child": f"h{j}",
                       "point": [j, 1, 0], "axis": [0, 0, 1]})
    for j in range(N):
        joints.append({"name": f"close{j}", "type": "revolute", "parent": f"h{j}", "child": f"v{j+1}",
                       "point": [j + 1, 1, 0], "axis": [0, 0, 1]})
    # Top of the first rod moving at 1 m/s along +x: rotation about +z at -1 rad/s.
    joints[0]["initial_rate"] = {"angle": -1.0}
    return {"name": f"A02 four-bar N={N}",
            "description": f"IFToMM A02: {N} windows of 2N+1 = {2*N+1} rods (1 m, 1 kg), starting upright with B0 at 1 m/s.",
            "units": "SI", "gravity": [0, -9.81, 0], "bodies": bodies, "joints": joints,
            "run": {"t_end": 10.0 if N == 2 else 20.0, "dt_out": 0.01, "rtol": 1e-9 if N == 2 else 1e-8,
                    "atol": 1e-11 if N == 2 else 1e-10}}
write("a02-four-bar-n2", fourbar(2))
write("a02-four-bar-n40", fourbar(40))

# A04 Bricard's mechanism.
pts = [(0, 0, 0), (1, 0, 0), (1, -1, 0), (1, -1, 1), (0, -1, 1), (0, 0, 1)]
axes = [[0, 1, 0], [0, 0, 1], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 0, 0]]
bodies, joints = [], []
for i in range(5):
    a, b = pts[i], pts[i + 1]
    d = [b[k] - a[k] for k in range(3)]
    bodies.append({"name": f"rod{i+1}", "mass": 1.0, "com": [r((a[k] + b[k]) / 2) for k in range(3)],
                   "inertia": [r(x) for x in rod_inertia(1, 1, 0.1, d)],
                   "shape": {"type": "box", "size": [abs(d[0]) or 0.1, abs(d[1]) or 0.1, abs(d[2]) or 0.1]}})
    joints.append({"name": f"J{i}", "type": "revolute", "parent": "ground" if i == 0 else f"rod{i}",
                   "child": f"rod{i+1}", "point": list(pts[i]), "axis": axes[i]})
joints.append({"name": "J5", "type": "revolute", "parent": "ground", "child": "rod5", "point": list(pts[5]),
               "axis": axes[5], "cut": True})
write("a04-bricard", {
    "name": "A04 Bricard mechanism",
    "description": "IFToMM A04: five 1 kg, 1 m rods (0.1 m square section) and ground in a loop of six revolute joints; overconstrained (Grübler 0 DOF, actual 1).",
    "units": "SI", "gravity": [0, -9.81, 0], "bodies": bodies, "joints": joints,
    "run": {"t_end": 10.0, "dt_out": 0.01, "rtol": 1e-9, "atol": 1e-11}})

# A05 stiff flyball governor.
rho, a = 3000.0, 0.01
m_rod = rho * 1 * a * a
al = math.radians(30)
bodies = [{"name": "shaft", "mass": m_rod, "com": [0, 0, 0.5], "inertia": rod_inertia(m_rod, 1, a, [0, 0, 1]),
           "shape": {"type": "box", "size": [0.01, 0.01, 1]}},
          {"name": "slider", "mass": rho * 0.001, "com": [0, 0, 0.5],
           "inertia": [rho * 0.001 * 0.02 / 12] * 3 + [0, 0, 0], "shape": {"type": "box", "size": [0.1, 0.1, 0.1]}}]
joints = [{"name": "spin", "type": "revolute", "parent": "ground", "child": "shaft", "point": [0, 0, 0], "axis": [0, 0, 1],
           "initial_rate": {"angle": 2 * math.pi}},
          {"name": "slide", "type": "prismatic", "parent": "shaft", "child": "slider", "point": [0, 0, 0.5], "axis": [0, 0, 1]}]
forces = []
for side, sx in (("left", -1), ("right", 1)):
    hinge = [sx * 0.05, 0, 1.0]
    e = [sx * math.sin(al), 0, -math.cos(al)]
    mid = [r(hinge[k] + 0.5 * e[k]) for k in range(3)]
    end = [r(hinge[k] + 1.0 * e[k]) for k in range(3)]
    bodies.append({"name": f"arm_{side}", "mass": m_rod, "com": mid, "inertia": [r(x) for x in rod_inertia(m_rod, 1, a, e)],
                   "shape": {"type": "box", "size": [0.01, 0.01, 1]}})
    bodies.append({"name": f"ball_{side}", "mass": 5.0, "com": end, "inertia": [0] * 6, "shape": {"type": "sphere", "radius": 0.05}})
    joints.append({"name": f"hinge_{side}", "type": "revolute", "parent": "shaft", "child": f"arm_{side}", "point": hinge,
                   "axis": [0, 1, 0]})
    joints.append({"name": f"weld_{side}", "type": "rigid", "parent": f"arm_{side}", "child": f"ball_{side}"})
    forces.append({"name": f"coupler_{side}", "type": "spring_damper", "body_a": "slider", "point_a": [sx * 0.05, 0, 0.5],
                   "body_b": f"arm_{side}", "point_b": mid, "stiffness": "$K", "damping": "$C", "free_length": 0.5})
write("a05-flyball-governor", {
    "name": "A05 stiff flyball governor",
    "description": "IFToMM A05 with the coupler rods replaced by stiff spring-dampers (K = 8e5 N/m, C = 4e4 N s/m).",
    "units": "SI", "gravity": [0, 0, -9.81],
    "parameters": {"K": {"value": 8e5, "unit": "N/m", "description": "coupler spring stiffness"},
                   "C": {"value": 4e4, "unit": "N s/m", "description": "coupler damping"}},
    "bodies": bodies, "joints": joints, "forces": forces,
    "run": {"t_end": 10.0, "dt_out": 0.01, "rtol": 1e-6, "atol": 1e-8}})

# Slider-crank with a flywheel.
write("slider-crank", {
    "name": "slider-crank with flywheel",
    "description": "Flywheel (disk r = 0.15 m, 0.03 m thick) crank (r = 0.1 m) on ground, 0.3 m connecting rod, slider on a horizontal guide; no friction.",
    "units": "SI", "gravity": [0, -9.81, 0],
    "parameters": {"I_fly": {"value": 0.05625, "unit": "kg m²", "description": "flywheel polar moment of inertia"},
                   "m_slider": {"value": 0.5, "unit": "kg", "description": "slider mass"}},
    "bodies": [
        {"name": "flywheel", "mass": 5.0, "com": [0, 0, 0], "inertia": [0.0285, 0.0285, "$I_fly", 0, 0, 0],
         "shape": {"type": "cylinder", "radius": 0.15, "length": 0.03, "axis": [0, 0, 1]}},
        {"name": "rod", "mass": 0.5, "com": [0.25, 0, 0], "inertia": rod_inertia(0.5, 0.3, 0.02, [1, 0, 0]),
         "shape": {"type": "box", "size": [0.3, 0.02, 0.02]}},
        {"name": "slider", "mass": "$m_slider", "com": [0.4, 0, 0], "inertia": [0.0002, 0.0002, 0.0002, 0, 0, 0],
         "shape": {"type": "box", "size": [0.06, 0.04, 0.04]}}],
    "joints": [
        {"name": "crank", "type": "revolute", "parent": "ground", "child": "flywheel", "point": [0, 0, 0], "axis": [0, 0, 1],
         "initial_rate": {"angle": 10.0}},
        {"name": "crankpin", "type": "revolute", "parent": "flywheel", "child": "rod", "point": [0.1, 0, 0], "axis": [0, 0, 1]},
        {"name": "guide", "type": "prismatic", "parent": "ground", "child": "slider", "point": [0.4, 0, 0], "axis": [1, 0, 0]},
        {"name": "wristpin", "type": "revolute", "parent": "rod", "child": "slider", "point": [0.4, 0, 0], "axis": [0, 0, 1]}],
    "run": {"t_end": 10.0, "dt_out": 0.005, "rtol": 1e-9, "atol": 1e-11}})

# Free body spinning near its intermediate axis.
write("free-body", {
    "name": "free rigid body (tennis-racket theorem)",
    "description": "Torque-free body with Ixx < Izz < Iyy spinning about its intermediate axis (z), slightly perturbed: it flips periodically. Angular momentum is conserved. The spin axis is the intermediate z so that the yaw-pitch-roll chart never reaches pitch = ±90°.",
    "units": "SI", "gravity": [0, 0, 0],
    "bodies": [{"name": "racket", "mass": 2.0, "com": [0, 0, 0], "inertia": [1.0, 3.0, 2.0, 0, 0, 0],
                "shape": {"type": "box", "size": [0.7, 0.1, 0.4]}}],
    "joints": [{"name": "float", "type": "free", "parent": "ground", "child": "racket",
                "initial_rate": {"x": 0.1, "roll": 0.01, "pitch": 0.0, "yaw": 5.0}}],
    "run": {"t_end": 20.0, "dt_out": 0.01, "rtol": 1e-10, "atol": 1e-12}})

# Spring-suspended mass.
write("spring-mass", {
    "name": "spring-suspended mass",
    "description": "10 kg on a vertical guide hanging from a spring (k = 1000 N/m, free length 1 m, light damping): static deflection m g / k = 0.0981 m.",
    "units": "SI", "gravity": [0, 0, -9.81],
    "parameters": {"m": {"value": 10.0, "unit": "kg", "description": "suspended mass"},
                   "k": {"value": 1000.0, "unit": "N/m", "description": "spring stiffness"},
                   "c": {"value": 20.0, "unit": "N s/m", "description": "damping"}},
    "bodies": [{"name": "mass", "mass": "$m", "com": [0, 0, 0], "inertia": [0.1, 0.1, 0.1, 0, 0, 0],
                "shape": {"type": "box", "size": [0.2, 0.2, 0.2]}}],
    "joints": [{"name": "guide", "type": "prismatic", "parent": "ground", "child": "mass", "axis": [0, 0, 1]}],
    "forces": [{"name": "spring", "type": "spring_damper", "body_a": "ground", "point_a": [0, 0, 1], "body_b": "mass",
                "point_b": [0, 0, 0], "stiffness": "$k", "damping": "$c", "free_length": 1.0}],
    "run": {"t_end": 30.0, "dt_out": 0.01, "rtol": 1e-9, "atol": 1e-11}})
