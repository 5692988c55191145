"""Generate the analysis vectors spec/vectors/analysis/*.json from peer libraries.

Run from the repository root, in the peers' virtual environment:

    scripts/setup peers
    .venv-peers/bin/python spec/generate_analysis_vectors.py

Every stored number comes from the peers (Pinocchio "pin", roboticstoolbox "rtb") or from
numpy closed forms applied to a peer's Jacobian ("np"), never from diffkin. Each quantity
is computed twice and the script aborts, writing nothing, unless the two agree:

- J-dot: Pinocchio's getFrameJacobianTimeVariation (WORLD, LOCAL, LOCAL_WORLD_ALIGNED) is
  stored; the hybrid one must equal roboticstoolbox's jacob0_dot to 1e-9, and all three
  must equal central differences of Pinocchio's own frame Jacobian along qdot ("fd") to 1e-6.
- Hessian: Pinocchio's computeJointKinematicHessians / getJointKinematicHessian (on a copy
  of the model with a joint fixed at 0 at the end effector, so that the joint frame is the
  end-effector frame) is stored; the hybrid one must equal roboticstoolbox's hessian0 to
  1e-9, and all three central differences of Pinocchio's frame Jacobian to 1e-6. Pinocchio's
  Python binding returns the (6, nv, nv) tensor with its column-major memory labelled
  C-ordered: the script reads it back in Fortran order and checks the result against the
  central differences before using it.
- Manipulability: numpy closed forms on Pinocchio's LOCAL_WORLD_ALIGNED Jacobian (stored)
  must equal roboticstoolbox's manipulability (yoshikawa, invcondition, minsingular, with
  its axes option) to 1e-9; the Yoshikawa gradient must equal roboticstoolbox's jacobm.
- Analytic Jacobians: roboticstoolbox's jacob0_analytical ("rpy/zyx", "exp") is stored for
  rpy, zyx (its rows reversed) and exp, and a numpy closed form on Pinocchio's Jacobian and
  quaternion for quat; each must equal central differences of the peer's own orientation
  coordinates of FK (spatialmath tr2rpy / trlog, Pinocchio's quaternion) to 1e-6.

The model objects in the files keep only the kinematics (no joint names or limits).
"""

import copy
import importlib.metadata
import math
import sys
from pathlib import Path

import numpy as np
import pinocchio as pin
import roboticstoolbox as rtb
from spatialmath.base import tr2rpy, trlog

sys.path.insert(0, str(Path(__file__).resolve().parent))
import generate_vectors as gv  # noqa: E402  (the model-building helpers, one copy)

ROOT = gv.ROOT
OUTPUT = ROOT / "spec" / "vectors" / "analysis"
SCHEMA = "diffkin-analysis-vectors/1"
TOLERANCE = 1e-9
FD_TOLERANCE = 1e-6
FD_STEP = 1e-6
SQRT_DET_TOLERANCE = 1e-7
"""Agreement asked of roboticstoolbox's Yoshikawa measure where the task is singular: it takes
sqrt(|det(J J^T)|), and a determinant of size eps has a square root of size 1e-8, so it keeps
only half the digits there; the stored value is the product of numpy's singular values."""
LINEAR = gv.LINEAR
REPRESENTATION_MARGIN = 1e-9
"""|cos pitch| or pi - |phi| at or below which a representation is singular (an error case)."""
UNSAFE_MARGIN = 1e-4
"""Margins between REPRESENTATION_MARGIN and this are ill-conditioned: the script refuses them."""

UR5 = {
    "name": "UR5",
    "source": "Universal Robots UR5 (CB series), standard DH: d1 = 0.089159, a2 = -0.425, a3 = -0.39225, "
    "d4 = 0.10915, d5 = 0.09465, d6 = 0.0823 m, alpha = (pi/2, 0, 0, pi/2, -pi/2, 0). "
    "roboticstoolbox's rtb.models.DH.UR5() uses d1 = 0.089459; spec/generate_analysis_vectors.py "
    "checks this model against it with d1 replaced.",
    "angle_unit": "rad",
    "dh": {
        "convention": "standard",
        "joints": [
            {"type": "revolute", "a": 0.0, "alpha": math.pi / 2, "d": 0.089159, "theta": 0.0},
            {"type": "revolute", "a": -0.425, "alpha": 0.0, "d": 0.0, "theta": 0.0},
            {"type": "revolute", "a": -0.39225, "alpha": 0.0, "d": 0.0, "theta": 0.0},
            {"type": "revolute", "a": 0.0, "alpha": math.pi / 2, "d": 0.10915, "theta": 0.0},
            {"type": "revolute", "a": 0.0, "alpha": -math.pi / 2, "d": 0.09465, "theta": 0.0},
            {"type": "revolute", "a": 0.0, "alpha": 0.0, "d": 0.0823, "theta": 0.0},
        ],
    },
}
UR5_A2, UR5_A3, UR5_D5 = -0.425, -0.39225, 0.09465

