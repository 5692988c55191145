"""Generate the frame vectors spec/vectors/frames/*.json from peer libraries.

Run from the repository root, in the peers' virtual environment:

    .venv-peers/bin/python spec/generate_frame_vectors.py

Each vector holds, for every frame of its group (a link frame, a named frame of a URDF, or a
point or transform on a link; spec/CONVENTIONS.md section 6.7), the pose T and the three
Jacobians J_space, J_body, J_hybrid (order wv) at a set of joint values q. Every stored
number comes from the peers, never from diffkin: Pinocchio ("pin": getFrameJacobian of a
frame added on the link's joint) and roboticstoolbox ("rtb": fkine, jacob0 and jacobe from
the base to the link, with the point or transform as rtb's tool). The stored numbers are
Pinocchio's, rounded to DECIMALS places. The script aborts without writing anything unless
rtb agrees with every stored number to TOLERANCE, the frame that is a group's end effector
agrees with the end-effector peer of spec/generate_vectors.py, and the Jacobian columns of
the joints after a frame's link are zero. It prints the largest differences it saw.

The models are those of spec/vectors/puma560.json, stanford.json, panda.json, urdf.json and
joints.json (the URDF files of spec/vectors/urdf/, which spec/generate_vectors.py writes).
"""

import importlib.metadata
import json
import sys
import xml.etree.ElementTree as ET

import generate_vectors as gv
import numpy as np
import pinocchio as pin
import roboticstoolbox as rtb
from spatialmath import SE3

FRAMES = gv.VECTORS / "frames"
TOLERANCE = gv.TOLERANCE
QUANTITIES = gv.QUANTITIES
MOVING = ("revolute", "continuous", "prismatic")
RANDOM_CASES = 6
DECIMALS = 12
"""The stored numbers are Pinocchio's rounded to 12 decimal places (by at most 5e-13, far
inside TOLERANCE), which keeps rounding noise such as 6e-17 out of the files."""

PEER_MAPPING = {
    "pin": "Pinocchio: every frame added with addFrame on the joint that moves its link, at the "
    "link frame's placement times the frame's point or X; computeJointJacobians, then "
    "getFrameJacobian WORLD -> J_space, LOCAL -> J_body, LOCAL_WORLD_ALIGNED -> J_hybrid, each "
    "reordered vw -> wv; T = oMf. URDF robots are taken relative to their base link: "
    "T = T_w_base^-1 oMf, J_space = Ad_{T_w_base^-1} J_WORLD, J_hybrid = diag(R_base^T, R_base^T) "
    "J_LOCAL_WORLD_ALIGNED; the columns are those of the chain's independent joints",
    "rtb": "roboticstoolbox: URDF robots: Robot.URDF, fkine, jacob0 and jacobe with start = the "
    "base link, end = the frame's link and tool = its point or X (a mimic robot: the chain "
    "with every joint independent, then J = J_chain E, spec/CONVENTIONS.md section 6.5), and "
    "for a link above the base link, which rtb does not reach from it, the closed form: T the "
    "fixed origins of the file from the base link up (inverted) and down, times the point or "
    "X, and J = 0; DH "
    "robots: a DHRobot of the model's first k rows with the model's base and tool = X "
    "(k = 0: T = base X and J = 0). J_hybrid = jacob0, J_body = jacobe, J_space = J_hybrid "
    "shifted to the world origin, [[I, 0], [[p], I]] J_hybrid, each reordered vw -> wv; the "
    "columns of joints after link k are 0",
}

FLAG_NOTES = {key: gv.FLAG_NOTES[key] for key in ("random", "zero", "modified_dh", "prismatic", "base_tool", "mimic")}
FLAG_NOTES["urdf"] = (
    "a URDF model, imported between two links; its path is relative to the "
    "vector file, and its world frame is the base link"
)

# Points and transforms on links, chosen for these vectors. X_ON_LINK's rotation has exact
# decimal entries and is not symmetric, so a transposed rotation cannot pass unnoticed.
X_ON_LINK = [
    [0.0, -0.6, 0.8, 0.05],
    [0.6, -0.64, -0.48, -0.04],
    [0.8, 0.48, 0.36, 0.09],
    [0.0, 0.0, 0.0, 1.0],
]
POINT_A = [0.05, -0.02, 0.1]
POINT_B = [-0.03, 0.04, 0.06]


