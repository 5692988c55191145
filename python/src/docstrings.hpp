// Docstrings of the Python API. Conventions are defined once in spec/CONVENTIONS.md.
#pragma once

namespace doc {

inline constexpr const char* robot = R"(An immutable serial manipulator.

Build one with :func:`diffkin.load`, :meth:`Robot.from_dh` or :meth:`Robot.from_poe`.
Every description is compiled to the same canonical chain (spec/CONVENTIONS.md §6.3),
so every method works the same for DH and PoE robots.

A robot pickles (``pickle``, multiprocessing with any start method, joblib, Dask, Ray) as
the description it was built from: its model object, or its URDF text with the base and
tip links, and the steps after (base and tool, :meth:`to_poe`). Unpickling builds it again
by the same steps, so the copy is equal to the original and computes the same numbers;
``copy.copy`` and ``copy.deepcopy`` give such a copy too.

Two robots are equal (``==``) when they are the same model: the same name, the same joints
(types, pitches, names, limits and mimics), the same base and tool, and the same chain,
every joint frame, link frame and the end effector at home compared exactly. A robot equals
its copies, its unpickled copies and any robot built from the same description; a robot
described otherwise, such as a DH robot and its :meth:`to_poe`, is not equal even where it
moves the same: :func:`diffkin.equivalent` compares the motion of two robots to a
tolerance. Equal robots have equal hashes.)";

inline constexpr const char* from_dh = R"(A robot from Denavit-Hartenberg parameters.

Args:
    joints: a sequence of dicts ``{"type": "revolute" | "prismatic", "a", "alpha", "d",
        "theta"}`` (with optional ``"name"``, ``"limits"`` and ``"mimic"``, as in a model
        file, spec/CONVENTIONS.md §8), or an (n, 4) array of rows ``(a, alpha, d, theta)``
        of revolute joints.
    convention: ``"standard"`` (A = Rz Tz Tx Rx) or ``"modified"`` (Craig, A = Rx Tx Rz Tz);
        spec/CONVENTIONS.md §6.2.
    base, tool: optional 4x4 rigid transforms; T = base A_1 ... A_n tool.
    angle_unit: ``"rad"`` or ``"deg"`` for alpha and theta, and the limits and mimic
        offsets of revolute joints (q is always in radians).
    name: the robot's name.
    off_chain: the off-chain leaders (spec/CONVENTIONS.md §6.5), dicts ``{"name", "type":
        "revolute" | "prismatic", "limits"}`` (limits optional) that a joint's
        ``"mimic": {"joint": name}`` may name; each becomes a joint variable.

Raises:
    DiffkinError: with the field path, e.g. ``dh.joints[2].alpha``, and a code of
        spec/CONVENTIONS.md §9 (non_finite, unknown_joint_type, unknown_convention,
        not_rigid, missing_field, wrong_type, empty_chain, duplicate_name, bad_limits,
        bad_mimic).)";

inline constexpr const char* from_poe = R"(A robot from product-of-exponentials screws.

Args:
    screws: (n, 6) array, one screw per row in order (omega, v). omega unit: revolute
        (pitch omega.v = 0) or screw joint; omega = 0 with unit v: prismatic.
    M: (4, 4) home pose of the end effector.
    form: ``"space"`` (T = e^[S1]q1 ... e^[Sn]qn M) or ``"body"`` (T = M e^[B1]q1 ... e^[Bn]qn).
    base, tool: optional 4x4 rigid transforms; T = base T_poe tool.
    name: the robot's name.
    joints: one dict per screw with optional ``"name"``, ``"limits"`` and ``"mimic"``
        (``poe.joints`` of a model file, spec/CONVENTIONS.md §8), in radians and metres.
    off_chain: the off-chain leaders (spec/CONVENTIONS.md §6.5), dicts ``{"name", "type":
        "revolute" | "prismatic", "limits"}`` (limits optional) that a mimic may name.

Raises:
    DiffkinError: bad_screw_axis, bad_prismatic_axis, not_rigid, non_finite, wrong_shape,
        unknown_form, naming the screw, e.g. ``poe.screws[1]``; duplicate_name, bad_limits,
        bad_mimic, unknown_joint_type for the joints and off-chain leaders.)";

inline constexpr const char* fk = R"(The end-effector pose T_w_e(q).

Args:
    q: (n,) joint values in radians (metres for prismatic joints), or (N, n) for a batch.
    out: optional array for the result, of the shape and type it returns; it is written
        and returned. Repeated large batches then reuse one array instead of a new one
        that the system must clear page by page at each call.

Returns:
    (4, 4) float64, or (N, 4, 4) for a batch.

Raises:
    DiffkinError: q_shape for a wrong shape, non_finite for NaN or inf in q,
        out_of_range for a joint value beyond 1e100, wrong_type for booleans, strings,
        complex numbers, None or masked entries in q (integer and byte-swapped arrays
        are read as their values); for out, wrong_type (not a writeable C-contiguous
        native-endian float64 array, or one that shares memory with q) and wrong_shape.)";