UPRIGHT_BASE = [[1.0, 0.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0]]
"""Rx(pi/2): stands the planar 2R up in the world x-z plane, so that its pitch is q1 + q2."""

FLAG_NOTES = {
    "random": "q drawn from a seeded uniform distribution: revolute joints in [-pi, pi), prismatic joints in "
    "[0.3, 1.3) m; qdot (J-dot cases) uniform in [-1, 1)",
    "zero": "the home configuration q = 0",
    "singular": "a singular configuration: the 6-row Jacobian has rank below min(6, n) (its smallest singular "
    "value is below 1e-9 times the largest), or for the planar 2R the rows (v_x, v_y) lose rank",
    "wrist_singular": "a wrist singularity (q5 = 0: the axes of joints 4 and 6 align)",
    "elbow_singular": "an elbow singularity (UR5 q3 = 0: the arm is stretched)",
    "shoulder_singular": "a shoulder singularity (UR5: a2 c2 + a3 c23 + d5 s234 = 0, the wrist point on the "
    "plane of the axes of joints 1 and 2; det J = -a2 a3 s3 s5 (a2 c2 + a3 c23 + d5 s234))",
    "base_tool": "non-identity base and tool transforms",
    "prismatic": "the robot has a prismatic joint",
    "modified_dh": "modified (Craig) DH parameters",
    "representation_singular": "the orientation representations named in expected_error are singular at this "
    "q (pitch = +-pi/2 for rpy and zyx): every implementation must raise the error code "
    "given there instead of returning a value",
}


class VectorError(Exception):
    """A peer disagreement or a failed check; the message says where and by how much."""


def close(case_id, quantity, a, b, tolerance, names):
    difference = gv.max_abs_difference(a, b)
    if not difference <= tolerance:
        raise VectorError(
            f"{case_id}: {quantity}: {names[0]} and {names[1]} differ by {difference:.3e} (tolerance {tolerance})"
        )


# ----------------------------------------------------------------------------------------
# Models


def kinematic_model(model):
    """The model object with only its kinematics: no joint names, limits or mimics."""
    kept = {
        key: copy.deepcopy(model[key])
        for key in ("name", "source", "angle_unit", "dh", "poe", "base", "tool")
        if key in model
    }
    if "dh" in kept:
        kept["dh"]["joints"] = [
            {key: joint[key] for key in ("type", "a", "alpha", "d", "theta")} for joint in kept["dh"]["joints"]
        ]
    return kept


def check_ur5():
    """The inline UR5 against rtb.models.DH.UR5() with d1 set to 0.089159."""
    builtin = rtb.models.DH.UR5()
    builtin.links[0].d = UR5["dh"]["joints"][0]["d"]
    peer = gv.rtb_peer(UR5)
    rng = np.random.default_rng(5)
    gv.check_fk(
        "UR5 (inline) vs rtb.models.DH.UR5() with d1 = 0.089159",
        lambda q: builtin.fkine(q).A,
        lambda q: peer(q)["T"],
        [gv.random_q(rng, ["revolute"] * 6) for _ in range(5)],
    )


def ur5_shoulder_singular_q():
    """A UR5 shoulder singularity: q3 = 1 and q2, q4 with a2 c2 + a3 c23 = 0.05, d5 s234 = -0.05."""
    q3, c = 1.0, 0.05
    z = UR5_A2 + UR5_A3 * complex(math.cos(q3), math.sin(q3))
    q2 = math.acos(c / abs(z)) - math.atan2(z.imag, z.real)
    q4 = math.asin(-c / UR5_D5) - q2 - q3
    return [0.4, q2, q3, q4, 0.9, -0.7]