VectorError = gv.VectorError


# ----------------------------------------------------------------------------------------
# Frames on links


def frame_offset(spec):
    """The transform a frame spec adds after its link or named frame: [[I, p], [0, 1]] for a
    point p, X, or the identity."""
    if "point" in spec:
        offset = np.eye(4)
        offset[:3, 3] = spec["point"]
        return offset
    return np.array(spec.get("X", np.eye(4)), dtype=float)


def urdf_structure(path, base, tip):
    """The link names of a URDF between base and tip (spec/CONVENTIONS.md section 6.7: the
    base link and the child link of every moving joint from base to tip), the names of those
    joints, and its named frames {name: index of the link it is on}, in the file's order:
    every other link that hangs from a chain link through fixed joints only, and every link
    that the base link hangs from through fixed joints only, with what hangs from those.
    Read with ElementTree, independently of both peers."""
    root = ET.parse(path).getroot()
    joints = {joint.find("child").get("link"): joint for joint in root.findall("joint")}
    chain, link = [], tip
    while link != base:
        if link not in joints:
            raise VectorError(f"{path.name}: {tip} does not hang from {base}")
        chain.append(joints[link])
        link = joints[link].find("parent").get("link")
    moving = [joint for joint in reversed(chain) if joint.get("type") in MOVING]
    link_names = [base] + [joint.find("child").get("link") for joint in moving]
    hanging, queue = {}, [(name, k) for k, name in enumerate(link_names)]
    while queue:
        parent, k = queue.pop(0)
        for joint in root.findall("joint"):
            child = joint.find("child").get("link")
            if (
                joint.find("parent").get("link") == parent
                and joint.get("type") == "fixed"
                and child not in link_names
                and child not in hanging
            ):
                hanging[child] = k
                queue.append((child, k))
    for name in above_base(path, base):
        hanging[name] = 0
    order = [link.get("name") for link in root.findall("link")]
    named = {name: hanging[name] for name in sorted(hanging, key=order.index)}
    return link_names, [joint.get("name") for joint in moving], named


def above_base(path, base):
    """{name: T_base_link} of every link rigidly attached to the base link from above: the
    links it hangs from through fixed joints, and the links that hang from those through
    fixed joints (the closed form: products of the fixed origins, inverted on the way up)."""
    root = ET.parse(path).getroot()
    joints = root.findall("joint")
    parent_joint = {joint.find("child").get("link"): joint for joint in joints}
    out, below, T_base_below = {}, base, np.eye(4)
    while below in parent_joint and parent_joint[below].get("type") == "fixed":
        joint = parent_joint[below]
        T_base_parent = T_base_below @ np.linalg.inv(origin(joint))
        parent = joint.find("parent").get("link")
        out[parent] = T_base_parent
        queue = [(parent, T_base_parent)]
        while queue:
            link, T_base_link = queue.pop(0)
            for child_joint in joints:
                child = child_joint.find("child").get("link")
                if (
                    child_joint.find("parent").get("link") == link
                    and child_joint.get("type") == "fixed"
                    and child != below
                    and child not in out
                ):
                    out[child] = T_base_link @ origin(child_joint)
                    queue.append((child, out[child]))
        below, T_base_below = parent, T_base_parent
    return out


def origin(joint):
    """A URDF joint's <origin xyz rpy> as T = Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll)."""
    element = joint.find("origin")
    xyz = [float(x) for x in (element.get("xyz", "0 0 0") if element is not None else "0 0 0").split()]
    roll, pitch, yaw = [float(x) for x in (element.get("rpy", "0 0 0") if element is not None else "0 0 0").split()]
    T = np.eye(4)
    T[:3, :3] = SE3.Rz(yaw).R @ SE3.Ry(pitch).R @ SE3.Rx(roll).R
    T[:3, 3] = xyz
    return T


