"""A model read as an exact symbolic chain, and its pose and Jacobians.

Every description becomes one product of factors, base and tool included
(spec/CONVENTIONS.md §6): constant rigid transforms and joint motions, each motion a turn
about (or a slide along) an axis through a point of the frame before it. Chain joint i's
twist is then read off that frame as §4 gives it, (z, o x z + h z) or (0, z), and adds to
the column of the joint variable k that drives it, times the follower's multiplier (§6.5);
the body and hybrid Jacobians follow by the exact relations of §4.

Two index spaces (spec/CONVENTIONS.md §6.5): chain joints i (``Chain.joints``, the moving
joints from base to tip, followers included) and joint variables k (``Chain.variables``,
the entries of q: the independent chain joints and the off-chain leaders, in chain order,
an off-chain leader at its first follower's place).
"""

from __future__ import annotations

import pathlib
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import symengine as se

from .._errors import DiffkinError
from ._exact import ZERO, Numbers, unit


@dataclass(frozen=True)
class Motion:
    """Chain joint ``joint`` (an index i): exp([S] (value + offset)) in the frame before it, S
    the screw of the unit ``axis`` through ``point`` with ``pitch`` (or a slide along ``axis``)."""

    joint: int
    prismatic: bool
    axis: tuple[se.Basic, se.Basic, se.Basic]
    point: tuple[se.Basic, se.Basic, se.Basic] = (se.Integer(0),) * 3
    pitch: se.Basic = se.Integer(0)
    offset: se.Basic = se.Integer(0)

    def matrix(self, value: se.Basic) -> se.DenseMatrix:
        """The motion's 4x4 transform for the joint value: Rodrigues' rotation R about the
        axis and (I - R) point + pitch x axis, or the slide x axis."""
        x = value + self.offset
        a = se.DenseMatrix(3, 1, list(self.axis))
        out = se.eye(4)
        if self.prismatic:
            for k in range(3):
                out[k, 3] = x * a[k]
            return out
        K = se.DenseMatrix([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
        R = se.eye(3) + se.sin(x) * K + (1 - se.cos(x)) * (K * K)
        c = se.DenseMatrix(3, 1, list(self.point))
        p = c - R * c + self.pitch * x * a
        for i in range(3):
            for j in range(3):
                out[i, j] = R[i, j].expand()  # about a coordinate axis: cos x, not 1 - (1 - cos x)
            out[i, 3] = p[i].expand()
        return out


@dataclass(frozen=True)
class Joint:
    """A chain joint: its name and type, and for a follower (mimic) the name of its leader
    (a chain joint or an off-chain leader), so that its value is multiplier * leader +
    offset (spec/CONVENTIONS.md §6.5)."""

    name: str
    type: str
    leader: str | None = None
    multiplier: se.Basic = se.Integer(1)
    offset: se.Basic = se.Integer(0)


@dataclass(frozen=True)
class Variable:
    """Joint variable k, an entry of q: an independent chain joint (``chain_index`` its chain
    joint i) or an off-chain leader (``chain_index`` None), which moves the chain only
    through its followers (spec/CONVENTIONS.md §6.5)."""

    name: str
    type: str
    chain_index: int | None = None


@dataclass
class Chain:
    """T(q) = the product of ``factors`` (constant 4x4 transforms and Motions), with the
    chain joints i and the joint variables k (spec/CONVENTIONS.md §6.5)."""

    name: str
    factors: list[Any]
    joints: list[Joint]
    variables: list[Variable]
    parameters: dict[str, se.Symbol]


def rot_x(angle: se.Basic) -> se.DenseMatrix:
    c, s = se.cos(angle), se.sin(angle)
    return se.DenseMatrix([[1, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])


def rot_y(angle: se.Basic) -> se.DenseMatrix:
    c, s = se.cos(angle), se.sin(angle)
    return se.DenseMatrix([[c, 0, s, 0], [0, 1, 0, 0], [-s, 0, c, 0], [0, 0, 0, 1]])


def rot_z(angle: se.Basic) -> se.DenseMatrix:
    c, s = se.cos(angle), se.sin(angle)
    return se.DenseMatrix([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])


def translation(x: se.Basic, y: se.Basic, z: se.Basic) -> se.DenseMatrix:
    return se.DenseMatrix([[1, 0, 0, x], [0, 1, 0, y], [0, 0, 1, z], [0, 0, 0, 1]])


Z_AXIS = (se.Integer(0), se.Integer(0), se.Integer(1))


def _merge(factors: list[Any]) -> list[Any]:
    """The factors with each run of constant transforms multiplied into one."""
    out: list[Any] = []
    for factor in factors:
        if isinstance(factor, se.DenseMatrix) and out and isinstance(out[-1], se.DenseMatrix):
            out[-1] = (out[-1] * factor).expand()
        else:
            out.append(factor)
    return out


def _joint_info(
    rows: Sequence[Mapping[str, Any]], types: list[str], path: str, numbers: Numbers, degrees: bool
) -> list[Joint]:
    """Names and mimics of the chain joints from their model objects (DH rows, poe.joints)."""
    names = [str(row.get("name", f"joint{i + 1}")) for i, row in enumerate(rows)]
    joints = []
    for i, (row, kind) in enumerate(zip(rows, types)):
        mimic = row.get("mimic")
        if mimic is None:
            joints.append(Joint(names[i], kind))
            continue
        at = f"{path}[{i}].mimic"
        offset = mimic.get("offset", 0)
        scaled = numbers.number(offset, f"{at}.offset")
        if degrees and kind != "prismatic":
            scaled = scaled * se.pi / 180
        joints.append(
            Joint(
                names[i],
                kind,
                str(mimic["joint"]),
                numbers.number(mimic.get("multiplier", 1), f"{at}.multiplier"),
                scaled,
            )
        )
    return joints


def _off_chain(form: Mapping[str, Any], path: str, source: str) -> list[Variable]:
    """The off-chain leaders of ``form`` (the dh or poe object; spec/CONVENTIONS.md §8), in
    the order given, as variables without a chain joint; none when absent.

    Raises:
        DiffkinError: wrong_type, missing_field, unknown_field, unknown_joint_type,
            bad_limits, as the loaders do.
    """
    entries = form.get("off_chain", [])
    at = f"{source}: {path}.off_chain"
    if not isinstance(entries, list):
        raise DiffkinError("wrong_type", f"{at}: expected a list of off-chain leaders, got {type(entries).__name__}")
    leaders = []
    for j, entry in enumerate(entries):
        where = f"{at}[{j}]"
        if not isinstance(entry, Mapping):
            raise DiffkinError("wrong_type", f"{where}: expected an object, got {type(entry).__name__}")
        unknown = sorted(set(entry) - {"name", "type", "limits"})
        if unknown:
            raise DiffkinError(
                "unknown_field", f"{where}.{unknown[0]}: unknown field; an off-chain leader has name, type and limits"
            )
        for key in ("name", "type"):
            if key not in entry:
                raise DiffkinError("missing_field", f"{where}.{key}: missing; an off-chain leader has a {key}")
            if not isinstance(entry[key], str):
                raise DiffkinError("wrong_type", f"{where}.{key}: expected a string, got {entry[key]!r}")
        if entry["type"] not in ("revolute", "prismatic"):
            raise DiffkinError(
                "unknown_joint_type", f'{where}.type: expected "revolute" or "prismatic", got {entry["type"]!r}'
            )
        limits = entry.get("limits")
        if limits is not None:
            if (
                not isinstance(limits, list)
                or len(limits) != 2
                or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in limits)
            ):
                raise DiffkinError("wrong_type", f"{where}.limits: expected [lower, upper], got {limits!r}")
            if limits[0] > limits[1]:
                raise DiffkinError("bad_limits", f"{where}.limits: expected lower <= upper, got {limits!r}")
        leaders.append(Variable(entry["name"], entry["type"]))
    return leaders


def _dh(model: Mapping[str, Any], numbers: Numbers, degrees: bool) -> tuple[list[Any], list[Joint], list[Variable]]:
    """DH rows as factors (spec/CONVENTIONS.md §6.2): the joint variable adds to theta
    (revolute) or d (prismatic) of its row."""
    modified = model["dh"]["convention"] == "modified"
    rows = model["dh"]["joints"]
    factors: list[Any] = []
    types = []
    for i, row in enumerate(rows):
        at = f"dh.joints[{i}]"
        a, d = numbers.number(row["a"], f"{at}.a"), numbers.number(row["d"], f"{at}.d")
        alpha = numbers.angle(row["alpha"], f"{at}.alpha", degrees)
        theta = numbers.angle(row["theta"], f"{at}.theta", degrees)
        prismatic = row.get("type", "revolute") == "prismatic"
        types.append("prismatic" if prismatic else "revolute")
        motion = Motion(i, prismatic, Z_AXIS, offset=d if prismatic else theta)
        link = [translation(a, 0, 0), rot_x(alpha)]
        turn = [rot_z(theta)] if prismatic else []
        shift = [] if prismatic else [translation(0, 0, d)]
        if modified:  # Rx(alpha) Tx(a) Rz(theta) Tz(d)
            factors += link[::-1] + turn + [motion] + shift
        else:  # Rz(theta) Tz(d) Tx(a) Rx(alpha)
            factors += turn + [motion] + shift + link
    return (
        factors,
        _joint_info(rows, types, "dh.joints", numbers, degrees),
        _off_chain(model["dh"], "dh", numbers.source),
    )


def _poe(model: Mapping[str, Any], numbers: Numbers, degrees: bool) -> tuple[list[Any], list[Joint], list[Variable]]:
    """PoE screws as factors (spec/CONVENTIONS.md §5, §6.1): a screw (omega, v) with
    omega = 0 slides along v; otherwise it turns about omega through omega x v with pitch
    omega . v, the axis as diffkin's core classifies it."""
    poe = model["poe"]
    motions, types = [], []
    for i, screw in enumerate(poe["screws"]):
        S = [numbers.number(x, f"poe.screws[{i}][{k}]") for k, x in enumerate(screw)]
        w, v = S[:3], S[3:]
        if all(not e.free_symbols and abs(float(e)) <= ZERO for e in w):
            motions.append(Motion(i, True, tuple(unit(v))))
            types.append("prismatic")
            continue
        point = tuple(se.DenseMatrix(3, 1, w).cross(se.DenseMatrix(3, 1, v)))
        pitch = sum((x * y for x, y in zip(w, v)), se.Integer(0))
        if not pitch.free_symbols and abs(float(pitch)) <= ZERO:
            pitch = se.Integer(0)
        motions.append(Motion(i, False, tuple(unit(w)), point, pitch))
        types.append("revolute" if pitch == 0 else "screw")
    M = numbers.transform(poe["M"], "poe.M")
    factors = motions + [M] if poe["form"] == "space" else [M] + motions
    joints = poe.get("joints") or [{} for _ in motions]
    return factors, _joint_info(joints, types, "poe.joints", numbers, degrees), _off_chain(poe, "poe", numbers.source)


def _urdf_vector(
    element: ET.Element | None, attribute: str, default: str, path: str, numbers: Numbers, angles: bool = False
) -> list[se.Basic]:
    text = element.get(attribute, default) if element is not None else default
    tokens = text.split()
    return [
        numbers.angle(t, f"{path}[{k}]", False) if angles else numbers.number(t, f"{path}[{k}]")
        for k, t in enumerate(tokens)
    ]


def _urdf_name(element: ET.Element | None, attribute: str, where: str) -> str:
    """The name that a URDF element must give (a joint's or a link's ``name``, the ``link`` of
    a joint's <parent> or <child>). diffkin's loader has read the file first and refused it
    with this missing_field when one is absent, so here it is always there."""
    text = element.get(attribute) if element is not None else None
    if not text:
        raise DiffkinError("missing_field", f"{where}: the name is missing")
    return text


def _urdf(spec: Mapping[str, Any], base_dir: str, numbers: Numbers) -> tuple[list[Any], list[Joint], list[Variable]]:
    """The URDF chain from link ``base`` to link ``tip`` (spec/CONVENTIONS.md §6.4): each
    joint's origin Trans(xyz) Rz(yaw) Ry(pitch) Rx(roll), then its motion about or along
    its normalised axis; and the off-chain leaders, the joints off the chain that its
    followers mimic, in the order of their first followers. The file was read by diffkin's
    loader first, so it is well formed.

    Raises:
        DiffkinError: bad_mimic for a follower whose leader off the chain is missing, is
            not revolute, continuous or prismatic, or follows another joint.
    """
    path = pathlib.Path(base_dir) / spec["path"]
    root = ET.fromstring(path.read_text(encoding="utf-8"))
    joints = {_urdf_name(j, "name", f"{numbers.source}: <joint>"): j for j in root.findall("joint")}
    parent_joint = {
        _urdf_name(j.find("child"), "link", f'{numbers.source}: joint "{name}" <child>'): j
        for name, j in joints.items()
    }
    links = [_urdf_name(link, "name", f"{numbers.source}: <link>") for link in root.findall("link")]
    base = spec.get("base") or next(name for name in links if name not in parent_joint)
    tip = spec.get("tip")
    if not tip:
        parents = {
            _urdf_name(j.find("parent"), "link", f'{numbers.source}: joint "{name}" <parent>')
            for name, j in joints.items()
        }
        below = [name for name in links if name not in parents and _reaches(name, base, parent_joint)]
        tip = below[0]
    chain: list[ET.Element] = []
    link = tip
    while link != base:
        joint = parent_joint[link]
        chain.append(joint)
        link = _urdf_name(joint.find("parent"), "link", f'{numbers.source}: the joint above link "{link}" <parent>')
    factors: list[Any] = []
    infos: list[Joint] = []
    for joint in reversed(chain):
        name, kind = _urdf_name(joint, "name", f"{numbers.source}: <joint>"), joint.get("type")
        at = f"urdf.joints[{name}]"
        origin = joint.find("origin")
        x, y, z = _urdf_vector(origin, "xyz", "0 0 0", f"{at}.origin.xyz", numbers)
        roll, pitch, yaw = _urdf_vector(origin, "rpy", "0 0 0", f"{at}.origin.rpy", numbers, angles=True)
        factors += [translation(x, y, z), rot_z(yaw), rot_y(pitch), rot_x(roll)]
        if kind == "fixed":
            continue
        axis = tuple(unit(_urdf_vector(joint.find("axis"), "xyz", "1 0 0", f"{at}.axis.xyz", numbers)))
        prismatic = kind == "prismatic"
        factors.append(Motion(len(infos), prismatic, axis))
        mimic = joint.find("mimic")
        joint_type = "prismatic" if prismatic else "revolute"
        if mimic is None:
            infos.append(Joint(name, joint_type))
        else:
            infos.append(
                Joint(
                    name,
                    joint_type,
                    mimic.get("joint"),
                    numbers.number(mimic.get("multiplier", "1"), f"{at}.mimic.multiplier"),
                    numbers.number(mimic.get("offset", "0"), f"{at}.mimic.offset"),
                )
            )
    moving = {info.name for info in infos}
    off_chain: dict[str, Variable] = {}
    for info in infos:
        if info.leader is None or info.leader in moving or info.leader in off_chain:
            continue
        where = f'{numbers.source}: urdf.joints[{info.name}].mimic: "{info.name}" mimics "{info.leader}"'
        leader = joints.get(info.leader)
        if leader is None:
            raise DiffkinError("bad_mimic", f"{where}, which is not in the URDF")
        if leader in chain:
            raise DiffkinError("bad_mimic", f"{where}, a fixed joint of the chain, which does not move")
        kind = leader.get("type")
        if kind not in ("revolute", "continuous", "prismatic"):
            raise DiffkinError(
                "bad_mimic",
                f'{where}, which is off the chain and of type "{kind}"; an off-chain '
                f"leader is revolute, continuous or prismatic",
            )
        follows = leader.find("mimic")
        if follows is not None:
            raise DiffkinError(
                "bad_mimic", f'{where}, which is off the chain and itself follows "{follows.get("joint")}"'
            )
        off_chain[info.leader] = Variable(info.leader, "prismatic" if kind == "prismatic" else "revolute")
    return factors, infos, list(off_chain.values())


def _reaches(link: str, base: str, parent_joint: Mapping[str, ET.Element]) -> bool:
    """Whether ``base`` is ``link`` or one of its ancestors."""
    while link != base:
        if link not in parent_joint:
            return False
        link = _urdf_name(parent_joint[link].find("parent"), "link", f'the joint above link "{link}" <parent>')
    return True


def _variables(joints: Sequence[Joint], off_chain: Sequence[Variable], path: str, source: str) -> list[Variable]:
    """The joint variables k (spec/CONVENTIONS.md §6.5): the independent chain joints and the
    off-chain leaders, in chain order, each off-chain leader at its first follower's place.

    Raises:
        DiffkinError: duplicate_name for an off-chain leader named like another joint;
            bad_mimic for a leader that is missing, the follower itself or a follower, and
            for an off-chain leader that leads no chain joint.
    """
    chain = {joint.name: joint for joint in joints}
    leaders: dict[str, Variable] = {}
    for j, leader in enumerate(off_chain):
        if leader.name in chain or leader.name in leaders:
            raise DiffkinError(
                "duplicate_name",
                f'{source}: {path}.off_chain[{j}].name: the name "{leader.name}" is already used by another joint',
            )
        leaders[leader.name] = leader
    variables: list[Variable] = []
    placed: set[str] = set()
    for i, joint in enumerate(joints):
        if joint.leader is None:
            variables.append(Variable(joint.name, joint.type, i))
            continue
        where = f'{source}: chain joint {i} ("{joint.name}") mimics "{joint.leader}"'
        if joint.leader in leaders:
            if joint.leader not in placed:
                placed.add(joint.leader)
                variables.append(leaders[joint.leader])
        elif joint.leader == joint.name:
            raise DiffkinError("bad_mimic", f"{where}: a joint cannot follow itself")
        elif joint.leader not in chain:
            raise DiffkinError("bad_mimic", f"{where}: no joint of the chain or off it has that name")
        elif chain[joint.leader].leader is not None:
            raise DiffkinError("bad_mimic", f'{where}, which itself follows "{chain[joint.leader].leader}"')
    for j, leader in enumerate(off_chain):
        if leader.name not in placed:
            raise DiffkinError(
                "bad_mimic",
                f'{source}: {path}.off_chain[{j}]: the off-chain leader "{leader.name}" leads no chain joint',
            )
    return variables


def read_chain(model: Mapping[str, Any], source: str, base_dir: str, keep: Mapping[str, str] | None) -> Chain:
    """The exact chain of a model object that diffkin's loader has accepted, with its chain
    joints and joint variables.

    Raises:
        DiffkinError: the loaders' codes for off-chain leaders and their followers
            (spec/vectors/invalid/off_chain.json); unknown_field for a kept path that names
            no number of the model.
    """
    numbers = Numbers(keep, source)
    degrees = model.get("angle_unit", "rad") == "deg"
    if "dh" in model:
        factors, joints, off_chain = _dh(model, numbers, degrees)
    elif "poe" in model:
        factors, joints, off_chain = _poe(model, numbers, degrees)
    else:
        factors, joints, off_chain = _urdf(model["urdf"], base_dir, numbers)
    variables = _variables(joints, off_chain, "dh" if "dh" in model else "poe" if "poe" in model else "urdf", source)
    if "base" in model:
        factors.insert(0, numbers.transform(model["base"], "base"))
    if "tool" in model:
        factors.append(numbers.transform(model["tool"], "tool"))
    numbers.check_all_used()
    return Chain(str(model.get("name", "")), _merge(factors), joints, variables, dict(numbers.symbols))


@dataclass(frozen=True)
class Axis:
    """A chain joint's world axis at q: direction z, a point o on it (None for a slide),
    pitch h; the column k of J (its joint variable's) and the multiplier it enters that
    column with."""

    column: int
    scale: se.Basic
    z: se.DenseMatrix
    o: se.DenseMatrix | None
    pitch: se.Basic


@dataclass
class Derivation:
    """The pose T(q) of a chain and its chain joints' world axes, in the joint variables q."""

    q: tuple[se.Symbol, ...]
    T: se.DenseMatrix
    axes: list[Axis]

    def jacobian(self, frame: str) -> se.DenseMatrix:
        """J_space, J_hybrid or J_body in order wv (spec/CONVENTIONS.md §4): the columns
        (z, o x z + h z) and (z, z x (p - o) + h z), (0, z) for a slide, one per joint
        variable k: its chain joint's twist, plus each follower's scaled by its multiplier
        (§6.5; an off-chain leader's column is its followers' alone); J_body is J_hybrid
        with both halves turned by R^T."""
        p = self.T[:3, 3]
        J = se.zeros(6, len(self.q))
        for axis in self.axes:
            if axis.o is None:
                twist = [se.Integer(0)] * 3 + list(axis.z)
            else:
                arm = axis.o.cross(axis.z) if frame == "space" else axis.z.cross(p - axis.o)
                twist = list(axis.z) + [arm[k] + axis.pitch * axis.z[k] for k in range(3)]
            for k in range(6):
                J[k, axis.column] = J[k, axis.column] + axis.scale * twist[k]
        if frame == "body":
            R_t = self.T[:3, :3].T
            w, v = R_t * J[:3, :], R_t * J[3:, :]
            J = se.DenseMatrix(
                6,
                len(self.q),
                [
                    *(w[i, j] for i in range(3) for j in range(w.cols)),
                    *(v[i, j] for i in range(3) for j in range(v.cols)),
                ],
            )
        return J


def derive(chain: Chain) -> Derivation:
    """T(q), the product of the chain's factors, and each chain joint's world axis, read off
    the frame before its motion. The joint variables q1 .. qn are the chain's variables k in
    their order (§6.5); a follower's value is multiplier * leader + offset."""
    q = tuple(se.Symbol(f"q{k + 1}") for k in range(len(chain.variables)))
    variable = {v.name: q[k] for k, v in enumerate(chain.variables)}
    column_of = {v.name: k for k, v in enumerate(chain.variables)}
    axes = []
    T = se.eye(4)
    for factor in chain.factors:
        if isinstance(factor, se.DenseMatrix):
            T = T * factor
            continue
        joint = chain.joints[factor.joint]
        if joint.leader is None:
            value, column, scale = variable[joint.name], column_of[joint.name], se.Integer(1)
        else:
            value = joint.multiplier * variable[joint.leader] + joint.offset
            column, scale = column_of[joint.leader], joint.multiplier
        R, origin = T[:3, :3], T[:3, 3]
        z = R * se.DenseMatrix(3, 1, list(factor.axis))
        o = None if factor.prismatic else R * se.DenseMatrix(3, 1, list(factor.point)) + origin
        axes.append(Axis(column, scale, z, o, factor.pitch))
        T = T * factor.matrix(value)
    return Derivation(q, T, axes)