class Robot:
    """One model and its peers: a Pinocchio model with the end-effector frame "ee", the same
    model with a fixed joint at "ee" for the Hessian, and a roboticstoolbox DHRobot."""

    def __init__(self, model):
        self.model = model
        self.types = gv.joint_types(model)
        self.n = len(self.types)
        self.pin = gv.pin_model_dh(model)
        self.frame = self.pin.getFrameId("ee")
        ee = self.pin.frames[self.frame]
        self.pin_hessian = pin.Model(self.pin)
        self.ee_joint = self.pin_hessian.addJoint(ee.parentJoint, pin.JointModelRZ(), ee.placement, "ee_joint")
        self.rtb = gv.rtb_robot(model)

    def pin_jacobian(self, q, reference):
        data = self.pin.createData()
        return gv.vw_to_wv(pin.computeFrameJacobian(self.pin, data, np.asarray(q, dtype=float), self.frame, reference))

    def pin_pose(self, q):
        data = self.pin.createData()
        pin.framesForwardKinematics(self.pin, data, np.asarray(q, dtype=float))
        return data.oMf[self.frame].homogeneous.copy()

    def pin_jacobian_dot(self, q, qdot, reference):
        data = self.pin.createData()
        pin.computeJointJacobiansTimeVariation(
            self.pin, data, np.asarray(q, dtype=float), np.asarray(qdot, dtype=float)
        )
        pin.updateFramePlacements(self.pin, data)
        return gv.vw_to_wv(pin.getFrameJacobianTimeVariation(self.pin, data, self.frame, reference))

    def pin_hessian_of(self, q, reference):
        """(n, 6, n), H[k] = dJ/dq_k in order wv, from Pinocchio's (6, nv, nv) tensor H(r, i, k)."""
        data = self.pin_hessian.createData()
        q_ext = np.concatenate([np.asarray(q, dtype=float), [0.0]])
        pin.computeJointJacobians(self.pin_hessian, data, q_ext)
        pin.computeJointKinematicHessians(self.pin_hessian, data, q_ext)
        raw = np.array(pin.getJointKinematicHessian(self.pin_hessian, data, self.ee_joint, reference))
        m = self.n + 1
        tensor = raw.ravel(order="C").reshape((6, m, m), order="F")[:, : self.n, : self.n]  # H(r, i, k)
        return np.stack([gv.vw_to_wv(tensor[:, :, k]) for k in range(self.n)])

    def fd_jacobian_dot(self, q, qdot, reference):
        q, qdot = np.asarray(q, dtype=float), np.asarray(qdot, dtype=float)
        return (self.pin_jacobian(q + FD_STEP * qdot, reference) - self.pin_jacobian(q - FD_STEP * qdot, reference)) / (
            2 * FD_STEP
        )

    def fd_hessian(self, q, reference):
        q = np.asarray(q, dtype=float)
        steps = np.eye(self.n) * FD_STEP
        return np.stack(
            [(self.pin_jacobian(q + e, reference) - self.pin_jacobian(q - e, reference)) / (2 * FD_STEP) for e in steps]
        )


FRAMES = {"space": pin.WORLD, "body": pin.LOCAL, "hybrid": pin.LOCAL_WORLD_ALIGNED}


def case(q, comment, flags, qdot=None):
    return {
        "q": [float(x) for x in q],
        "comment": comment,
        "flags": list(flags),
        "qdot": None if qdot is None else [float(x) for x in qdot],
    }


def random_cases(seed, types, count, with_qdot=False):
    rng = np.random.default_rng(seed)
    cases = []
    for k in range(count):
        q = gv.random_q(rng, types)
        qdot = rng.uniform(-1.0, 1.0, len(types)) if with_qdot else None
        cases.append(case(q, f"random q (seed {seed}, draw {k + 1})", ["random"], qdot))
    return cases