def frame_link(spec, link_names):
    """The name of the link or named frame a frame spec hangs from (an index names a link)."""
    link = spec["link"]
    return link_names[link] if isinstance(link, int) else link


def link_indices(link_names, named=None):
    """{name: k} for every link and named frame: the index of the link each one is on."""
    return {**{name: k for k, name in enumerate(link_names)}, **(named or {})}


# ----------------------------------------------------------------------------------------
# Pinocchio


def pin_frames_peer(robot, placements, joint_names, base_frame=None):
    """Pinocchio's T and Jacobians (order wv) of frames given as (parent joint, placement),
    as a function of q (the values of joint_names, every other joint at its neutral value);
    relative to frame base_frame of the model when given."""
    ids = [
        robot.addFrame(pin.Frame(f"frame{k}", joint, placement, pin.FrameType.OP_FRAME))
        for k, (joint, placement) in enumerate(placements)
    ]
    data = robot.createData()
    joints = [robot.joints[robot.getJointId(name)] for name in joint_names]
    q_index, columns = [joint.idx_q for joint in joints], [joint.idx_v for joint in joints]
    base_id = robot.getFrameId(base_frame) if base_frame else None

    def evaluate(q):
        q_full = pin.neutral(robot)
        q_full[q_index] = q
        pin.computeJointJacobians(robot, data, q_full)
        pin.updateFramePlacements(robot, data)
        T_w_base = data.oMf[base_id] if base_id is not None else pin.SE3.Identity()
        Ad_base_w = T_w_base.inverse().action
        rotate = np.kron(np.eye(2), T_w_base.rotation.T)
        frames = []
        for frame in ids:

            def jacobian(reference):
                return pin.getFrameJacobian(robot, data, frame, reference)[:, columns]

            frames.append(
                {
                    "T": (T_w_base.inverse() * data.oMf[frame]).homogeneous.copy(),
                    "J_space": gv.vw_to_wv(Ad_base_w @ jacobian(pin.WORLD)),
                    "J_body": gv.vw_to_wv(jacobian(pin.LOCAL)),
                    "J_hybrid": gv.vw_to_wv(rotate @ jacobian(pin.LOCAL_WORLD_ALIGNED)),
                }
            )
        return frames

    return evaluate


def pin_dh_frames_peer(model, specs):
    """Pinocchio's values for frames on the links of a DH model: link frame i is the DH frame
    base A_1 ... A_i, on joint i of gv.pin_model_dh at C_i (standard) or at the joint frame
    (modified); link 0 is the base, on the universe."""
    robot = gv.pin_model_dh(model)
    rows = gv.dh_joints(model)
    convention = model["dh"]["convention"]
    link_names = ["base"] + [f"link{i}" for i in range(1, len(rows) + 1)]
    placements = []
    for spec in specs:
        k = link_names.index(frame_link(spec, link_names))
        if k == 0:
            link = pin.SE3(gv.transform(model, "base"))
        elif convention == "standard":
            link = gv.pin_dh_link(rows[k - 1], convention)
        else:
            link = pin.SE3.Identity()
        placements.append((k, link * pin.SE3(frame_offset(spec))))
    return pin_frames_peer(robot, placements, [f"joint{i}" for i in range(1, len(rows) + 1)])


def pin_urdf_frames_peer(path, base, specs, link_names, joint_names, mimic=False):
    """Pinocchio's values for frames on the links and named frames of a URDF, relative to the
    base link; each spec's link is a frame of Pinocchio's model of the file."""
    robot = pin.buildModelFromUrdf(str(path), mimic=mimic)
    placements = []
    for spec in specs:
        link = robot.frames[robot.getFrameId(frame_link(spec, link_names), pin.FrameType.BODY)]
        placements.append((link.parentJoint, link.placement * pin.SE3(frame_offset(spec))))
    return pin_frames_peer(robot, placements, joint_names, base_frame=base)


# ----------------------------------------------------------------------------------------
# roboticstoolbox


def pad_columns(J, count):
    """J with zero columns appended up to count columns (the joints after the frame's link)."""
    return np.hstack([J, np.zeros((6, count - J.shape[1]))])


