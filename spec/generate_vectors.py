"""Generate the reference vectors spec/vectors/*.json from peer libraries.

Run from the repository root, in the peers' virtual environment:

    python3 -m venv .venv-peers
    .venv-peers/bin/pip install -r spec/requirements-peers.txt
    .venv-peers/bin/python spec/generate_vectors.py

Every stored quantity (T, J_space, J_body, J_hybrid) comes from the peers, never from
diffkin. Each one is computed by Pinocchio ("pin") and by at least one independent peer
(roboticstoolbox "rtb" for DH robots, modern_robotics "mr" for PoE robots), converted to
the conventions of spec/CONVENTIONS.md (order wv, the frame relations of section 4), and
the script aborts unless they agree to TOLERANCE. The stored numbers are Pinocchio's.

The DH robots are read from models/*.json, and those files are checked against the
built-in models of roboticstoolbox (and the Panda also against example-robot-data's
URDF) before any vector is written.
"""

import importlib.metadata
import json
import math
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import modern_robotics as mr
import numpy as np
import pinocchio as pin
import roboticstoolbox as rtb
from spatialmath import SE3

ROOT = Path(__file__).resolve().parent.parent
MODELS = ROOT / "models"
VECTORS = ROOT / "spec" / "vectors"

TOLERANCE = 1e-9
SINGULAR_VALUE_ZERO = 1e-9
BOOK_PRINT_TOLERANCE = 1e-8
MR_NEAR_ZERO = 1e-6
PRISMATIC_RANGE = (0.3, 1.3)
QUANTITIES = ("T", "J_space", "J_body", "J_hybrid")
LINEAR = 3
ALL_ROWS = list(range(6))

PEER_PACKAGES = {"pin": "pin", "rtb": "roboticstoolbox-python", "mr": "modern_robotics"}

PEER_MAPPING = {
    "pin": "Pinocchio: T = oMf of the end-effector frame; J_space = getFrameJacobian WORLD, "
    "J_body = LOCAL, J_hybrid = LOCAL_WORLD_ALIGNED, each reordered vw -> wv",
    "rtb": "roboticstoolbox DHRobot: T = fkine; J_hybrid = jacob0, J_body = jacobe, each "
    "reordered vw -> wv; J_space = J_hybrid shifted to the world origin, "
    "[[I, 0], [[p], I]] J_hybrid",
    "mr": "modern_robotics: T = FKinSpace / FKinBody; J_space = JacobianSpace, J_body = "
    "JacobianBody (with B_i = Ad_{M^-1} S_i or S_i = Ad_M B_i), J_hybrid = J_space shifted "
    "to p, [[I, 0], [-[p], I]] J_space",
}

FLAG_NOTES = {
    "random": "q drawn from a seeded uniform distribution: revolute joints in [-pi, pi), "
    "prismatic joints in [0.3, 1.3) m",
    "zero": "the home configuration q = 0",
    "lesson": "the lesson's configuration of the planar 2R, q = (0.5, -0.3)",
    "singular": "a singular configuration: the Jacobian loses rank (its smallest singular "
    "value is below 1e-9); for the planar 2R the rank of the rows (v_x, v_y) of J_hybrid, "
    "the lesson's 2x2 position Jacobian",
    "small_angle": "joint values of 1e-7, where exp/log formulas need their small-angle "
    "branches. modern_robotics rounds |omega theta| < 1e-6 to no rotation in MatrixExp6, "
    "so it is not a peer for these cases",
    "theta_pi": "q1 = pi, where rotations by pi test the trigonometry of exp",
    "book": "the worked example of Modern Robotics (Lynch and Park), the JacobianSpace and "
    "JacobianBody examples; the stored Jacobian also matches the book's printed values "
    "to 1e-8",
    "pitch": "screw joints with non-zero pitch h = w . v",
    "modified_dh": "modified (Craig) DH parameters",
    "prismatic": "the robot has a prismatic joint",
    "base_tool": "non-identity base and tool transforms",
    "urdf": "a URDF model, imported between two links; its path is relative to the vector file",
    "mimic": "the robot has mimic joints: followers whose value is multiplier * leader + offset, "
    "not entries of q (spec/CONVENTIONS.md section 6.5)",
    "off_chain": "a follower's leader is off the chain (another branch of the URDF): an entry of "
    "q that moves the chain only through its followers (spec/CONVENTIONS.md section 6.5)",
}

BOOK_SCREWS = [
    [0.0, 0.0, 1.0, 0.0, 0.2, 0.2],
    [1.0, 0.0, 0.0, 2.0, 0.0, 3.0],
    [0.0, 1.0, 0.0, 0.0, 2.0, 1.0],
    [1.0, 0.0, 0.0, 0.2, 0.3, 0.4],
]
BOOK_THETA = [0.2, 1.1, 0.1, 1.2]
BOOK_JACOBIAN_SPACE = [
    [0.0, 0.98006658, -0.09011564, 0.95749426],
    [0.0, 0.19866933, 0.4445544, 0.28487557],
    [1.0, 0.0, 0.89120736, -0.04528405],
    [0.0, 1.95218638, -2.21635216, -0.51161537],
    [0.2, 0.43654132, -2.43712573, 2.77535713],
    [0.2, 2.96026613, 3.23573065, 2.22512443],
]
BOOK_JACOBIAN_BODY = [
    [-0.04528405, 0.99500417, 0.0, 1.0],
    [0.74359313, 0.09304865, 0.36235775, 0.0],
    [-0.66709716, 0.03617541, -0.93203909, 0.0],
    [2.32586047, 1.66809, 0.56410831, 0.2],
    [-1.44321167, 2.94561275, 1.43306521, 0.3],
    [-2.06639565, 1.82881722, -1.58868628, 0.4],
]

# Rigid transforms chosen for the vectors. Their rotations have exact decimal entries
# and are not symmetric, so a transposed rotation cannot pass unnoticed.
BOOK_M = [
    [0.36, 0.48, -0.8, 1.0],
    [-0.8, 0.6, 0.0, 2.0],
    [0.48, 0.64, 0.6, 0.5],
    [0.0, 0.0, 0.0, 1.0],
]
TILTED_BASE = [
    [0.36, 0.48, -0.8, 0.5],
    [0.8, -0.6, 0.0, -0.25],
    [-0.48, -0.64, -0.6, 2.4],
    [0.0, 0.0, 0.0, 1.0],
]
ANGLED_TOOL = [
    [0.6, 0.0, 0.8, 0.02],
    [0.0, 1.0, 0.0, -0.03],
    [-0.8, 0.0, 0.6, 0.12],
    [0.0, 0.0, 0.0, 1.0],
]


class VectorError(Exception):
    """A peer disagreement or a failed check; the message says where and by how much."""


# ----------------------------------------------------------------------------------------
# Small math helpers (conventions only: reordering and the exact relations of section 4)


def vw_to_wv(J):
    """Reorder a 6xn Jacobian from (v, omega) rows to (omega, v) rows."""
    return np.vstack([J[3:], J[:3]])