def robots():
    """The robots of every file, with a comment, flags and their known singular q."""
    puma = gv.load_model("puma560")
    mounted = dict(
        puma,
        name="PUMA 560, tilted base and angled tool",
        source=puma["source"] + " Base and tool chosen for these vectors (spec/generate_vectors.py).",
        base=gv.TILTED_BASE,
        tool=gv.ANGLED_TOOL,
    )
    wrist = [0.4, -0.9, 0.6, 1.1, 0.0, -0.5]
    return [
        {
            "key": "planar2r",
            "model": gv.load_model("planar2r"),
            "comment": "models/planar2r.json (a1 = 1 m, a2 = 0.8 m)",
            "flags": [],
            "singular": [case([0.7, 0.0], "q2 = 0, the arm stretched out: the radial direction is lost", ["singular"])],
            "rows": [LINEAR, LINEAR + 1],
            "seed": 21,
        },
        {
            "key": "puma560",
            "model": puma,
            "comment": "models/puma560.json (standard DH)",
            "flags": [],
            "singular": [case(wrist, "q5 = 0: the axes of joints 4 and 6 align", ["singular", "wrist_singular"])],
            "seed": 560,
        },
        {
            "key": "puma560_mounted",
            "model": mounted,
            "comment": "models/puma560.json with a tilted base and an angled tool",
            "flags": ["base_tool"],
            "singular": [],
            "seed": 561,
        },
        {
            "key": "panda",
            "model": gv.load_model("panda"),
            "comment": "models/panda.json (modified DH, flange as tool)",
            "flags": ["modified_dh"],
            "singular": [],
            "seed": 7,
        },
        {
            "key": "stanford",
            "model": gv.load_model("stanford"),
            "comment": "models/stanford.json (prismatic joint 3)",
            "flags": ["prismatic"],
            "singular": [],
            "seed": 1969,
        },
        {
            "key": "ur5",
            "model": UR5,
            "comment": "UR5 (standard DH, defined in spec/generate_analysis_vectors.py)",
            "flags": [],
            "singular": [
                case([0.3, -1.1, 1.4, -0.6, 0.0, 0.8], "wrist singularity: q5 = 0", ["singular", "wrist_singular"]),
                case([0.3, -1.1, 0.0, -0.6, 0.9, 0.8], "elbow singularity: q3 = 0", ["singular", "elbow_singular"]),
                case(
                    ur5_shoulder_singular_q(),
                    "shoulder singularity: a2 c2 + a3 c23 + d5 s234 = 0",
                    ["singular", "shoulder_singular"],
                ),
            ],
            "seed": 5,
        },
    ]


# ----------------------------------------------------------------------------------------
# The files


def jacobian_dot_cases(robot, spec, case_id):
    q, qdot = spec["q"], spec["qdot"]
    values, agreed = {}, {}
    for name, reference in FRAMES.items():
        value = robot.pin_jacobian_dot(q, qdot, reference)
        close(case_id, f"Jdot_{name}", value, robot.fd_jacobian_dot(q, qdot, reference), FD_TOLERANCE, ("pin", "fd"))
        values[f"Jdot_{name}"], agreed[f"Jdot_{name}"] = value, ["pin", "fd"]
    rtb_value = gv.vw_to_wv(robot.rtb.jacob0_dot(np.array(q), np.array(qdot)))
    close(case_id, "Jdot_hybrid", values["Jdot_hybrid"], rtb_value, TOLERANCE, ("pin", "rtb"))
    agreed["Jdot_hybrid"] = ["pin", "rtb", "fd"]
    return values, agreed


def hessian_cases(robot, spec, case_id):
    q = spec["q"]
    values, agreed = {}, {}
    for name, reference in FRAMES.items():
        value = robot.pin_hessian_of(q, reference)
        close(case_id, f"H_{name}", value, robot.fd_hessian(q, reference), FD_TOLERANCE, ("pin", "fd"))
        values[f"H_{name}"], agreed[f"H_{name}"] = value, ["pin", "fd"]
    rtb_value = np.stack([gv.vw_to_wv(H_k) for H_k in robot.rtb.hessian0(np.array(q))])
    close(case_id, "H_hybrid", values["H_hybrid"], rtb_value, TOLERANCE, ("pin", "rtb"))
    agreed["H_hybrid"] = ["pin", "rtb", "fd"]
    return values, agreed


def numpy_measures(A):
    """The five measures of a task Jacobian A with k <= n, from its singular values."""
    s = np.linalg.svd(A, compute_uv=False)
    lam = s**2
    return s, {
        "yoshikawa": float(np.prod(s)),
        "condition": float(s[0] / s[-1]) if s[-1] > 0 else math.inf,
        "inverse_condition": float(s[-1] / s[0]),
        "min_singular_value": float(s[-1]),
        "isotropy": float(np.prod(lam) ** (1.0 / len(lam)) / np.mean(lam)) if s[-1] > 0 else 0.0,
    }


def tasks_of(robot, key_rows):
    """The tasks measured: (name of the part or its rows, rows in order wv, length)."""
    if key_rows is not None:
        return [(key_rows, key_rows, None)]
    tasks = [("translational", [3, 4, 5], None), ("rotational", [0, 1, 2], None)]
    if robot.n >= 6:
        tasks += [("full", list(range(6)), None), ("full", list(range(6)), 0.5)]
    return tasks