def rtb_values(T, hybrid, body, count):
    """T and the three Jacobians (order wv) from rtb's T, jacob0 and jacobe (order vw)."""
    hybrid = pad_columns(gv.vw_to_wv(hybrid), count)
    return {
        "T": T,
        "J_space": gv.shift_reference_point(hybrid, -T[:3, 3]),
        "J_body": pad_columns(gv.vw_to_wv(body), count),
        "J_hybrid": hybrid,
    }


def rtb_dh_frames_peer(model, specs):
    """roboticstoolbox's values for frames on the links of a DH model: for link k, a DHRobot
    of the model's first k rows (gv.rtb_robot) with the frame's transform as its tool."""
    n = len(model["dh"]["joints"])
    link_names = ["base"] + [f"link{i}" for i in range(1, n + 1)]
    robots = []
    for spec in specs:
        k = link_names.index(frame_link(spec, link_names))
        prefix = dict(model, dh=dict(model["dh"], joints=model["dh"]["joints"][:k]), tool=frame_offset(spec).tolist())
        robots.append((k, gv.rtb_robot(prefix) if k > 0 else prefix))

    def evaluate(q):
        q = np.asarray(q, dtype=float)
        frames = []
        for k, robot in robots:
            if k == 0:
                T = gv.transform(robot, "base") @ gv.transform(robot, "tool")
                frames.append(rtb_values(T, np.zeros((6, 0)), np.zeros((6, 0)), n))
            else:
                frames.append(rtb_values(robot.fkine(q[:k]).A, robot.jacob0(q[:k]), robot.jacobe(q[:k]), n))
        return frames

    return evaluate


def rtb_urdf_frames_peer(path, base, specs, link_names, chain_size):
    """roboticstoolbox's values for frames of a URDF, relative to the base link, the chain's
    joints being the first chain_size joints of rtb's model of the file."""
    robot = rtb.Robot.URDF(str(path))
    ends = [(frame_link(spec, link_names), SE3(frame_offset(spec), check=True)) for spec in specs]
    above = above_base(path, base)  # rtb walks down from start only: these are in closed form

    def evaluate(q):
        q_full = np.zeros(robot.n)
        q_full[: len(q)] = q
        frames = []
        for end, tool in ends:
            if end in above:
                frames.append(rtb_values(above[end] @ tool.A, np.zeros((6, 0)), np.zeros((6, 0)), chain_size))
                continue
            options = {"end": end, "start": base, "tool": tool}
            frames.append(
                rtb_values(
                    robot.fkine(q_full, **options).A,
                    robot.jacob0(q_full, **options),
                    robot.jacobe(q_full, **options),
                    chain_size,
                )
            )
        return frames

    return evaluate


def chain_rule_frames_peer(full, E, c):
    """A frames peer of a robot with mimic joints from one of its chain with every joint
    independent: q_chain = E q + c, T the same, J = J_chain E."""

    def evaluate(q):
        return [
            {key: value if key == "T" else value @ E for key, value in frame.items()}
            for frame in full(E @ np.asarray(q, dtype=float) + c)
        ]

    return evaluate


# ----------------------------------------------------------------------------------------
# Checks


def rounded(matrix):
    """A matrix rounded to DECIMALS decimal places, with -0.0 written as 0.0."""
    return np.round(matrix, DECIMALS) + 0.0


def evaluate_case(case_id, peers, q):
    """Run both peers on q; return Pinocchio's frames rounded to DECIMALS places and who
    agreed, after checking that rtb agrees with the numbers to be stored. Records the largest
    differences seen in LARGEST."""
    reference, other = peers["pin"](q), peers["rtb"](q)
    stored = [{quantity: rounded(frame[quantity]) for quantity in QUANTITIES} for frame in reference]
    for index, (a, b, c) in enumerate(zip(reference, other, stored, strict=True)):
        for quantity in QUANTITIES:
            LARGEST["pin_rtb"] = max(LARGEST["pin_rtb"], gv.max_abs_difference(a[quantity], b[quantity]))
            difference = gv.max_abs_difference(c[quantity], b[quantity])
            LARGEST["stored_rtb"] = max(LARGEST["stored_rtb"], difference)
            if not difference <= TOLERANCE:
                raise VectorError(
                    f"{case_id}: frame {index}: {quantity}: pin (as stored) and rtb "
                    f"differ by {difference:.3e} (tolerance {TOLERANCE})"
                )
    return stored, {quantity: ["pin", "rtb"] for quantity in QUANTITIES}


