"""FK and the three Jacobians of a built-in robot.

    python examples/demo.py [MODEL] [q_1 ... q_n]

MODEL is a built-in model's name (default puma560; ``diffkin.models()`` lists them), a
model file or a URDF; q in radians (default: a fixed configuration). Prints T, J_space, J_body and J_hybrid, rows (omega, v), and checks
their exact relations (spec/CONVENTIONS.md §4).
"""

from __future__ import annotations

import sys

import diffkin as dk
import numpy as np


def main(argv: list[str]) -> int:
    try:
        robot = dk.load(argv[0] if argv else "puma560")
        q = np.array([float(x) for x in argv[1:]]) if len(argv) > 1 else np.linspace(0.2, -0.6, robot.dof)
        T = robot.fk(q)
        jacobians = {frame: robot.jacobian(q, frame) for frame in ("space", "body", "hybrid")}
    except (dk.DiffkinError, ValueError) as error:
        print(f"demo: {error}", file=sys.stderr)
        return 1
    np.set_printoptions(precision=4, suppress=True, linewidth=120)
    print(f"{robot.name} ({robot.dof} joints: {', '.join(robot.joint_types)}), q = {q} rad\n")
    print(f"T_w_e(q) =\n{T}\n")
    for frame, J in jacobians.items():
        print(f"J_{frame} (rows omega_x omega_y omega_z v_x v_y v_z) =\n{J}\n")
    shift = np.eye(6)
    shift[3:, :3] = -dk.so3.hat(T[:3, 3])
    checks = {
        "J_body = Ad(T^-1) J_space": np.abs(
            jacobians["body"] - dk.se3.adjoint(dk.se3.inverse(T)) @ jacobians["space"]
        ).max(),
        "J_hybrid = [[I, 0], [-[p], I]] J_space": np.abs(jacobians["hybrid"] - shift @ jacobians["space"]).max(),
    }
    for relation, difference in checks.items():
        print(f"{relation}: max error {difference:.1e}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