def skew(p):
    """The matrix [p] with [p] x = p x x."""
    return np.array([[0.0, -p[2], p[1]], [p[2], 0.0, -p[0]], [-p[1], p[0], 0.0]])


def shift_reference_point(J, point):
    """Move the reference point of a wv Jacobian by point: [[I, 0], [-[point], I]] J."""
    shifted = J.copy()
    shifted[3:] -= skew(point) @ J[:3]
    return shifted


def max_abs_difference(a, b):
    """The largest entrywise |a - b|."""
    return float(np.max(np.abs(np.asarray(a) - np.asarray(b))))


# ----------------------------------------------------------------------------------------
# Model files


def load_model(name):
    """Read models/<name>.json."""
    with open(MODELS / f"{name}.json", encoding="utf-8") as f:
        return json.load(f)


def transform(model, key):
    """The model's base or tool as a 4x4 array (identity when absent)."""
    return np.array(model.get(key, np.eye(4)), dtype=float)


def dh_joints(model):
    """The DH joints with alpha and theta converted to radians."""
    scale = math.pi / 180.0 if model.get("angle_unit", "rad") == "deg" else 1.0
    return [dict(joint, alpha=joint["alpha"] * scale, theta=joint["theta"] * scale) for joint in model["dh"]["joints"]]


def joint_types(model):
    """The joint types, in order; a PoE screw with omega = 0 is prismatic."""
    if "dh" in model:
        return [joint["type"] for joint in model["dh"]["joints"]]
    return ["prismatic" if not any(screw[:3]) else "revolute" for screw in model["poe"]["screws"]]


# ----------------------------------------------------------------------------------------
# Pinocchio


def pin_dh_link(joint, convention):
    """The fixed part C_i of a DH row, as a pin.SE3 (spec/CONVENTIONS.md section 6.3)."""
    rz = pin.SE3(pin.utils.rotate("z", joint["theta"]), np.zeros(3))
    tz = pin.SE3(np.eye(3), np.array([0.0, 0.0, joint["d"]]))
    tx = pin.SE3(np.eye(3), np.array([joint["a"], 0.0, 0.0]))
    rx = pin.SE3(pin.utils.rotate("x", joint["alpha"]), np.zeros(3))
    return rz * tz * tx * rx if convention == "standard" else rx * tx * rz * tz


def pin_model_dh(model):
    """A Pinocchio chain of RZ/PZ joints for a DH model, with an end-effector frame "ee".

    Standard DH: A_i(q) = J(q_i) C_i, so joint i sits at C_{i-1}. Modified DH:
    A_i(q) = C_i J(q_i), so joint i sits at C_i.
    """
    convention = model["dh"]["convention"]
    robot = pin.Model()
    parent = 0
    placement = pin.SE3(transform(model, "base"))
    for i, joint in enumerate(dh_joints(model), start=1):
        link = pin_dh_link(joint, convention)
        if convention == "modified":
            placement = placement * link
        joint_model = pin.JointModelPZ() if joint["type"] == "prismatic" else pin.JointModelRZ()
        parent = robot.addJoint(parent, joint_model, placement, f"joint{i}")
        placement = link if convention == "standard" else pin.SE3.Identity()
    end = placement * pin.SE3(transform(model, "tool"))
    robot.addFrame(pin.Frame("ee", parent, end, pin.FrameType.OP_FRAME))
    return mimic_pin_model(robot, model)


def space_screws_vw(model):
    """The PoE screws in the space form at home, each as a Pinocchio (v, omega) vector."""
    screws = [np.array(s, dtype=float) for s in model["poe"]["screws"]]
    vw = [np.concatenate([s[3:], s[:3]]) for s in screws]
    if model["poe"]["form"] == "body":
        ad_m = pin.SE3(np.array(model["poe"]["M"], dtype=float)).action
        vw = [ad_m @ s for s in vw]
    return vw


def pin_model_poe(model):
    """A Pinocchio chain for a PoE model of revolute, screw and prismatic joints.

    Joint i is placed, with axes parallel to the base frame, at the point r_i = w_i x v_i of
    its axis nearest the base origin, and moves about w_i with pitch h_i = w_i . v_i
    (JointModelRevoluteUnaligned, or JointModelHelicalUnaligned when h_i != 0); a prismatic
    joint (w_i = 0) slides along v_i (JointModelPrismaticUnaligned). The base transform
    places the first joint, the tool follows M.
    """
    robot = pin.Model()
    parent = 0
    previous = np.zeros(3)
    for i, screw in enumerate(space_screws_vw(model), start=1):
        v, w = screw[:3], screw[3:]
        if not np.any(w):
            joint_model, point = pin.JointModelPrismaticUnaligned(v), previous
        else:
            point, pitch = np.cross(w, v), float(w @ v)
            if pitch == 0.0:
                joint_model = pin.JointModelRevoluteUnaligned(w)
            else:
                joint_model = pin.JointModelHelicalUnaligned(w, pitch)
        placement = pin.SE3(np.eye(3), point - previous)
        if i == 1 and "base" in model:
            placement = pin.SE3(transform(model, "base")) * placement
        parent = robot.addJoint(parent, joint_model, placement, f"joint{i}")
        previous = point
    end = pin.SE3(np.eye(3), -previous) * pin.SE3(np.array(model["poe"]["M"], dtype=float))
    if "tool" in model:
        end = end * pin.SE3(transform(model, "tool"))
    robot.addFrame(pin.Frame("ee", parent, end, pin.FrameType.OP_FRAME))
    return mimic_pin_model(robot, model)


def mimic_pin_model(robot, model):
    """The Pinocchio model with each follower of the model's joints made a JointModelMimic of
    its leader (pin.transformJointIntoMimic), its offset in radians."""
    rows = model["dh"]["joints"] if "dh" in model else model["poe"].get("joints", [])
    names = [row.get("name", f"joint{i + 1}") for i, row in enumerate(rows)]
    types = joint_types(model)
    for i, row in enumerate(rows):
        if "mimic" in row:
            mimic = row["mimic"]
            offset = mimic.get("offset", 0.0) * (angle_scale(model) if types[i] != "prismatic" else 1.0)
            robot = pin.transformJointIntoMimic(
                robot, names.index(mimic["joint"]) + 1, i + 1, mimic.get("multiplier", 1.0), offset
            )
    return robot


def angle_scale(model):
    """Radians per unit of the model's angles."""
    return math.pi / 180.0 if model.get("angle_unit", "rad") == "deg" else 1.0


def mimic_map(model):
    """(E, c) with q_chain = E q + c for the model's mimic joints (spec/CONVENTIONS.md §6.5):
    E has a row per chain joint and a column per independent joint."""
    rows = model["dh"]["joints"] if "dh" in model else model["poe"].get("joints", [])
    types = joint_types(model)
    names = [row.get("name", f"joint{i + 1}") for i, row in enumerate(rows)] or [
        f"joint{i + 1}" for i in range(len(types))
    ]
    independent = [name for name, row in zip(names, rows or [{}] * len(names)) if "mimic" not in row]
    E, c = np.zeros((len(names), len(independent))), np.zeros(len(names))
    for i, row in enumerate(rows or [{}] * len(names)):
        if "mimic" not in row:
            E[i, independent.index(names[i])] = 1.0
            continue
        mimic = row["mimic"]
        E[i, independent.index(mimic["joint"])] = mimic.get("multiplier", 1.0)
        c[i] = mimic.get("offset", 0.0) * (angle_scale(model) if types[i] != "prismatic" else 1.0)
    return E, c