LARGEST = {"pin_rtb": 0.0, "stored_rtb": 0.0}
"""The largest entrywise differences between Pinocchio and rtb, and between the stored
(rounded) numbers and rtb, over every frame of every case."""


def check_end_effector(case_id, frames, index, end_effector, q):
    """Assert that frame index, the end effector, agrees with the end-effector peer of
    spec/generate_vectors.py."""
    expected = end_effector(q)
    for quantity in QUANTITIES:
        difference = gv.max_abs_difference(frames[index][quantity], expected[quantity])
        if not difference <= TOLERANCE:
            raise VectorError(
                f"{case_id}: frame {index} (the end effector): {quantity} differs "
                f"from spec/generate_vectors.py's peer by {difference:.3e}"
            )


def check_zero_columns(case_id, frames, group_spec):
    """Assert that the Jacobians of a frame on link k have zero columns for the independent
    joints whose chain joints all come after k (spec/CONVENTIONS.md section 6.7)."""
    indices = group_spec["links"]
    for index, (frame, spec) in enumerate(zip(frames, group_spec["frames"])):
        link = spec["link"]
        k = link if isinstance(link, int) else indices[link]
        for column, chain_joints in enumerate(group_spec["chain_columns"]):
            if min(chain_joints) > k:
                for quantity in QUANTITIES[1:]:
                    if np.any(frame[quantity][:, column]):
                        raise VectorError(
                            f"{case_id}: frame {index} on link {k}: {quantity} column {column} is not zero"
                        )


# ----------------------------------------------------------------------------------------
# Groups


def cases(seed, types):
    """RANDOM_CASES seeded random q and q = 0."""
    return gv.random_cases(seed, types, RANDOM_CASES) + [
        gv.case(np.zeros(len(types)), "home configuration q = 0", ["zero"])
    ]


def group(model, comment, frames, peers, case_specs, flags, end_effector, links, chain_columns):
    """A group specification: a model, its frames, the two peers, its cases and flags, the
    index of the frame that is the end effector with the end-effector peer of
    spec/generate_vectors.py to check it against, {name: k} for its links and named frames
    and, per independent joint, the chain joints (1-based) that it moves."""
    return {
        "model": model,
        "comment": comment,
        "frames": frames,
        "peers": peers,
        "cases": case_specs,
        "flags": list(flags),
        "end_effector": end_effector,
        "links": links,
        "chain_columns": chain_columns,
    }


def dh_links(n, names=()):
    """Every link of an n-joint DH model, 0 (the base) to n, by index (those in names by
    name)."""
    return [{"link": f"link{k}" if f"link{k}" in names else k} for k in range(n + 1)]


def dh_group(model, comment, seed, frames, end_effector, flags=()):
    """A group of a DH model, evaluated by Pinocchio and roboticstoolbox; frames[end_effector]
    is its end effector."""
    n = len(model["dh"]["joints"])
    peers = {"pin": pin_dh_frames_peer(model, frames), "rtb": rtb_dh_frames_peer(model, frames)}
    return group(
        model,
        comment,
        frames,
        peers,
        cases(seed, gv.joint_types(model)),
        flags,
        (end_effector, gv.pin_peer(model)),
        link_indices(["base"] + [f"link{i}" for i in range(1, n + 1)]),
        [[i] for i in range(1, n + 1)],
    )