def manipulability_cases(robot, spec, case_id, key_rows):
    q = np.array(spec["q"])
    J = robot.pin_jacobian(q, pin.LOCAL_WORLD_ALIGNED)
    entries = []
    for part, rows, length in tasks_of(robot, key_rows):
        scale = np.array([1.0] * 3 + [1.0 / (length or 1.0)] * 3)
        A = (scale[:, None] * J)[rows]
        s, values = numpy_measures(A)
        singular = s[-1] <= 1e-9 * s[0]
        if singular:
            # Infinite, and zero up to rounding that the 1/k-th root amplifies to 1e-6.
            values["condition"] = values["isotropy"] = None
        axes = [False] * 6  # rtb's rows, order vw: (v, omega)
        for r in rows:
            axes[r - LINEAR if r >= LINEAR else r + 3] = True
        J_rtb = np.vstack([(J[LINEAR:] * scale[LINEAR:, None]), J[:LINEAR]])  # vw, scaled
        peer = {
            "yoshikawa": robot.rtb.manipulability(q, J=J_rtb, method="yoshikawa", axes=axes),
            "inverse_condition": robot.rtb.manipulability(q, J=J_rtb, method="invcondition", axes=axes),
            "min_singular_value": robot.rtb.manipulability(q, J=J_rtb, method="minsingular", axes=axes),
        }
        for name, value in peer.items():
            tolerance = SQRT_DET_TOLERANCE if singular and name == "yoshikawa" else TOLERANCE
            close(case_id, f"{part} {name}", values[name], float(value), tolerance, ("np", "rtb"))
        if not singular:
            close(
                case_id,
                f"{part} condition",
                values["condition"],
                1.0 / float(peer["inverse_condition"]),
                TOLERANCE * values["condition"] ** 2,
                ("np", "1/rtb invcondition"),
            )
        entry = {
            "part": part,
            "length": length,
            "singular_values": s.tolist(),
            "measures": values,
            "agreed_by": {
                "yoshikawa": ["np", "rtb"],
                "inverse_condition": ["np", "rtb"],
                "min_singular_value": ["np", "rtb"],
                "condition": ["np"] if singular else ["np", "rtb"],
                "isotropy": ["np"],
            },
        }
        if length is None and not singular:
            gradient = yoshikawa_gradient_np(robot, q, rows)
            rtb_gradient = robot.rtb.jacobm(q, axes=axes).ravel()
            close(case_id, f"{part} yoshikawa gradient", gradient, rtb_gradient, TOLERANCE * 10, ("np", "rtb jacobm"))
            entry["yoshikawa_gradient"] = gradient.tolist()
            entry["agreed_by"]["yoshikawa_gradient"] = ["np", "rtb"]
        entries.append(entry)
    close(case_id, "J_hybrid", J, gv.vw_to_wv(robot.rtb.jacob0(q)), TOLERANCE, ("pin", "rtb"))
    full = np.linalg.svd(J, compute_uv=False)
    rank = int(np.sum(full > 1e-9 * full[0]))
    return {"J_hybrid": J, "tasks": entries, "rank": rank}


def yoshikawa_gradient_np(robot, q, rows):
    """d/dq_k sqrt(det(A A^T)) = m tr((A A^T)^-1 dA_k A^T), dA_k the rows of Pinocchio's Hessian."""
    J = robot.pin_jacobian(q, pin.LOCAL_WORLD_ALIGNED)[rows]
    H = robot.pin_hessian_of(q, pin.LOCAL_WORLD_ALIGNED)[:, rows, :]
    m = math.sqrt(np.linalg.det(J @ J.T))
    inverse = np.linalg.inv(J @ J.T)
    return np.array([m * np.trace(inverse @ H[k] @ J.T) for k in range(robot.n)])


def quaternion_wxyz(R):
    """Pinocchio's quaternion of R as (w, x, y, z), w >= 0 (the first non-zero entry positive)."""
    x, y, z, w = pin.Quaternion(np.asarray(R, dtype=float)).coeffs()
    value = np.array([w, x, y, z])
    first = next((v for v in value if v != 0.0), 1.0)
    return value if first > 0 else -value


def orientation_peer(robot, q, representation):
    """The peer's orientation coordinates of FK: spatialmath tr2rpy / trlog, Pinocchio's quaternion."""
    if representation == "quat":
        return quaternion_wxyz(robot.pin_pose(q)[:3, :3])
    T = robot.rtb.fkine(np.asarray(q, dtype=float)).A
    if representation == "exp":
        return trlog(T[:3, :3], twist=True)
    rpy = tr2rpy(T, order="zyx")  # (roll, pitch, yaw), R = Rz(yaw) Ry(pitch) Rx(roll)
    return rpy if representation == "rpy" else rpy[::-1]