def chain_rule_peer(full, E, c):
    """A peer of a robot with mimic joints from a peer of its chain with every joint
    independent: q_chain = E q + c, T the same, J = J_chain E (spec/CONVENTIONS.md §6.5)."""

    def evaluate(q):
        values = full(E @ np.asarray(q, dtype=float) + c)
        if values is None:
            return None
        return {key: value if key == "T" else value @ E for key, value in values.items()}

    return evaluate


def pin_peer(model):
    """Pinocchio's T and Jacobians (order wv) as a function of q."""
    robot = pin_model_dh(model) if "dh" in model else pin_model_poe(model)
    data = robot.createData()
    frame = robot.getFrameId("ee")

    def evaluate(q):
        q = np.asarray(q, dtype=float)
        pin.framesForwardKinematics(robot, data, q)

        def jacobian(reference_frame):
            return vw_to_wv(pin.computeFrameJacobian(robot, data, q, frame, reference_frame))

        return {
            "T": data.oMf[frame].homogeneous.copy(),
            "J_space": jacobian(pin.WORLD),
            "J_body": jacobian(pin.LOCAL),
            "J_hybrid": jacobian(pin.LOCAL_WORLD_ALIGNED),
        }

    return evaluate


# ----------------------------------------------------------------------------------------
# roboticstoolbox


def rtb_robot(model):
    """A roboticstoolbox DHRobot for a DH model (theta or d offsets as rtb's offset)."""
    modified = model["dh"]["convention"] == "modified"
    revolute = rtb.RevoluteMDH if modified else rtb.RevoluteDH
    prismatic = rtb.PrismaticMDH if modified else rtb.PrismaticDH
    links = []
    for joint in dh_joints(model):
        if joint["type"] == "prismatic":
            link = prismatic(theta=joint["theta"], a=joint["a"], alpha=joint["alpha"], offset=joint["d"])
        else:
            link = revolute(d=joint["d"], a=joint["a"], alpha=joint["alpha"], offset=joint["theta"])
        links.append(link)
    return rtb.DHRobot(
        links, name=model.get("name", ""), base=SE3(transform(model, "base")), tool=SE3(transform(model, "tool"))
    )


def rtb_peer(model):
    """roboticstoolbox's T and Jacobians (order wv) as a function of q."""
    robot = rtb_robot(model)

    def evaluate(q):
        T = robot.fkine(q).A
        hybrid = vw_to_wv(robot.jacob0(q))
        return {
            "T": T,
            "J_space": shift_reference_point(hybrid, -T[:3, 3]),
            "J_body": vw_to_wv(robot.jacobe(q)),
            "J_hybrid": hybrid,
        }

    return evaluate


# ----------------------------------------------------------------------------------------
# modern_robotics


def mr_peer(model):
    """modern_robotics' T and Jacobians (order wv) as a function of q, with the model's base
    B and tool: T = B T_chain tool, J_space = Ad_B J_space,chain, J_body = Ad_tool^-1 J_body,chain.

    It declines (returns None) for q with a joint value 0 < |q_i| < 1e-6, which its
    MatrixExp6 rounds to no rotation at all.
    """
    M = np.array(model["poe"]["M"], dtype=float)
    screws = np.array(model["poe"]["screws"], dtype=float).T
    base, tool = transform(model, "base"), transform(model, "tool")
    if model["poe"]["form"] == "space":
        space, body = screws, mr.Adjoint(mr.TransInv(M)) @ screws
    else:
        space, body = mr.Adjoint(M) @ screws, screws

    def evaluate(q):
        q = np.asarray(q, dtype=float)
        if np.any((q != 0.0) & (np.abs(q) < MR_NEAR_ZERO)):
            return None
        if model["poe"]["form"] == "space":
            T = base @ mr.FKinSpace(M, space, q) @ tool
        else:
            T = base @ mr.FKinBody(M, body, q) @ tool
        J_space = mr.Adjoint(base) @ mr.JacobianSpace(space, q)
        return {
            "T": T,
            "J_space": J_space,
            "J_body": mr.Adjoint(mr.TransInv(tool)) @ mr.JacobianBody(body, q),
            "J_hybrid": shift_reference_point(J_space, T[:3, 3]),
        }

    return evaluate


# ----------------------------------------------------------------------------------------
# Checks of the model files against peers' built-in models


def check_fk(label, expected, actual, qs):
    """Assert that two FK functions agree to TOLERANCE at every q in qs."""
    for q in qs:
        difference = max_abs_difference(expected(q), actual(q))
        if difference > TOLERANCE:
            raise VectorError(f"{label}: FK differs by {difference:.3e} at q = {q.tolist()}")


def check_model_files():
    """Check models/*.json against rtb's built-in DH models and example-robot-data's Panda.

    rtb's Panda puts the flange offset into d7 and adds its hand as a tool,
    Tz(0.103 m) Rz(-45 deg); models/panda.json ends at the flange, so rtb's tool is
    removed for the comparison.
    """
    rng = np.random.default_rng(2024)
    builtin_panda = rtb.models.DH.Panda()
    builtin_panda.tool = SE3()
    builtins = {
        "puma560": rtb.models.DH.Puma560(),
        "stanford": rtb.models.DH.Stanford(),
        "panda": builtin_panda,
    }
    for name, builtin in builtins.items():
        model = load_model(name)
        qs = [random_q(rng, joint_types(model)) for _ in range(5)]
        label = f"models/{name}.json vs rtb.models.DH.{type(builtin).__name__}()"
        for peer_name, peer in (("rtb", rtb_peer(model)), ("pin", pin_peer(model))):
            check_fk(f"{label}, {peer_name}", lambda q: builtin.fkine(q).A, lambda q: peer(q)["T"], qs)
    panda = pin_peer(load_model("panda"))
    qs = [random_q(rng, ["revolute"] * 7) for _ in range(5)]
    check_fk(
        "models/panda.json (pin) vs panda_link8 of example-robot-data", urdf_panda_flange(), lambda q: panda(q)["T"], qs
    )


def example_robot_data_urdf(name, folder):
    """The path of a URDF shipped by the example-robot-data package."""
    files = importlib.metadata.files("example-robot-data")
    return Path(next(f for f in files if f.name == name and folder in str(f)).locate())


def urdf_panda_flange():
    """FK of frame panda_link8 (the flange) of example-robot-data's panda.urdf."""
    robot = pin.buildModelFromUrdf(str(example_robot_data_urdf("panda.urdf", "panda_description")))
    data = robot.createData()
    frame = robot.getFrameId("panda_link8")

    def fk(q):
        pin.framesForwardKinematics(robot, data, np.concatenate([q, np.zeros(robot.nq - 7)]))
        return data.oMf[frame].homogeneous

    return fk


# ----------------------------------------------------------------------------------------
# Cases