def dh_file():
    """The DH models of spec/vectors/puma560.json, stanford.json and panda.json."""
    puma = gv.load_model("puma560")
    mounted = dict(
        puma,
        name="PUMA 560, tilted base and angled tool",
        source=puma["source"] + " Base and tool chosen for these vectors.",
        base=gv.TILTED_BASE,
        tool=gv.ANGLED_TOOL,
    )
    panda = gv.load_model("panda")
    return (
        "Frames on the links of the DH robots of spec/vectors/puma560.json, stanford.json and "
        "panda.json: every link frame (the DH frames, frames(q)[k], link 0 being the base), "
        "points and a transform on links and, for a model with a tool, the tool on the last "
        "link (its end effector). Links are given by index, and link 3 of the PUMA 560 by "
        "its name, link3.",
        [
            dh_group(
                puma,
                "models/puma560.json (standard DH): links 0 to 6, link 3 by name; frame 6 is the end effector.",
                560,
                dh_links(6, names=("link3",)),
                6,
            ),
            dh_group(
                mounted,
                "models/puma560.json on the tilted base and with the angled tool "
                "of spec/vectors/puma560.json: link 0 (the base transform), link 3, a "
                "point on link 2, X on link 4 and the tool on link 6 (frame 4, the end "
                "effector).",
                561,
                [
                    {"link": 0},
                    {"link": 3},
                    {"link": 2, "point": POINT_A},
                    {"link": 4, "X": X_ON_LINK},
                    {"link": 6, "X": gv.ANGLED_TOOL},
                ],
                4,
                flags=["base_tool"],
            ),
            dh_group(
                gv.load_model("stanford"),
                "models/stanford.json (standard DH, joint 3 "
                "prismatic): links 0 to 6 and a point on link 3, the link the prismatic "
                "joint moves; frame 6 is the end effector.",
                1969,
                dh_links(6) + [{"link": 3, "point": POINT_B}],
                6,
                flags=["prismatic"],
            ),
            dh_group(
                panda,
                "models/panda.json (modified DH): links 0 to 7 and the flange, the "
                "model's tool on link 7 (frame 8, the end effector).",
                7,
                dh_links(7) + [{"link": 7, "X": panda["tool"]}],
                8,
                flags=["modified_dh"],
            ),
        ],
    )


URDF_GROUPS = {
    # stem of spec/vectors/urdf/: (the two links with a point, the link index of X, whether
    # the base link is given by index (0) or by name, seed)
    "panda": (("panda_link4", "panda_hand"), 5, True, 5107),
    "ur5": (("upper_arm_link", "tool0"), 4, False, 5106),
}


def urdf_model(stem):
    """The model object of spec/vectors/urdf.json for stem, its path made relative to
    spec/vectors/frames."""
    vectors = json.loads((gv.VECTORS / "urdf.json").read_text(encoding="utf-8"))
    model = next(g["model"] for g in vectors["groups"] if g["model"]["urdf"]["path"] == f"urdf/{stem}.urdf")
    return dict(model, urdf=dict(model["urdf"], path=f"../urdf/{stem}.urdf"))


def urdf_file():
    """The URDF Panda and UR5 of spec/vectors/urdf.json."""
    groups = []
    for stem, (pointed, x_index, base_by_index, seed) in URDF_GROUPS.items():
        model = urdf_model(stem)
        path = gv.VECTORS / "urdf" / f"{stem}.urdf"
        base, tip = model["urdf"]["base"], model["urdf"]["tip"]
        link_names, joint_names, named = urdf_structure(path, base, tip)
        frames = [{"link": 0 if base_by_index else base}]
        frames += [{"link": name} for name in link_names[1:] + list(named)]
        frames += [
            {"link": pointed[0], "point": POINT_A},
            {"link": pointed[1], "point": POINT_B},
            {"link": x_index, "X": X_ON_LINK},
        ]
        n = len(joint_names)
        peers = {
            "pin": pin_urdf_frames_peer(path, base, frames, link_names, joint_names),
            "rtb": rtb_urdf_frames_peer(path, base, frames, link_names, n),
        }
        end_effector = len(link_names) + list(named).index(tip)
        hanging = ", ".join(f"{name} (on link {k})" for name, k in named.items())
        groups.append(
            group(
                model,
                f"spec/vectors/urdf/{stem}.urdf between {base} and {tip}, as in "
                f"spec/vectors/urdf.json: the links {', '.join(link_names)} (link 0, the base "
                f"link, is the world frame; given {'by index' if base_by_index else 'by name'}), "
                f"the named frames {hanging}, points on {pointed[0]} and {pointed[1]}, and X on "
                f"link {x_index} ({link_names[x_index]}, by index); frame {end_effector} ({tip}) "
                f"is the end effector.",
                frames,
                peers,
                cases(seed, ["revolute"] * n),
                ["urdf"],
                (end_effector, gv.pin_urdf_peer(path, base, tip, joint_names)),
                link_indices(link_names, named),
                [[i] for i in range(1, n + 1)],
            )
        )
    return (
        "Frames of the URDF Panda and UR5 of spec/vectors/urdf.json (example-robot-data): every "
        "link of the chain (by name; the Panda's base link by index, 0) and every named frame, "
        "points on two links and a transform on a link given by index. Values are relative to "
        "the base link.",
        groups,
    )


