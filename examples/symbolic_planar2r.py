"""The lesson's planar 2R, symbolically: its Section 7 Jacobian with the link lengths kept as
symbols, checked against the closed form, its LaTeX, and generated C for it.

    .venv/bin/python examples/symbolic_planar2r.py
"""

import diffkin.symbolic as ds
import sympy as sp  # type: ignore[import-untyped]
from diffkin.symbolic.codegen import generate

arm = ds.load("planar2r", keep={"l1": "dh.joints[0].a", "l2": "dh.joints[1].a"})
l1, l2 = arm.parameters["l1"], arm.parameters["l2"]
q1, q2 = arm.q

J_hybrid = arm.jacobian("hybrid", simplify=True)
J_planar = J_hybrid[[2, 3, 4], :]  # rows omega_z, v_x, v_y
lesson = sp.Matrix(
    [
        [1, 1],
        [-l1 * sp.sin(q1) - l2 * sp.sin(q1 + q2), -l2 * sp.sin(q1 + q2)],
        [l1 * sp.cos(q1) + l2 * sp.cos(q1 + q2), l2 * sp.cos(q1 + q2)],
    ]
)
assert sp.simplify(J_planar - lesson) == sp.zeros(3, 2), J_planar

print(arm.latex("hybrid", simplify=True))
code = generate(arm, "c", frame="hybrid", name="planar2r")
assert "void planar2r_jacobian_hybrid(const double q[2], double l1, double l2, double J[12])" in code
print(code)
