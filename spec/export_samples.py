#!/usr/bin/env python3
"""Export sample robots as URDF with diffkin's Python package, for spec/check_exported_urdf.py.

    export_samples.py FOLDER

The samples: every built-in model, the model of every group of the vector files
spec/vectors/*.json, and the models of spec/vectors/export/names.json (names that need
escaping, a mimic joint, an off-chain leader). Each exported robot becomes FOLDER/NAME.urdf with
FOLDER/NAME.json: its variables and its pose T_w_e(q) from diffkin at q = 0 and at three
seeded random q. A robot with a screw joint has no URDF form: its export must be refused with
unsupported_joint, and it is not written. The same file read back by diffkin must be the same
robot (the same pose at every q, the same variable names).
"""

import json
import sys
from pathlib import Path

import diffkin as dk
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
VECTORS = ROOT / "spec" / "vectors"


def samples():
    """(label, robot) for every sample."""
    for name in dk.models():
        yield f"model-{name}", dk.load(name)
    for path in sorted(VECTORS.glob("*.json")):
        content = json.loads(path.read_text(encoding="utf-8"))
        for number, group in enumerate(content.get("groups", []), start=1):
            yield f"{path.stem}-{number}", dk.load_model(group["model"], str(path), VECTORS)
    names = json.loads((VECTORS / "export" / "names.json").read_text(encoding="utf-8"))
    for number, model in enumerate(names["models"], start=1):
        yield f"names-{number}", dk.load_model(model, "spec/vectors/export/names.json")


def configurations(robot, rng):
    """q = 0 and three random q, revolute joints in [-pi, pi), prismatic ones in [-0.5, 0.5) m."""
    prismatic = np.array([kind == "prismatic" for kind in robot.joint_types])
    draws = [
        np.where(prismatic, rng.uniform(-0.5, 0.5, robot.dof), rng.uniform(-np.pi, np.pi, robot.dof)) for _ in range(3)
    ]
    return [np.zeros(robot.dof)] + draws


def main(folder):
    out = Path(folder)
    out.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(2026)
    written = refused = 0
    for label, robot in samples():
        try:
            text = dk.to_urdf(robot)
        except dk.DiffkinError as error:
            if error.code != "unsupported_joint" or "screw" not in robot.joint_types + robot.chain_joint_types:
                raise
            refused += 1
            continue
        again = dk.load_urdf(text, tip="tool0", source=f"{label}.urdf")
        if again.joint_names != robot.joint_names:
            sys.exit(
                f"{label}: the exported URDF reads back with variables {again.joint_names}, not {robot.joint_names}"
            )
        cases = []
        for q in configurations(robot, rng):
            T = robot.fk(q)
            difference = float(np.max(np.abs(again.fk(q) - T)))
            if not difference <= 1e-9:
                sys.exit(f"{label}: the exported URDF reads back {difference:.3e} away at q = {q.tolist()}")
            cases.append({"q": q.tolist(), "T": T.tolist()})
        (out / f"{label}.urdf").write_text(text, encoding="utf-8")
        (out / f"{label}.json").write_text(
            json.dumps({"tip": "tool0", "variables": robot.joint_names, "cases": cases}), encoding="utf-8"
        )
        written += 1
    print(f"export_samples.py: {written} URDFs written to {out}, {refused} robots with screw joints refused")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