def mimic_file():
    """The mimic arm of spec/vectors/joints.json: frames before and after its follower."""
    path = gv.VECTORS / "urdf" / "mimic_arm.urdf"
    if path.read_text(encoding="utf-8") != gv.MIMIC_URDF:
        raise VectorError(f"{path}: differs from spec/generate_vectors.py's MIMIC_URDF")
    link_names, joint_names, named = urdf_structure(path, "base_link", "tool0")
    independent = ["j1", "j2", "j4"]
    E = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, -1.5, 0.0], [0.0, 0.0, 1.0]])
    c = np.array([0.0, 0.0, 0.2, 0.0])
    frames = [{"link": name} for name in link_names + list(named)]
    frames += [{"link": "link2", "point": POINT_A}, {"link": 3, "point": POINT_B}, {"link": "link4", "X": X_ON_LINK}]
    model = {
        "name": "mimic arm (URDF)",
        "source": "Written by spec/generate_vectors.py (MIMIC_URDF).",
        "urdf": {"path": "../urdf/mimic_arm.urdf", "base": "base_link", "tip": "tool0"},
    }
    peers = {
        "pin": pin_urdf_frames_peer(path, "base_link", frames, link_names, independent, mimic=True),
        "rtb": chain_rule_frames_peer(
            rtb_urdf_frames_peer(path, "base_link", frames, link_names, len(joint_names)), E, c
        ),
    }
    end_effector = len(link_names) + list(named).index("tool0")
    return (
        "Frames of the mimic arm of spec/vectors/joints.json (spec/vectors/urdf/mimic_arm.urdf), "
        "whose joint j3 (chain joint 3, which moves link3) follows j2 with multiplier -1.5 and "
        "offset 0.2; q = (j1, j2, j4). On base_link, link1 and link2, before the follower, the "
        "column of j2 is j2's alone; on link3, link4 and tool0 it also holds -1.5 times j3's.",
        [
            group(
                model,
                f"The links {', '.join(link_names)}, the named frame tool0 (on link 4; "
                f"frame {end_effector}, the end effector), a point on link2 (before the "
                f"follower), a point on link 3 (by index, after it) and X on link4.",
                frames,
                peers,
                cases(340, ["revolute", "revolute", "prismatic"]),
                ["mimic", "prismatic", "urdf"],
                (end_effector, gv.pin_urdf_peer(path, "base_link", "tool0", independent, mimic=True)),
                link_indices(link_names, named),
                [[1], [2, 3], [4]],
            )
        ],
    )


FRAME_FILES = {"dh": dh_file, "urdf": urdf_file, "mimic": mimic_file}


# ----------------------------------------------------------------------------------------
# The vector files


def conventions():
    """The conventions block of a frame-vector file."""
    return {
        "document": "spec/CONVENTIONS.md",
        "order": "wv: rows (omega_x, omega_y, omega_z, v_x, v_y, v_z)",
        "matrices": "nested lists of rows (row-major)",
        "q": "radians for revolute joints, metres for prismatic joints",
        "frames": "a group's frames, as a conformance request names them (section 11): link "
        "a link name, a named frame or an index into link_names, with an optional "
        "point [3] or X (4x4) after it; each case holds one entry per frame, in order",
        "T": "T_w_f(q) = frames(q)[k] * T_link_frame (section 6.7)",
        "J_space": "[V_s] = Tdot_w_f T_w_f^-1: omega and the velocity of the body point at the "
        "world origin, world coordinates",
        "J_body": "[V_b] = T_w_f^-1 Tdot_w_f: omega and the velocity of the frame's origin, frame coordinates",
        "J_hybrid": "omega and the velocity of the frame's origin, world coordinates",
        "peers": PEER_MAPPING,
    }