def exp_rate_map(R):
    """J_l^-1(phi) = I - [phi]/2 + (1/t^2 - (1 + cos t) / (2 t sin t)) [phi]^2, phi = log R, t = |phi|."""
    phi = trlog(R, twist=True)
    t = np.linalg.norm(phi)
    W = gv.skew(phi)
    k = 1.0 / 12.0 if t < 1e-6 else 1.0 / t**2 - (1 + math.cos(t)) / (2 * t * math.sin(t))
    return np.eye(3) - W / 2 + k * W @ W


def margin(R, representation):
    if representation in ("rpy", "zyx"):
        return math.hypot(R[0, 0], R[1, 0])
    if representation == "exp":
        return math.pi - np.linalg.norm(trlog(R, twist=True))
    return math.inf


def analytic_cases(robot, spec, case_id):
    q = np.array(spec["q"])
    T = robot.pin_pose(q)
    values, agreed, errors = {}, {}, {}
    J = robot.pin_jacobian(q, pin.LOCAL_WORLD_ALIGNED)
    for representation in ("rpy", "zyx", "exp", "quat"):
        key = f"J_{representation}"
        gap = margin(T[:3, :3], representation)
        if gap <= REPRESENTATION_MARGIN:
            errors[representation] = "representation_singular"
            continue
        if gap < UNSAFE_MARGIN:
            raise VectorError(f"{case_id}: {representation}: margin {gap:.3e} is ill-conditioned; choose another q")
        if representation == "quat":
            w, x, y, z = quaternion_wxyz(T[:3, :3])
            E = 0.5 * np.array([[-x, -y, -z], [w, z, -y], [-z, w, x], [y, -x, w]])
            value, source = np.vstack([E @ J[:3], J[3:]]), "np"
        else:
            rtb_repr = "exp" if representation == "exp" else "rpy/zyx"
            try:
                with np.errstate(divide="raise", invalid="raise"):
                    vw = robot.rtb.jacob0_analytical(q, rtb_repr)  # rows (v, Gamma-dot)
            except (ZeroDivisionError, FloatingPointError):
                # spatialmath 1.1.19's rotvelxform("exp") divides by zero at |phi| = 0.
                if representation != "exp" or np.linalg.norm(trlog(T[:3, :3], twist=True)) > 1e-12:
                    raise
                vw = None
            if vw is None:
                value, source = np.vstack([exp_rate_map(T[:3, :3]) @ J[:3], J[3:]]), "np"
            else:
                phi = vw[3:] if representation != "zyx" else vw[3:][::-1]
                value, source = np.vstack([phi, vw[:3]]), "rtb"
                if representation == "exp":
                    close(
                        case_id,
                        key,
                        value,
                        np.vstack([exp_rate_map(T[:3, :3]) @ J[:3], J[3:]]),
                        TOLERANCE,
                        ("rtb", "np"),
                    )
        columns = []
        for i in range(robot.n):
            e = np.zeros(robot.n)
            e[i] = FD_STEP
            phi_plus = orientation_peer(robot, q + e, representation)
            phi_minus = orientation_peer(robot, q - e, representation)
            if representation in ("rpy", "zyx"):  # the same branch of each angle
                phi_minus = phi_plus - (phi_plus - phi_minus + math.pi) % (2 * math.pi) + math.pi
            elif representation == "quat" and phi_plus @ phi_minus < 0:  # the same sign
                phi_minus = -phi_minus
            p_plus, p_minus = robot.pin_pose(q + e)[:3, 3], robot.pin_pose(q - e)[:3, 3]
            columns.append(np.concatenate([phi_plus - phi_minus, p_plus - p_minus]) / (2 * FD_STEP))
        close(case_id, key, value, np.array(columns).T, FD_TOLERANCE, (source, "fd"))
        values[key], agreed[key] = value, [source, "fd"]
    return values, agreed, errors


