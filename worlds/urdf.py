"""Generate the project's Gen3 7-DOF + 2F-85-like gripper URDF from the numbers in ``assets/gen3.yaml``.

The same file is loaded by PyBullet (simulation) and pinocchio (kinematics), so the
two agree by construction. Geometry is simple on purpose: each arm link is one
cylinder spanning its mesh bounding box along the link's long axis, the bracelet
adds a box for the vision module, the gripper is a housing and two prismatic
fingers with high-friction pads. No meshes.

Regenerate the committed file with ``python -m instruct2act.worlds.urdf``.
"""
from __future__ import annotations

import math
import sys
from pathlib import Path

import yaml

ASSETS = Path(__file__).resolve().parent / "assets"
NUMBERS_PATH = ASSETS / "gen3.yaml"
URDF_PATH = ASSETS / "gen3_2f85.urdf"

ARM_LINKS = ("base_link", "shoulder_link", "half_arm_1_link", "half_arm_2_link", "forearm_link",
             "spherical_wrist_1_link", "spherical_wrist_2_link", "bracelet_link")
ARM_JOINTS = tuple(f"joint_{i}" for i in range(1, 8))
FINGER_JOINTS = ("left_finger_joint", "right_finger_joint")
FINGER_LINKS = ("left_finger", "right_finger")
SMALL_SHELL = {"spherical_wrist_1_link", "spherical_wrist_2_link"}

_ANGLES = {"pi": math.pi, "-pi": -math.pi, "pi/2": math.pi / 2, "-pi/2": -math.pi / 2}
_COLOURS = {"shell": "0.75 0.76 0.78 1", "ring": "0.15 0.15 0.16 1", "gripper": "0.12 0.12 0.13 1",
            "pad": "0.30 0.30 0.32 1"}


def _angle(value) -> float:
    return _ANGLES[value] if isinstance(value, str) else float(value)


def _num(x: float) -> str:
    x = float(x)
    return "0" if x == 0 else repr(x)


def _vec(v) -> str:
    return " ".join(_num(x) for x in v)


def _origin(xyz=(0, 0, 0), rpy=(0, 0, 0)) -> str:
    return f'<origin xyz="{_vec(xyz)}" rpy="{_vec(_angle(a) for a in rpy)}"/>'


def _inertial(mass: float, com, inertia) -> str:
    ixx, ixy, ixz, iyy, iyz, izz = inertia
    return (f"    <inertial>\n      {_origin(com)}\n      <mass value=\"{_num(mass)}\"/>\n"
            f"      <inertia ixx=\"{_num(ixx)}\" ixy=\"{_num(ixy)}\" ixz=\"{_num(ixz)}\" "
            f"iyy=\"{_num(iyy)}\" iyz=\"{_num(iyz)}\" izz=\"{_num(izz)}\"/>\n    </inertial>\n")


def _shape(kind: str, origin: str, geometry: str, colour: str) -> str:
    """A visual and a collision element with the same geometry."""
    return (f"    <visual>\n      {origin}\n      <geometry>{geometry}</geometry>\n"
            f"      <material name=\"{kind}\"><color rgba=\"{_COLOURS[kind]}\"/></material>\n    </visual>\n"
            f"    <collision>\n      {origin}\n      <geometry>{geometry}</geometry>\n    </collision>\n")


def _um(v) -> list[float]:
    """Derived geometry rounded to 1 micrometre, so the file reads cleanly."""
    return [round(float(x), 6) for x in v]


def _box(centre, size, kind: str) -> str:
    return _shape(kind, _origin(_um(centre)), f'<box size="{_vec(_um(size))}"/>', kind)


def _cylinder_in_box(lo, hi, radius: float, kind: str) -> str:
    """A cylinder of ``radius`` along the longest side of the box [lo, hi], spanning it."""
    extent = [h - l for l, h in zip(lo, hi)]
    axis = max(range(3), key=lambda i: extent[i])
    centre = [(l + h) / 2 for l, h in zip(lo, hi)]
    rpy = [(0, "pi/2", 0), ("pi/2", 0, 0), (0, 0, 0)][axis]   # turn the cylinder's z onto the axis
    geometry = f'<cylinder radius="{_num(radius)}" length="{_num(round(extent[axis], 6))}"/>'
    return _shape(kind, _origin(_um(centre), rpy), geometry, kind)