def random_q(rng, types):
    """One q drawn as FLAG_NOTES["random"] says."""
    return np.array(
        [rng.uniform(*PRISMATIC_RANGE) if kind == "prismatic" else rng.uniform(-math.pi, math.pi) for kind in types]
    )


def case(q, comment, flags, printed=None):
    """A case specification: q, its comment and flags, and values printed in a book."""
    return {"q": [float(x) for x in q], "comment": comment, "flags": list(flags), "printed": printed or {}}


def random_cases(seed, types, count):
    """count cases with seeded random q."""
    rng = np.random.default_rng(seed)
    return [case(random_q(rng, types), f"random q (seed {seed}, draw {k + 1})", ["random"]) for k in range(count)]


def standard_cases(seed, types, singular, small_angle_is_singular=False):
    """Random q, q = 0 (singular for every spatial robot here), every joint at 1e-7,
    q1 = pi with the other joints random, and the given singular cases."""
    rng = np.random.default_rng(seed + 1)
    theta_pi = random_q(rng, types)
    theta_pi[0] = math.pi
    small_angle = ["small_angle"] + (["singular"] if small_angle_is_singular else [])
    return (
        random_cases(seed, types, 5)
        + [
            case(np.zeros(len(types)), "home configuration q = 0", ["zero", "singular"]),
            case(np.full(len(types), 1e-7), "every joint at 1e-7", small_angle),
            case(theta_pi, "q1 = pi, the other joints random", ["theta_pi"]),
        ]
        + singular
    )


# ----------------------------------------------------------------------------------------
# Evaluating and checking one case


def evaluate_case(case_id, peers, spec):
    """Run every peer on the case's q; return Pinocchio's values and who agreed.

    Every peer that answers must agree with Pinocchio on every quantity, and every
    quantity must be agreed by at least two peers.
    """
    results = {name: peer(spec["q"]) for name, peer in peers.items()}
    reference = results["pin"]
    agreed_by = {}
    for quantity in QUANTITIES:
        agreed_by[quantity] = ["pin"]
        for name, result in results.items():
            if name == "pin" or result is None:
                continue
            difference = max_abs_difference(reference[quantity], result[quantity])
            if difference > TOLERANCE:
                raise VectorError(
                    f"{case_id}: {quantity}: pin and {name} differ by {difference:.3e} (tolerance {TOLERANCE})"
                )
            agreed_by[quantity].append(name)
        if len(agreed_by[quantity]) < 2:
            raise VectorError(f"{case_id}: {quantity}: no second peer answered")
    return reference, agreed_by


def check_singularity(case_id, spec, values, rows):
    """Assert that a case is flagged singular exactly when the rows of J_hybrid lose rank."""
    J = values["J_hybrid"][rows]
    smallest = np.linalg.svd(J, compute_uv=False)[-1]
    if ("singular" in spec["flags"]) != (smallest <= SINGULAR_VALUE_ZERO):
        raise VectorError(f"{case_id}: smallest singular value {smallest:.3e} does not match flags {spec['flags']}")


def check_printed(case_id, spec, values):
    """Assert that a case matches the values printed in the book, where it has them."""
    for quantity, printed in spec["printed"].items():
        difference = max_abs_difference(values[quantity], printed)
        if difference > BOOK_PRINT_TOLERANCE:
            raise VectorError(f"{case_id}: {quantity} differs from the book's printed value by {difference:.3e}")


def build_case(case_id, spec, group_spec):
    """The JSON object of one case, after every check has passed."""
    values, agreed_by = evaluate_case(case_id, group_spec["peers"], spec)
    check_singularity(case_id, spec, values, group_spec["singular_rows"])
    check_printed(case_id, spec, values)
    entry = {"id": case_id, "comment": spec["comment"], "flags": spec["flags"] + group_spec["flags"], "q": spec["q"]}
    entry.update({quantity: values[quantity].tolist() for quantity in QUANTITIES})
    entry["agreed_by"] = agreed_by
    return entry


# ----------------------------------------------------------------------------------------
# The vector files


def group(model, comment, peers, cases, flags=(), singular_rows=ALL_ROWS):
    """A group specification: a model, the peers that evaluate it, its cases, the flags
    of all its cases, and the rows of J_hybrid whose rank defines "singular"."""
    return {
        "model": model,
        "comment": comment,
        "peers": peers,
        "cases": cases,
        "flags": list(flags),
        "singular_rows": singular_rows,
    }


def dh_group(model, comment, cases, **options):
    """A group of a DH model, evaluated by Pinocchio and roboticstoolbox."""
    return group(model, comment, {"pin": pin_peer(model), "rtb": rtb_peer(model)}, cases, **options)


def poe_group(model, comment, cases, extra_peers=None, **options):
    """A group of a PoE model, evaluated by Pinocchio, modern_robotics and extra_peers."""
    peers = {"pin": pin_peer(model), "mr": mr_peer(model), **(extra_peers or {})}
    return group(model, comment, peers, cases, **options)


def planar2r_file():
    """The lesson's planar 2R, as its DH model file and as a PoE space-form model."""
    dh_model = load_model("planar2r")
    poe_model = {
        "name": "planar 2R (PoE, space form)",
        "source": "The lesson's planar 2R arm in space-form PoE: S1 = (0,0,1,0,0,0), "
        "S2 = (0,0,1,0,-1,0), M = translation (1.8, 0, 0); the same arm as "
        "models/planar2r.json.",
        "poe": {
            "form": "space",
            "screws": [[0.0, 0.0, 1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0, -1.0, 0.0]],
            "M": [[1.0, 0.0, 0.0, 1.8], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]],
        },
    }
    cases = [
        case([0.5, -0.3], "the lesson's configuration", ["lesson"]),
        case([0.0, 0.0], "home configuration q = 0, arm stretched out along x", ["zero", "singular"]),
        case([0.7, 0.0], "q2 = 0, arm stretched out", ["singular"]),
        case([-1.2, math.pi], "q2 = pi, arm folded back", ["singular"]),
        case([1e-7, 1e-7], "both joints at 1e-7", ["small_angle"]),
        case([math.pi, 0.4], "q1 = pi", ["theta_pi"]),
    ] + random_cases(2, ["revolute"] * 2, 4)
    position_rows = [LINEAR, LINEAR + 1]
    return (
        "The lesson's planar 2R arm (a1 = 1 m, a2 = 0.8 m), described twice: by the standard "
        "DH model models/planar2r.json and by a space-form PoE model. Both groups hold the "
        "same q and, being the same arm, the same values.",
        [
            dh_group(dh_model, "models/planar2r.json (standard DH).", cases, singular_rows=position_rows),
            poe_group(
                poe_model,
                "Space-form PoE model of the same arm. Peers: pin, mr, "
                "and rtb evaluating models/planar2r.json (the same arm).",
                cases,
                extra_peers={"rtb": rtb_peer(dh_model)},
                singular_rows=position_rows,
            ),
        ],
    )