def analytic_extra_groups():
    """The planar 2R stood up by Rx(pi/2), where rpy and zyx are singular at q1 + q2 = pi/2."""
    model = dict(
        gv.load_model("planar2r"),
        name="planar 2R, base Rx(pi/2)",
        source="models/planar2r.json on the base Rx(pi/2), chosen for these vectors: the joint axes are "
        "the world -y axis and the pitch of the end effector is -(q1 + q2).",
        base=UPRIGHT_BASE,
    )
    cases = [
        case(
            [0.3, math.pi / 2 - 0.3],
            "q1 + q2 = pi/2: pitch = -pi/2, gimbal lock of rpy and zyx",
            ["representation_singular"],
        ),
        case([0.2, 0.5], "q1 + q2 = 0.7: no representation singular", []),
    ]
    return [
        {
            "key": "planar2r_upright",
            "model": model,
            "comment": "the planar 2R in the world x-z plane",
            "flags": ["base_tool"],
            "cases": cases,
        }
    ]


def build(stem, description, quantity_notes, make_case, with_qdot=False, extra_groups=()):
    """One vector file: a group per robot, cases = 3 random q, q = 0 and the known singular q."""
    groups, count = [], 0
    for spec in robots() + list(extra_groups):
        robot = Robot(spec["model"])
        if "cases" in spec:
            specs = spec["cases"]
        else:
            specs = random_cases(spec["seed"], robot.types, 3, with_qdot)
            specs.append(
                case(
                    np.zeros(robot.n),
                    "home configuration q = 0",
                    ["zero"],
                    np.linspace(-0.8, 0.9, robot.n) if with_qdot else None,
                )
            )
            specs += [
                dict(s, qdot=(np.linspace(0.7, -0.6, robot.n).tolist() if with_qdot else None))
                for s in spec["singular"]
            ]
        entries = []
        for s in specs:
            count += 1
            case_id = f"{stem}-{count}"
            entry = {"id": case_id, "comment": s["comment"], "flags": s["flags"] + spec["flags"], "q": s["q"]}
            if with_qdot:
                entry["qdot"] = s["qdot"]
            values = make_case(robot, s, case_id, spec)
            add_flags = values.pop("add_flags", [])
            full = np.linalg.svd(robot.pin_jacobian(s["q"], pin.LOCAL_WORLD_ALIGNED), compute_uv=False)
            if np.sum(full > 1e-9 * full[0]) < min(6, robot.n):
                add_flags.append("singular")
            entry["flags"] += [flag for flag in add_flags if flag not in entry["flags"]]
            entry.update(values)
            entries.append(entry)
        groups.append({"model": kinematic_model(spec["model"]), "comment": spec["comment"], "cases": entries})
    flags = {flag for g in groups for c in g["cases"] for flag in c["flags"]}
    peers = {
        "pin": importlib.metadata.version("pin"),
        "rtb": importlib.metadata.version("roboticstoolbox-python"),
        "spatialmath": importlib.metadata.version("spatialmath-python"),
        "np": np.__version__,
    }
    return {
        "schema": SCHEMA,
        "generator": "spec/generate_analysis_vectors.py",
        "peers": peers,
        "description": description,
        "conventions": {
            "document": "spec/CONVENTIONS.md and docs/analysis.md",
            "order": "wv: rows (omega_x, omega_y, omega_z, v_x, v_y, v_z)",
            "matrices": "nested lists of rows (row-major)",
            "q": "radians for revolute joints, metres for prismatic joints",
            **quantity_notes,
            "agreed_by": "the sources whose values agreed: pin (Pinocchio), rtb (roboticstoolbox), np (numpy closed "
            "forms on Pinocchio's Jacobian), fd (central differences, step 1e-6, of the peer's own "
            "Jacobian or orientation coordinates; checked to 1e-6, the others to 1e-9)",
        },
        "tolerance": {"abs": TOLERANCE},
        "notes": {flag: note for flag, note in FLAG_NOTES.items() if flag in flags},
        "number_of_cases": count,
        "groups": groups,
    }


def to_lists(values):
    return {key: (value.tolist() if isinstance(value, np.ndarray) else value) for key, value in values.items()}


def jacobian_dot_file():
    def make(robot, s, case_id, spec):
        values, agreed = jacobian_dot_cases(robot, s, case_id)
        return {**to_lists(values), "agreed_by": agreed}

    return build(
        "jacobian_dot",
        "The time derivative of the three Jacobians, dJ/dt at (q, qdot).",
        {
            "Jdot_space": "d/dt J_space, 6 x n",
            "Jdot_body": "d/dt J_body, 6 x n",
            "Jdot_hybrid": "d/dt J_hybrid, 6 x n (units of J per second)",
        },
        make,
        with_qdot=True,
    )