def _box_inertia(mass: float, size) -> list[float]:
    a, b, c = size
    moments = [mass * (b * b + c * c) / 12, mass * (a * a + c * c) / 12, mass * (a * a + b * b) / 12]
    ixx, iyy, izz = (float(f"{m:.6g}") for m in moments)
    return [ixx, 0.0, 0.0, iyy, 0.0, izz]


def _frame_link(name: str) -> str:
    # A massless frame. The explicit zero <inertial> matters: PyBullet gives a link without
    # one a mass of 1 kg.
    return f'  <link name="{name}">\n{_inertial(0.0, (0, 0, 0), [0.0] * 6)}  </link>\n'


def _fixed(name: str, parent: str, child: str, xyz, rpy) -> str:
    return (f'  <joint name="{name}" type="fixed">\n    <parent link="{parent}"/>\n    <child link="{child}"/>\n'
            f"    {_origin(xyz, rpy)}\n  </joint>\n")


def _arm_links(n: dict) -> str:
    out = []
    boxes = n["collision_boxes"]
    radius = boxes["shell_radius"]
    for name in ARM_LINKS:
        link = n["links"][name]
        body = _inertial(link["mass"], link["com"], link["inertia"])
        lo, hi = boxes[name]["min"], boxes[name]["max"]
        if name == "bracelet_link":
            # Ring around joint 7 plus the vision module bulging towards -y; the module's face stops
            # 1 mm behind the colour sensor so the wrist camera sees past it.
            body += _cylinder_in_box([-radius["bracelet"], -radius["bracelet"], lo[2]],
                                     [radius["bracelet"], radius["bracelet"], hi[2]], radius["bracelet"], "ring")
            mod_lo, mod_hi = [-0.03, lo[1], -0.0575], [0.03, -0.02, hi[2]]
            body += _box([(a + b) / 2 for a, b in zip(mod_lo, mod_hi)],
                         [round(b - a, 6) for a, b in zip(mod_lo, mod_hi)], "ring")
        else:
            r = radius["small" if name in SMALL_SHELL else "large"]
            body += _cylinder_in_box(lo, hi, r, "shell")
        out.append(f'  <link name="{name}">\n{body}  </link>\n')
    return "".join(out)


def _arm_joints(n: dict) -> str:
    out = []
    for name in ARM_JOINTS:
        j = n["joints"][name]
        limit = f'effort="{_num(j["effort"])}" velocity="{_num(j["velocity"])}"'
        if j["type"] == "revolute":
            limit = f'lower="{_num(j["lower"])}" upper="{_num(j["upper"])}" ' + limit
        out.append(f'  <joint name="{name}" type="{j["type"]}">\n    <parent link="{j["parent"]}"/>\n'
                   f'    <child link="{j["child"]}"/>\n    {_origin(j["xyz"], j["rpy"])}\n'
                   f'    <axis xyz="0 0 1"/>\n    <limit {limit}/>\n  </joint>\n')
    ee = n["joints"]["end_effector"]
    out.append(_fixed("end_effector", ee["parent"], ee["child"], ee["xyz"], ee["rpy"]))
    return "".join(out)