def modern_robotics_file():
    """The Modern Robotics JacobianSpace and JacobianBody examples, with pitched screws."""
    groups = []
    for form, seed, printed in (("space", 7, BOOK_JACOBIAN_SPACE), ("body", 8, BOOK_JACOBIAN_BODY)):
        example = f"Jacobian{form.capitalize()}"
        quantity = f"J_{form}"
        model = {
            "name": f"Modern Robotics {example} example",
            "source": f"K. M. Lynch and F. C. Park, Modern Robotics (2017): the screw list "
            f"and thetalist of the {example} example (modern_robotics 1.1.1), as "
            f"{form}-form screws. M is not from the book; it was chosen for these "
            f"vectors.",
            "poe": {"form": form, "screws": BOOK_SCREWS, "M": BOOK_M},
        }
        cases = [
            case(
                BOOK_THETA,
                f"the book's thetalist; {quantity} is the book's output",
                ["book"],
                printed={quantity: printed},
            )
        ]
        cases += random_cases(seed, ["revolute"] * 4, 5)
        groups.append(
            poe_group(
                model,
                f"The book's {example} example: its screw list as {form}-form screws. The book "
                f"gives no M; this group uses a rigid M of our choice (rotation rows "
                f"(0.36, 0.48, -0.8), (-0.8, 0.6, 0), (0.48, 0.64, 0.6), translation "
                f"(1, 2, 0.5)), which changes T and the other Jacobians but not {quantity}.",
                cases,
                flags=["pitch"],
            )
        )
    return (
        "The Jacobian examples of Modern Robotics (Lynch and Park): four screw joints with "
        "pitch, once in space form and once in body form, at the book's thetalist and at "
        "random q.",
        groups,
    )


def wrist_singular_case():
    """The wrist singularity of a 6R arm with a spherical wrist: q5 = 0."""
    return case(
        [0.4, -0.9, 0.6, 1.1, 0.0, -0.5], "wrist singularity: q5 = 0 aligns the axes of joints 4 and 6", ["singular"]
    )


def puma560_file():
    """The PUMA 560, as models/puma560.json and again with a base and a tool."""
    model = load_model("puma560")
    types = joint_types(model)
    mounted = dict(
        model,
        name="PUMA 560, tilted base and angled tool",
        source=model["source"] + " Base and tool chosen for these vectors.",
        base=TILTED_BASE,
        tool=ANGLED_TOOL,
    )
    mounted_cases = random_cases(561, types, 3) + [
        case(np.zeros(6), "home configuration q = 0", ["zero", "singular"]),
        wrist_singular_case(),
    ]
    return (
        "The PUMA 560 (standard DH, angles in degrees in the model file), as "
        "models/puma560.json and mounted on a tilted base with an angled tool.",
        [
            dh_group(model, "models/puma560.json.", standard_cases(560, types, [wrist_singular_case()])),
            dh_group(
                mounted, "models/puma560.json with a non-identity base and tool.", mounted_cases, flags=["base_tool"]
            ),
        ],
    )


def panda_file():
    """The Franka Emika Panda (modified DH, flange as the tool)."""
    model = load_model("panda")
    singular = case(
        [0.3, 0.0, -0.4, 0.0, 0.5, 1.2, -0.7], "q2 = q4 = 0: the axes of joints 1, 3 and 5 coincide", ["singular"]
    )
    return (
        "The Franka Emika Panda (modified DH), models/panda.json, end effector at the flange.",
        [
            dh_group(
                model,
                "models/panda.json (modified DH; tool = flange, Tz(0.107 m)).",
                standard_cases(7, joint_types(model), [singular]),
                flags=["modified_dh"],
            )
        ],
    )


def stanford_file():
    """The Stanford arm (standard DH, prismatic joint 3)."""
    model = load_model("stanford")
    return (
        "The Stanford arm (standard DH, prismatic joint 3), models/stanford.json. With "
        "q3 = 0 the wrist centre lies on the axis of joint 2 and the arm is singular, so "
        "q = 0 is singular, and so (to 1e-9) is the small-angle case with q3 = 1e-7 m.",
        [
            dh_group(
                model,
                "models/stanford.json (joint 3 prismatic, q3 in metres).",
                standard_cases(1969, joint_types(model), [wrist_singular_case()], small_angle_is_singular=True),
                flags=["prismatic"],
            )
        ],
    )


# ----------------------------------------------------------------------------------------
# URDF import: example-robot-data's UR5 and Panda, evaluated by Pinocchio and roboticstoolbox


URDF_ROBOTS = {
    # stem: (file, folder in example-robot-data, base link, tip link, dof, whether every
    # joint at 1e-7 is singular: the UR5's wrist is, at q5 ~ 0; the Panda's smallest
    # singular value there is 8e-8)
    "ur5": ("ur5_robot.urdf", "ur_description", "base_link", "tool0", 6, True),
    "panda": ("panda.urdf", "panda_description", "panda_link0", "panda_link8", 7, False),
    "ur10": ("ur10_robot.urdf", "ur_description", "base_link", "tool0", 6, True),
}


def kinematic_copy(source, destination):
    """Copy a URDF without its <visual> and <collision> elements (whose package:// mesh
    paths the peers would try to resolve); the kinematics are untouched."""
    tree = ET.parse(source)
    for link in tree.getroot().findall("link"):
        for child in list(link):
            if child.tag in ("visual", "collision"):
                link.remove(child)
    destination.parent.mkdir(parents=True, exist_ok=True)
    tree.write(destination, encoding="unicode", xml_declaration=True)


def pin_urdf_peer(path, base, tip, joint_names, mimic=False):
    """Pinocchio's T_base_tip and Jacobians (order wv, relative to the base link) for the
    chain joints joint_names, the other joints of the URDF held at 0; with ``mimic``, the
    URDF's mimic joints are Pinocchio's (buildModelFromUrdf(..., mimic=True))."""
    robot = pin.buildModelFromUrdf(str(path), mimic=mimic)
    data = robot.createData()
    base_id, tip_id = robot.getFrameId(base), robot.getFrameId(tip)
    joints = [robot.joints[robot.getJointId(name)] for name in joint_names]
    columns, entries = [joint.idx_v for joint in joints], [joint.idx_q for joint in joints]

    def evaluate(q):
        q_full = pin.neutral(robot)
        q_full[entries] = q
        pin.framesForwardKinematics(robot, data, q_full)
        T_w_base = data.oMf[base_id]
        Ad_base_w = T_w_base.inverse().action  # (v, w) order, as Pinocchio's Jacobians

        def jacobian(reference):
            return pin.computeFrameJacobian(robot, data, q_full, tip_id, reference)[:, columns]

        rotate = np.kron(np.eye(2), T_w_base.rotation.T)
        return {
            "T": (T_w_base.inverse() * data.oMf[tip_id]).homogeneous,
            "J_space": vw_to_wv(Ad_base_w @ jacobian(pin.WORLD)),
            "J_body": vw_to_wv(jacobian(pin.LOCAL)),
            "J_hybrid": vw_to_wv(rotate @ jacobian(pin.LOCAL_WORLD_ALIGNED)),
        }

    return evaluate