inline constexpr const char* frames = R"(The base and the n link frames in world coordinates.

For DH robots these are the DH frames, frames[i] = base A_1 ... A_i; for PoE robots the
joint frames (spec/CONVENTIONS.md §6.6).

Args:
    q: (n,) or (N, n) joint values.

Returns:
    (n + 1, 4, 4) float64, or (N, n + 1, 4, 4) for a batch.)";

inline constexpr const char* jacobian = R"(The 6 x n geometric Jacobian at q.

Args:
    q: (n,) joint values in radians (metres for prismatic joints), or (N, n) for a batch.
    frame: ``"space"`` (Js: [V_s] = Tdot T^-1), ``"body"`` (Jb = Ad(T^-1) Js) or
        ``"hybrid"`` (omega and the velocity of the end-effector origin, both in world
        coordinates; the classical DH z x (o_n - o_j) form). spec/CONVENTIONS.md §4 has
        the definitions and a table of the equivalent peer calls.
    order: ``"wv"`` for rows (omega, v) or ``"vw"`` for rows (v, omega), the order of
        Pinocchio, roboticstoolbox and KDL.
    link: instead of the end effector, the Jacobian of a link frame or named frame
        (a name of ``link_names`` or ``named_frames``, or an index of ``link_names``;
        spec/CONVENTIONS.md §6.7): only the joints before it move it.
    offset: with ``link``, a point (3,) fixed on that frame, in its coordinates, or a
        frame (4, 4) fixed on it, T_link_frame.
    out: optional array for the result, of the shape and type it returns; it is written
        and returned. Repeated large batches then reuse one array instead of a new one
        that the system must clear page by page at each call.

Returns:
    (6, n) float64, or (N, 6, n) for a batch; columns per radian (per metre for
    prismatic joints).

Raises:
    DiffkinError: q_shape, non_finite, unknown_frame, unknown_order; not_in_chain,
        out_of_range, wrong_type, wrong_shape, non_finite, not_rigid for link and offset;
        for out, wrong_type (not a writeable C-contiguous float64 array, or one that
        shares memory with q) and wrong_shape.)";

inline constexpr const char* jacobians = R"(The Jacobians of many frames on links at q, from one walk of the chain.

Whole-body control, collision avoidance and visual servoing need the Jacobian of every link
or of points on them: this gives all of them at once (spec/CONVENTIONS.md §6.7).

Args:
    q: (n,) joint values, or (N, n) for a batch.
    frame: ``"space"``, ``"body"`` or ``"hybrid"``, as in ``jacobian``, each frame's
        own: ``"hybrid"`` is the velocity of that frame's origin, ``"body"`` in its axes.
    order: ``"wv"`` or ``"vw"``.
    links: the frames, each a name of ``link_names`` or ``named_frames`` or an index of
        ``link_names``; None (the default) for the link frames 1..chain_size, the order
        of ``link_names[1:]``.
    offsets: with ``links``, one entry per link: None, a point (3,) fixed on it (in its
        coordinates) or a frame (4, 4) fixed on it.
    poses: also return the frames' poses.
    out: optional array for the Jacobians (a tuple (T, J) of arrays with poses=True), of
        the shapes returned.

Returns:
    (count, 6, n), or (N, count, 6, n) for a batch; with poses=True a tuple (T, J) with T
    (count, 4, 4) or (N, count, 4, 4).

Raises:
    DiffkinError: q_shape, non_finite, unknown_frame, unknown_order; not_in_chain (a name
        the robot lacks; the message lists its names), out_of_range (an index outside
        0..chain_size), wrong_type, wrong_shape (an offset that is neither (3,) nor
        (4, 4), or offsets of another length than links), non_finite, not_rigid.)";

inline constexpr const char* fk_jacobian = R"(The pose and the Jacobian at q from one evaluation: (T, J).

Args:
    q: (n,) joint values, or (N, n) for a batch.
    frame, order, link, offset: as in ``jacobian``; T is the pose of the same frame (the
        end effector unless ``link`` is given).
    out: optional tuple (T, J) of arrays of the shapes returned.

Returns:
    (T, J): (4, 4) and (6, n), or (N, 4, 4) and (N, 6, n) for a batch.

Raises:
    DiffkinError: as ``jacobian``.)";

inline constexpr const char* screws = R"(The screws at home, (n, 6) rows (omega, v).

Args:
    form: ``"space"`` (in the base frame) or ``"body"`` (in the home end-effector frame,
        before the tool).)";

inline constexpr const char* home = "The home pose M of the PoE form, (4, 4): T(0) = base M tool.";

inline constexpr const char* to_poe = R"(The same robot described by PoE screws in ``form`` ("space" or "body"),
with the same base and tool.)";

inline constexpr const char* getstate =
    R"(The pickled state: ``("diffkin-robot/1", description)``, the description a JSON text
of what the robot was built from (a model object, or a URDF's text and links, and the
steps after).)";

inline constexpr const char* eq = R"(Whether ``other`` is the same model (see :class:`Robot`).)";

}  // namespace doc