def _gripper(n: dict) -> str:
    """Housing on the flange and two prismatic fingers closing along the flange's x axis.

    A finger's joint value is the distance of its pad's inner face from the tool
    axis, so the opening is the sum of the two values (0 .. stroke).
    """
    g = n["gripper"]
    pad = g["pad"]
    half = g["stroke"] / 2
    fmin, fmax = g["grip_force"]
    finger_speed = g["closing_speed"][1] / 2
    housing_top, housing_bottom = 0.015, 0.075
    base = _inertial(g["base_mass"], g["base_com"], g["base_inertia"])
    base += _cylinder_in_box([-0.0375, -0.0375, 0.0], [0.0375, 0.0375, housing_top], 0.0375, "gripper")
    base += _box([0, 0, (housing_top + housing_bottom) / 2], [0.09, 0.06, round(housing_bottom - housing_top, 6)],
                 "gripper")
    base = f'    <contact>\n      <lateral_friction value="{_num(g["body_friction"])}"/>\n    </contact>\n' + base
    out = [f'  <link name="gripper_base_link">\n{base}  </link>\n',
           _fixed("gripper_mount", "end_effector_link", "gripper_base_link", [0, 0, 0], [0, 0, 0])]

    strut_t, tip = 0.008, pad["centre_z"] + pad["length"] / 2
    strut_size = [strut_t, pad["width"], round(tip - housing_bottom + 0.005, 6)]
    strut_z = (housing_bottom - 0.005 + tip) / 2
    contact = (f'    <contact>\n      <lateral_friction value="{_num(g["pad_friction"])}"/>\n'
               '      <spinning_friction value="0.005"/>\n      <rolling_friction value="0"/>\n'
               '      <friction_anchor/>\n    </contact>\n')
    for side, name, joint in ((1, FINGER_LINKS[0], FINGER_JOINTS[0]), (-1, FINGER_LINKS[1], FINGER_JOINTS[1])):
        pad_centre = [side * pad["thickness"] / 2, 0, pad["centre_z"]]
        strut_centre = [side * (pad["thickness"] + strut_t / 2), 0, round(strut_z, 6)]
        body = contact + _inertial(g["finger_mass"], strut_centre, _box_inertia(g["finger_mass"], strut_size))
        body += _box(pad_centre, [pad["thickness"], pad["width"], pad["length"]], "pad")
        body += _box(strut_centre, strut_size, "gripper")
        out.append(f'  <link name="{name}">\n{body}  </link>\n')
        out.append(f'  <joint name="{joint}" type="prismatic">\n    <parent link="gripper_base_link"/>\n'
                   f'    <child link="{name}"/>\n    {_origin()}\n    <axis xyz="{side} 0 0"/>\n'
                   f'    <limit lower="0" upper="{_num(half)}" effort="{_num(fmax)}" velocity="{_num(finger_speed)}"/>\n'
                   f'  </joint>\n')
    assert fmin > 0
    out.append(_frame_link("tool_frame"))
    out.append(_fixed("tool_frame_joint", "end_effector_link", "tool_frame", [0, 0, g["tool_frame_z"]], [0, 0, 0]))
    return "".join(out)


def _camera(n: dict) -> str:
    out = []
    for name, f in n["vision_module"].items():
        if name == "source":
            continue
        out.append(_frame_link(name))
        out.append(_fixed(f"{name}_joint", "end_effector_link", name, f["xyz"], f["rpy"]))
    return "".join(out)


def load_numbers(path: Path = NUMBERS_PATH) -> dict:
    with open(path) as fh:
        return yaml.safe_load(fh)


def generate(numbers: dict | None = None) -> str:
    """The URDF text for the numbers (by default ``assets/gen3.yaml``)."""
    n = numbers if numbers is not None else load_numbers()
    head = ('<?xml version="1.0"?>\n'
            "<!-- Kinova Gen3 7-DOF (bracelet with vision module) + a 2F-85-like parallel gripper.\n"
            "     Generated by instruct2act.worlds.urdf from assets/gen3.yaml; do not edit by hand. -->\n"
            '<robot name="gen3_2f85">\n')
    return (head + _arm_links(n) + _frame_link("end_effector_link") + _arm_joints(n)
            + _gripper(n) + _camera(n) + "</robot>\n")


def main(argv: list[str] | None = None) -> int:
    """Rewrite ``assets/gen3_2f85.urdf`` from ``assets/gen3.yaml``."""
    URDF_PATH.write_text(generate())
    print(f"wrote {URDF_PATH}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