def build_case(case_id, spec, group_spec):
    """The JSON object of one case, after every check has passed."""
    frames, agreed_by = evaluate_case(case_id, group_spec["peers"], spec["q"])
    index, end_effector = group_spec["end_effector"]
    check_end_effector(case_id, frames, index, end_effector, spec["q"])
    check_zero_columns(case_id, frames, group_spec)
    return {
        "id": case_id,
        "comment": spec["comment"],
        "flags": spec["flags"] + group_spec["flags"],
        "q": spec["q"],
        "frames": [{quantity: frame[quantity].tolist() for quantity in QUANTITIES} for frame in frames],
        "agreed_by": agreed_by,
    }


def build_file(stem, description, group_specs):
    """The JSON object of one frame-vector file; case ids run frames-stem-1, -2, ..."""
    groups, count = [], 0
    for group_spec in group_specs:
        entries = []
        for spec in group_spec["cases"]:
            count += 1
            entries.append(build_case(f"frames-{stem}-{count}", spec, group_spec))
        groups.append(
            {
                "model": group_spec["model"],
                "comment": group_spec["comment"],
                "frames": group_spec["frames"],
                "cases": entries,
            }
        )
    flags = {flag for g in groups for entry in g["cases"] for flag in entry["flags"]}
    return {
        "schema": "diffkin-frame-vectors/1",
        "generator": "spec/generate_frame_vectors.py",
        "peers": {
            "pin": importlib.metadata.version("pin"),
            "rtb": importlib.metadata.version("roboticstoolbox-python"),
        },
        "description": description,
        "conventions": conventions(),
        "tolerance": {"abs": TOLERANCE},
        "notes": {flag: note for flag, note in FLAG_NOTES.items() if flag in flags},
        "number_of_cases": count,
        "groups": groups,
    }


def is_matrix(value):
    """True for a non-empty list of flat lists (a matrix, or a frame's point list)."""
    return isinstance(value, list) and bool(value) and all(isinstance(row, list) and gv.is_flat(row) for row in value)


def to_json(value, indent=0):
    """gv.to_json's layout, with each matrix on one line: frame vectors hold many."""
    pad, inner = "  " * indent, "  " * (indent + 1)
    if gv.is_flat(value) or is_matrix(value):
        return json.dumps(value, ensure_ascii=False, allow_nan=False)
    if isinstance(value, dict):
        items = [f"{inner}{json.dumps(key)}: {to_json(item, indent + 1)}" for key, item in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    items = [inner + to_json(item, indent + 1) for item in value]
    return "[\n" + ",\n".join(items) + "\n" + pad + "]"


def main():
    """Build and check every frame-vector file, then write them all."""
    try:
        files = {stem: build_file(stem, *make()) for stem, make in FRAME_FILES.items()}
    except VectorError as error:
        sys.exit(f"generate_frame_vectors.py: check failed, nothing written: {error}")
    FRAMES.mkdir(parents=True, exist_ok=True)
    for stem, content in files.items():
        path = FRAMES / f"{stem}.json"
        path.write_text(to_json(content) + "\n", encoding="utf-8")
        frames = sum(len(g["frames"]) for g in content["groups"])
        print(
            f"{path.relative_to(gv.ROOT)}: {len(content['groups'])} groups, "
            f"{content['number_of_cases']} cases, {frames} frames, "
            f"{path.stat().st_size} bytes"
        )
    print(
        f"largest difference between pin and rtb: {LARGEST['pin_rtb']:.3e}; between the "
        f"stored numbers and rtb: {LARGEST['stored_rtb']:.3e}"
    )


if __name__ == "__main__":
    main()