def rtb_urdf_peer(path, base, tip):
    """roboticstoolbox's T_base_tip and Jacobians (order wv) from its own URDF reader."""
    robot = rtb.Robot.URDF(str(path))

    def evaluate(q):
        q_full = np.zeros(robot.n)
        q_full[: len(q)] = q
        T = robot.fkine(q_full, start=base, end=tip).A
        hybrid = vw_to_wv(robot.jacob0(q_full, start=base, end=tip))
        return {
            "T": T,
            "J_space": shift_reference_point(hybrid, -T[:3, 3]),
            "J_body": vw_to_wv(robot.jacobe(q_full, start=base, end=tip)),
            "J_hybrid": hybrid,
        }

    return evaluate


def rtb_urdf_chain_peer(path, base, tip, child_links):
    """roboticstoolbox's T_base_tip and Jacobians (order wv) for the chain joints that move
    child_links, each taken as independent, the other joints of the URDF held at 0; the
    Jacobians have a column per joint of the path from base to tip, in order."""
    robot = rtb.Robot.URDF(str(path))
    index = {link.name: link.jindex for link in robot.links if link.jindex is not None}
    columns = [index[link] for link in child_links]

    def evaluate(q):
        q_full = np.zeros(robot.n)
        q_full[columns] = q
        T = robot.fkine(q_full, start=base, end=tip).A
        hybrid = vw_to_wv(robot.jacob0(q_full, start=base, end=tip))
        body = vw_to_wv(robot.jacobe(q_full, start=base, end=tip))
        return {
            "T": T,
            "J_space": shift_reference_point(hybrid, -T[:3, 3]),
            "J_body": body,
            "J_hybrid": hybrid,
        }

    return evaluate


def urdf_file():
    """example-robot-data's UR5 and Panda URDFs, imported between two links."""
    groups = []
    for stem, (name, folder, base, tip, dof, small_angle_singular) in URDF_ROBOTS.items():
        copy = VECTORS / "urdf" / f"{stem}.urdf"
        kinematic_copy(example_robot_data_urdf(name, folder), copy)
        joints = [
            j.get("name")
            for j in ET.parse(copy).getroot().findall("joint")
            if j.get("type") in ("revolute", "continuous", "prismatic")
        ][:dof]
        model = {
            "name": f"{stem} (URDF)",
            "source": f"{name} of example-robot-data "
            f"{importlib.metadata.version('example-robot-data')}, copied "
            f"without its visual and collision elements",
            "urdf": {"path": f"urdf/{stem}.urdf", "base": base, "tip": tip},
        }
        peers = {"pin": pin_urdf_peer(copy, base, tip, joints), "rtb": rtb_urdf_peer(copy, base, tip)}
        original = pin_urdf_peer(example_robot_data_urdf(name, folder), base, tip, joints)
        cases = standard_cases(5000 + dof, ["revolute"] * dof, [], small_angle_is_singular=small_angle_singular)
        for spec in cases:
            difference = max_abs_difference(original(spec["q"])["T"], peers["pin"](spec["q"])["T"])
            if difference > TOLERANCE:
                raise VectorError(f"{stem}: the kinematic copy moves the tip by {difference:.3e}")
        groups.append(
            group(
                model,
                f"{name}, the chain from {base} to {tip}; the model's path is relative to spec/vectors.",
                peers,
                cases,
                flags=["urdf"],
            )
        )
    return (
        "URDF import: the UR5 and Franka Panda URDFs of example-robot-data, taken between "
        "two links. Values are relative to the base link.",
        groups,
    )


# ----------------------------------------------------------------------------------------
# Joints beyond the revolute: PoE prismatic and screw joints, and mimic joints

POE_SPACE_JOINTS = {
    "name": "PoE space form: revolute, prismatic and screw joints",
    "source": "Chosen for these vectors: a revolute joint about z through the origin, a slide along "
    "(0.6, 0, 0.8), a screw joint about y through (0.2, 0, 0.5) with pitch 0.05 m/rad, a "
    "revolute joint about x through (0, 0.1, 0.7) and a slide along y; M, base and tool "
    "are the rigid transforms of the other vector files.",
    "poe": {
        "form": "space",
        "screws": [
            [0.0, 0.0, 1.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.6, 0.0, 0.8],
            [0.0, 1.0, 0.0, -0.5, 0.05, 0.2],
            [1.0, 0.0, 0.0, 0.0, 0.7, -0.1],
            [0.0, 0.0, 0.0, 0.0, 1.0, 0.0],
        ],
        "M": BOOK_M,
    },
    "base": TILTED_BASE,
    "tool": ANGLED_TOOL,
}
POE_BODY_JOINTS = {
    "name": "PoE body form: revolute, prismatic and screw joints",
    "source": "Chosen for these vectors: body-form screws of a revolute joint, a slide along "
    "(0, 0.8, 0.6), a screw joint about (0.6, 0.8, 0) with pitch 0.06 m/rad and a "
    "revolute joint, in the end-effector frame at home.",
    "poe": {
        "form": "body",
        "screws": [
            [0.0, 0.0, 1.0, 0.2, -0.3, 0.0],
            [0.0, 0.0, 0.0, 0.0, 0.8, 0.6],
            [0.6, 0.8, 0.0, 0.1, 0.0, 0.3],
            [0.0, 1.0, 0.0, 0.0, 0.0, 0.4],
        ],
        "M": [[0.6, 0.0, 0.8, 0.3], [0.0, 1.0, 0.0, 0.0], [-0.8, 0.0, 0.6, 1.1], [0.0, 0.0, 0.0, 1.0]],
    },
}
DH_MIMIC = {
    "name": "DH standard with mimic joints",
    "source": "Chosen for these vectors: six standard DH rows, angles in degrees; the elbow follows the "
    "shoulder (multiplier -1.5, offset 20 deg) and the second slide the first (multiplier "
    "0.5, offset 0.05 m), so q has four entries.",
    "angle_unit": "deg",
    "dh": {
        "convention": "standard",
        "joints": [
            {"type": "revolute", "a": 0.0, "alpha": 90.0, "d": 0.4, "theta": 0.0, "name": "turn"},
            {"type": "revolute", "a": 0.5, "alpha": 0.0, "d": 0.0, "theta": 0.0, "name": "shoulder"},
            {
                "type": "revolute",
                "a": 0.4,
                "alpha": 0.0,
                "d": 0.0,
                "theta": 10.0,
                "name": "elbow",
                "mimic": {"joint": "shoulder", "multiplier": -1.5, "offset": 20.0},
            },
            {"type": "prismatic", "a": 0.0, "alpha": -90.0, "d": 0.1, "theta": 0.0, "name": "slide"},
            {"type": "revolute", "a": 0.05, "alpha": 90.0, "d": 0.2, "theta": 0.0, "name": "wrist"},
            {
                "type": "prismatic",
                "a": 0.0,
                "alpha": 0.0,
                "d": 0.0,
                "theta": 30.0,
                "name": "finger",
                "mimic": {"joint": "slide", "multiplier": 0.5, "offset": 0.05},
            },
        ],
    },
    "tool": ANGLED_TOOL,
}
MIMIC_URDF = """<?xml version="1.0"?>
<robot name="mimic_arm">
  <link name="base_link"/>
  <link name="link1"/>
  <link name="link2"/>
  <link name="link3"/>
  <link name="link4"/>
  <link name="tool0"/>
  <joint name="j1" type="revolute">
    <parent link="base_link"/><child link="link1"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0 0.1 0.2" rpy="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
    <mimic joint="j2" multiplier="-1.5" offset="0.2"/>
  </joint>
  <joint name="j4" type="prismatic">
    <parent link="link3"/><child link="link4"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="tool_joint" type="fixed">
    <parent link="link4"/><child link="tool0"/>
    <origin xyz="0 0 0.1" rpy="0 1.5707963267948966 0"/>
  </joint>
</robot>
"""
"""A small arm whose elbow j3 follows its shoulder j2 (q has three entries: j1, j2, j4)."""