def hessian_file():
    def make(robot, s, case_id, spec):
        values, agreed = hessian_cases(robot, s, case_id)
        return {**to_lists(values), "agreed_by": agreed}

    return build(
        "hessian",
        "The kinematic Hessian of the three Jacobians.",
        {
            "H_space": "n x 6 x n: H[k] = dJ_space/dq_k, so H[k][r][i] = d(J[r][i])/dq_k",
            "H_body": "n x 6 x n, H[k] = dJ_body/dq_k",
            "H_hybrid": "n x 6 x n, H[k] = dJ_hybrid/dq_k",
        },
        make,
    )


def manipulability_file():
    def make(robot, s, case_id, spec):
        result = manipulability_cases(robot, s, case_id, spec.get("rows"))
        return {
            "J_hybrid": result["J_hybrid"].tolist(),
            "rank": result["rank"],
            "tasks": result["tasks"],
            "agreed_by": {"J_hybrid": ["pin", "rtb"], "rank": ["np"]},
        }

    return build(
        "manipulability",
        "Manipulability measures of the hybrid Jacobian's task rows, their singular values and the gradient of "
        "Yoshikawa's measure, with the rank of the full Jacobian.",
        {
            "J_hybrid": "the hybrid Jacobian at q (Pinocchio LOCAL_WORLD_ALIGNED), 6 x n",
            "tasks": "part: translational (rows v), rotational (rows omega), full, or a list of rows (order wv); "
            "length: the characteristic length (m) dividing the linear rows, null for none; "
            "singular_values: of the task Jacobian, descending (a singular task: the smallest below 1e-9 "
            "times the largest; there roboticstoolbox's sqrt(|det(J J^T)|) agrees only to 1e-7); measures: yoshikawa sqrt(det(A A^T)), "
            "condition s_1/s_k, inverse_condition s_k/s_1, min_singular_value s_k, "
            "isotropy (prod s_i^2)^(1/k) / mean(s_i^2), with condition (infinite) and isotropy (zero, "
            "but (s_k)^(2/k) turns rounding into 1e-6) null where the task is singular; yoshikawa_gradient: d yoshikawa / dq (not at "
            "singular q). Tasks with more rows than joints are not included.",
            "rank": "the number of singular values of the 6-row J_hybrid above 1e-9 s_1",
        },
        make,
    )


def analytic_file():
    def make(robot, s, case_id, spec):
        values, agreed, errors = analytic_cases(robot, s, case_id)
        if "representation_singular" in s["flags"] and not errors:
            raise VectorError(f"{case_id}: flagged representation_singular, but no representation is singular")
        entry = {**to_lists(values), "agreed_by": agreed}
        if errors:
            entry["expected_error"] = errors
            entry["add_flags"] = ["representation_singular"]
        return entry

    return build(
        "analytic_jacobian",
        "Analytic Jacobians d(phi, p)/dq for rpy, zyx, exponential coordinates and unit quaternions.",
        {
            "J_rpy": "(6, n), rows (roll, pitch, yaw rates, pdot) with R = Rz(yaw) Ry(pitch) Rx(roll)",
            "J_zyx": "(6, n), rows (alpha, beta, gamma rates, pdot) with R = Rz(alpha) Ry(beta) Rx(gamma)",
            "J_exp": "(6, n), rows (d log R / dt, pdot), |log R| in [0, pi]",
            "J_quat": "(7, n), rows (qw, qx, qy, qz rates, pdot), the quaternion with w >= 0",
            "expected_error": "representation -> error code, where that representation is singular",
        },
        make,
        extra_groups=analytic_extra_groups(),
    )


FILES = {
    "jacobian_dot": jacobian_dot_file,
    "hessian": hessian_file,
    "manipulability": manipulability_file,
    "analytic_jacobian": analytic_file,
}


def main():
    """Check the inline UR5, then build, check and write every analysis vector file."""
    try:
        check_ur5()
        files = {stem: make() for stem, make in FILES.items()}
    except (VectorError, gv.VectorError) as error:
        sys.exit(f"generate_analysis_vectors.py: check failed, nothing written: {error}")
    OUTPUT.mkdir(parents=True, exist_ok=True)
    for stem, content in files.items():
        path = OUTPUT / f"{stem}.json"
        path.write_text(gv.to_json(content) + "\n", encoding="utf-8")
        print(f"{path.relative_to(ROOT)}: {content['number_of_cases']} cases")


if __name__ == "__main__":
    main()
