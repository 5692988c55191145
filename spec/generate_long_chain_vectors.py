"""Generate spec/vectors/long/long_chain.json: the exact pose of very long chains.

Run from the repository root, in any environment with mpmath (PyPI):

    .venv/bin/python spec/generate_long_chain_vectors.py

Each case is a chain of N identical modified DH rows (spec/CONVENTIONS.md section 6.2,
A = Rx(alpha) Tx(a) Rz(theta + q) Tz(d), all revolute, no base or tool) at a constant q
(q_i = the case's value for every i), so that T = A^N. A^N is taken by binary
exponentiation in mpmath at PRECISION significant digits, from the row's numbers exactly as
the IEEE doubles that a reader of the model gets (0.1 is 0.1000000000000000055511...), and
the joint value added to theta exactly, then rounded to doubles. Nothing comes from diffkin.

The script aborts without writing anything unless the pose taken again at CHECK_PRECISION
digits agrees to 1e-30, and unless, for the shortest chain, the product taken joint by joint
agrees with the binary power to 1e-30. The output is deterministic.

The file holds the description of each chain, not its rows: a case's "generate" entry
names the kind ("modified_dh_chain"), the number of joints and the one row; "q" is the rule
("constant", with its value). A test builds the chain, evaluates T at that q and compares
it with "T" to tolerance.T_abs; its rotation R must satisfy max |R^T R - I| <=
tolerance.rigid.
"""

import importlib.metadata
import json
import pathlib
import sys

import mpmath

SPEC = pathlib.Path(__file__).resolve().parent
OUTPUT = SPEC / "vectors" / "long" / "long_chain.json"
PRECISION = 40
CHECK_PRECISION = 60
JOINTS = (1000, 10000, 100000)
ROW = {"type": "revolute", "a": 0.1, "alpha": 0.3, "d": 0.05, "theta": 0.2}
CONSTANT_Q = (0.0, 0.01)
TOLERANCE = {"T_abs": 1e-9, "rigid": 1e-12}


def row_transform(q):
    """A = Rx(alpha) Tx(a) Rz(theta + q) Tz(d) at the working precision, as a 4x4 mpmath matrix."""
    a, alpha, d = (mpmath.mpf(ROW[key]) for key in ("a", "alpha", "d"))
    theta = mpmath.mpf(ROW["theta"]) + mpmath.mpf(q)
    ca, sa, ct, st = mpmath.cos(alpha), mpmath.sin(alpha), mpmath.cos(theta), mpmath.sin(theta)
    Rx = mpmath.matrix([[1, 0, 0, 0], [0, ca, -sa, 0], [0, sa, ca, 0], [0, 0, 0, 1]])
    Tx = mpmath.matrix([[1, 0, 0, a], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    Rz = mpmath.matrix([[ct, -st, 0, 0], [st, ct, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    Tz = mpmath.matrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, d], [0, 0, 0, 1]])
    return Rx * Tx * Rz * Tz


def power(A, n):
    """A^n by binary exponentiation."""
    result = mpmath.eye(4)
    while n:
        if n & 1:
            result = result * A
        A = A * A
        n >>= 1
    return result


def pose(joints, q, digits):
    with mpmath.workdps(digits):
        return power(row_transform(q), joints)


def largest_difference(A, B):
    return max(abs(A[r, c] - B[r, c]) for r in range(4) for c in range(4))


def main():
    mpmath.mp.dps = PRECISION
    cases = []
    for joints in JOINTS:
        for q in CONSTANT_Q:
            T = pose(joints, q, PRECISION)
            again = pose(joints, q, CHECK_PRECISION)
            with mpmath.workdps(CHECK_PRECISION):
                if largest_difference(T, again) > mpmath.mpf("1e-30"):
                    sys.exit(f"{joints} joints, q = {q}: {PRECISION} and {CHECK_PRECISION} digits disagree")
            if joints == min(JOINTS):
                with mpmath.workdps(PRECISION):
                    A, walked = row_transform(q), mpmath.eye(4)
                    for _ in range(joints):
                        walked = walked * A
                    if largest_difference(T, walked) > mpmath.mpf("1e-30"):
                        sys.exit(f"{joints} joints, q = {q}: the binary power and the product disagree")
            cases.append(
                {
                    "id": f"modified-dh-{joints}-q{q:g}",
                    "comment": f"{joints} identical modified DH rows at q_i = {q:g} for every joint",
                    "generate": {"kind": "modified_dh_chain", "joints": joints, "row": ROW},
                    "q": {"rule": "constant", "value": q},
                    "T": [[float(T[r, c]) for c in range(4)] for r in range(4)],
                }
            )
    document = {
        "schema": "diffkin-long-chain/1",
        "generator": "spec/generate_long_chain_vectors.py",
        "peers": {"mpmath": importlib.metadata.version("mpmath")},
        "description": "The exact pose of chains of 1 000 to 100 000 identical modified DH rows "
        "(A^N in mpmath at 40 digits, rounded to doubles), for the accuracy of long chains: "
        "T within T_abs of the stored pose, its rotation rigid to rigid.",
        "conventions": {
            "dh": "modified: A = Rx(alpha) Tx(a) Rz(theta + q) Tz(d) (CONVENTIONS.md 6.2)",
            "T": "row-major 4x4, metres",
        },
        "tolerance": TOLERANCE,
        "number_of_cases": len(cases),
        "cases": cases,
    }
    OUTPUT.parent.mkdir(parents=True, exist_ok=True)
    OUTPUT.write_text(json.dumps(document, indent=1) + "\n")
    print(f"wrote {OUTPUT.relative_to(SPEC.parent)}: {len(cases)} cases")


if __name__ == "__main__":
    main()