DH_MIMIC_BEFORE_PRISMATIC = {
    "name": "DH modified with a follower before a prismatic joint",
    "source": "Written for spec/vectors: chain joint 2 follows joint 1, so the prismatic joint "
    "is chain joint 3 and the second entry of q (spec/CONVENTIONS.md section 6.5).",
    "angle_unit": "deg",
    "dh": {
        "convention": "modified",
        "joints": [
            {
                "type": "revolute",
                "a": 0.0,
                "alpha": 0.0,
                "d": 0.4,
                "theta": 0.0,
                "name": "turn",
                "limits": [-170.0, 170.0],
            },
            {
                "type": "revolute",
                "a": 0.3,
                "alpha": -90.0,
                "d": 0.0,
                "theta": 15.0,
                "name": "coupled",
                "mimic": {"joint": "turn", "multiplier": 0.5, "offset": 10.0},
            },
            {
                "type": "prismatic",
                "a": 0.2,
                "alpha": 90.0,
                "d": 0.1,
                "theta": 30.0,
                "name": "slide",
                "limits": [0.0, 0.8],
            },
            {"type": "revolute", "a": 0.1, "alpha": -90.0, "d": 0.05, "theta": 0.0, "name": "wrist"},
        ],
    },
    "tool": [[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.12], [0.0, 0.0, 0.0, 1.0]],
}
"""q = (turn, slide, wrist): the chain's joint types are (revolute, revolute, prismatic,
revolute) and q's are (revolute, prismatic, revolute), so code that indexes q by chain joint
takes the slide for a revolute joint."""

# stem: (file, folder in example-robot-data, base link, tip link): chains whose followers'
# leader is off the chain (spec/CONVENTIONS.md section 6.5).
OFF_CHAIN_ROBOTS = {
    "panda": ("panda.urdf", "panda_description", "panda_link0", "panda_rightfinger"),
    "tiago_pro": ("tiago_pro.urdf", "tiago_pro_description", "base_footprint", "gripper_left_fingertip_left_link"),
}


def urdf_chain_variables(path, base, tip):
    """The chain joints from base to tip of a URDF, and its joint variables: the chain's
    independent joints and its off-chain leaders, in chain order, an off-chain leader at the
    place of its first follower; with (E, c), q_chain = E q + c, and the variables' types."""
    joints = ET.parse(path).getroot().findall("joint")
    by_child = {j.find("child").get("link"): j for j in joints}
    by_name = {j.get("name"): j for j in joints}
    chain, link = [], tip
    while link != base:
        joint = by_child[link]
        if joint.get("type") != "fixed":
            chain.append(joint)
        link = joint.find("parent").get("link")
    chain.reverse()
    variables = []
    for joint in chain:
        mimic = joint.find("mimic")
        leader = joint.get("name") if mimic is None else mimic.get("joint")
        if leader not in variables:
            variables.append(leader)
    E, c = np.zeros((len(chain), len(variables))), np.zeros(len(chain))
    for i, joint in enumerate(chain):
        mimic = joint.find("mimic")
        if mimic is None:
            E[i, variables.index(joint.get("name"))] = 1.0
        else:
            E[i, variables.index(mimic.get("joint"))] = float(mimic.get("multiplier", "1"))
            c[i] = float(mimic.get("offset", "0"))
    types = ["prismatic" if by_name[name].get("type") == "prismatic" else "revolute" for name in variables]
    return chain, variables, E, c, types


def off_chain_groups():
    """The Panda's right finger and a fingertip of Tiago Pro's left gripper: chains whose followers
    lead from a joint on another branch, evaluated by Pinocchio's mimic joints and by
    roboticstoolbox on the chain with every joint independent, by the chain rule."""
    groups = []
    for seed, (stem, (name, folder, base, tip)) in enumerate(OFF_CHAIN_ROBOTS.items(), start=36):
        copy = VECTORS / "urdf" / f"{stem}.urdf"
        kinematic_copy(example_robot_data_urdf(name, folder), copy)
        joints, variables, E, c, types = urdf_chain_variables(copy, base, tip)
        chain = [joint.get("name") for joint in joints]
        off_chain = [v for v in variables if v not in chain]
        model = {
            "name": f"{stem} (URDF), {base} to {tip}",
            "source": f"{name} of example-robot-data "
            f"{importlib.metadata.version('example-robot-data')}, copied "
            f"without its visual and collision elements",
            "urdf": {"path": f"urdf/{stem}.urdf", "base": base, "tip": tip},
        }
        peers = {
            "pin": pin_urdf_peer(copy, base, tip, variables, mimic=True),
            "rtb": chain_rule_peer(
                rtb_urdf_chain_peer(copy, base, tip, [joint.find("child").get("link") for joint in joints]), E, c
            ),
        }
        followers = [chain[i] for i in range(len(chain)) if chain[i] not in variables]
        home = np.zeros(len(variables))
        home_rank = np.linalg.svd(peers["pin"](home)["J_hybrid"], compute_uv=False)[-1]
        cases = random_cases(seed, types, 6) + [
            case(
                home, "home configuration q = 0", ["zero"] + (["singular"] if home_rank <= SINGULAR_VALUE_ZERO else [])
            )
        ]
        groups.append(
            group(
                model,
                f"{name}, the chain from {base} to {tip}: "
                f"{', '.join(followers)} {'follows' if len(followers) == 1 else 'follow'} "
                f"{', '.join(off_chain)}, "
                f"which is off the chain; q = ({', '.join(variables)}).",
                peers,
                cases,
                flags=["mimic", "off_chain", "urdf"],
            )
        )
    return groups


def joint_cases(seed, types, small_angle=True):
    """Random q, q = 0 and (unless modern_robotics is the second peer, which declines it)
    every joint at 1e-7, for robots that are not singular there."""
    return (
        random_cases(seed, types, 6)
        + [
            case(np.zeros(len(types)), "home configuration q = 0", ["zero"]),
        ]
        + ([case(np.full(len(types), 1e-7), "every joint at 1e-7", ["small_angle"])] if small_angle else [])
    )


def joints_file():
    """PoE robots with prismatic and screw joints, and robots with mimic joints."""
    dh_E, dh_c = mimic_map(DH_MIMIC)
    dh_types = [t for t, row in zip(joint_types(DH_MIMIC), DH_MIMIC["dh"]["joints"]) if "mimic" not in row]
    urdf_path = VECTORS / "urdf" / "mimic_arm.urdf"
    urdf_path.parent.mkdir(parents=True, exist_ok=True)
    urdf_path.write_text(MIMIC_URDF, encoding="utf-8")
    urdf_E = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.5, 0.0], [0.0, 0.0, 1.0]])
    urdf_c = np.array([0.0, 0.0, 0.2, 0.0])
    urdf_model = {
        "name": "mimic arm (URDF)",
        "source": "Written by spec/generate_vectors.py (MIMIC_URDF).",
        "urdf": {"path": "urdf/mimic_arm.urdf", "base": "base_link", "tip": "tool0"},
    }
    urdf_peers = {
        "pin": pin_urdf_peer(urdf_path, "base_link", "tool0", ["j1", "j2", "j4"], mimic=True),
        "rtb": chain_rule_peer(rtb_urdf_peer(urdf_path, "base_link", "tool0"), urdf_E, urdf_c),
    }
    urdf_types = ["revolute", "revolute", "prismatic"]
    return (
        "Joints beyond the revolute: PoE robots with prismatic and screw joints, in space form "
        "with a base and a tool and in body form (evaluated by Pinocchio and modern_robotics), and "
        "robots with mimic joints, DH and URDF (Pinocchio's own mimic joints, and roboticstoolbox "
        "on the chain with every joint independent, by the chain rule J = J_chain E of "
        "spec/CONVENTIONS.md section 6.5).",
        [
            poe_group(
                POE_SPACE_JOINTS,
                "Space-form PoE with a base and a tool.",
                joint_cases(31, joint_types(POE_SPACE_JOINTS), small_angle=False),
                flags=["pitch", "prismatic", "base_tool"],
            ),
            poe_group(
                POE_BODY_JOINTS,
                "Body-form PoE.",
                joint_cases(32, joint_types(POE_BODY_JOINTS), small_angle=False),
                flags=["pitch", "prismatic"],
            ),
            group(
                DH_MIMIC,
                "Standard DH with two followers; q = (turn, shoulder, slide, wrist).",
                {"pin": pin_peer(DH_MIMIC), "rtb": chain_rule_peer(rtb_peer(DH_MIMIC), dh_E, dh_c)},
                joint_cases(33, dh_types),
                flags=["mimic", "prismatic", "base_tool"],
            ),
            group(
                urdf_model,
                "A URDF whose joint j3 follows j2; q = (j1, j2, j4).",
                urdf_peers,
                joint_cases(34, urdf_types),
                flags=["mimic", "prismatic", "urdf"],
            ),
            group(
                DH_MIMIC_BEFORE_PRISMATIC,
                "Modified DH whose follower comes before its prismatic joint; q = (turn, slide, wrist).",
                {
                    "pin": pin_peer(DH_MIMIC_BEFORE_PRISMATIC),
                    "rtb": chain_rule_peer(rtb_peer(DH_MIMIC_BEFORE_PRISMATIC), *mimic_map(DH_MIMIC_BEFORE_PRISMATIC)),
                },
                joint_cases(35, ["revolute", "prismatic", "revolute"]),
                flags=["mimic", "prismatic", "base_tool"],
            ),
        ]
        + off_chain_groups(),
    )


VECTOR_FILES = {
    "planar2r": planar2r_file,
    "modern_robotics": modern_robotics_file,
    "puma560": puma560_file,
    "panda": panda_file,
    "stanford": stanford_file,
    "urdf": urdf_file,
    "joints": joints_file,
}


def peer_versions(names):
    """The installed versions of the named peers."""
    return {name: importlib.metadata.version(PEER_PACKAGES[name]) for name in names}


def conventions(peer_names):
    """The conventions block of a vector file."""
    return {
        "document": "spec/CONVENTIONS.md",
        "order": "wv: rows (omega_x, omega_y, omega_z, v_x, v_y, v_z)",
        "matrices": "nested lists of rows (row-major)",
        "q": "radians for revolute and screw joints, metres for prismatic joints",
        "T": "T_w_e(q) = base * T_chain(q) * tool",
        "J_space": "[V_s] = Tdot T^-1: omega and the velocity of the body point at the world origin, world coordinates",
        "J_body": "[V_b] = T^-1 Tdot: omega and the velocity of the end-effector origin, end-effector coordinates",
        "J_hybrid": "omega and pdot (velocity of the end-effector origin), world coordinates",
        "peers": {name: PEER_MAPPING[name] for name in peer_names},
    }


def build_file(stem, description, group_specs):
    """The JSON object of one vector file; case ids run stem-1, stem-2, ... over groups."""
    groups, count = [], 0
    for group_spec in group_specs:
        cases = []
        for spec in group_spec["cases"]:
            count += 1
            cases.append(build_case(f"{stem}-{count}", spec, group_spec))
        groups.append({"model": group_spec["model"], "comment": group_spec["comment"], "cases": cases})
    all_cases = [entry for g in groups for entry in g["cases"]]
    flags = {flag for entry in all_cases for flag in entry["flags"]}
    peers = sorted({name for entry in all_cases for names in entry["agreed_by"].values() for name in names})
    return {
        "schema": "diffkin-vectors/1",
        "generator": "spec/generate_vectors.py",
        "peers": peer_versions(peers),
        "description": description,
        "conventions": conventions(peers),
        "tolerance": {"abs": TOLERANCE},
        "notes": {flag: note for flag, note in FLAG_NOTES.items() if flag in flags},
        "number_of_cases": count,
        "groups": groups,
    }


# ----------------------------------------------------------------------------------------
# Output


def is_flat(value):
    """True for a JSON value written on one line: a scalar, or a list or object of
    scalars."""
    if not isinstance(value, (list, dict)):
        return True
    items = value.values() if isinstance(value, dict) else value
    return all(not isinstance(item, (list, dict)) for item in items)


def to_json(value, indent=0):
    """Pretty JSON with 2-space indentation that keeps flat lists and objects (matrix
    rows, DH joints) on one line; floats are written by repr, which round-trips."""
    pad, inner = "  " * indent, "  " * (indent + 1)
    if is_flat(value):
        return json.dumps(value, ensure_ascii=False, allow_nan=False)
    if isinstance(value, dict):
        items = [f"{inner}{json.dumps(key)}: {to_json(item, indent + 1)}" for key, item in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    items = [inner + to_json(item, indent + 1) for item in value]
    return "[\n" + ",\n".join(items) + "\n" + pad + "]"


def main():
    """Check the model files, then build, check and write every vector file."""
    try:
        check_model_files()
        files = {stem: build_file(stem, *make()) for stem, make in VECTOR_FILES.items()}
    except VectorError as error:
        sys.exit(f"generate_vectors.py: check failed, nothing written: {error}")
    VECTORS.mkdir(parents=True, exist_ok=True)
    for stem, content in files.items():
        path = VECTORS / f"{stem}.json"
        path.write_text(to_json(content) + "\n", encoding="utf-8")
        print(f"{path.relative_to(ROOT)}: {content['number_of_cases']} cases")


if __name__ == "__main__":
    main()
