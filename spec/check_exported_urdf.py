#!/usr/bin/env python3
"""Check URDF files that diffkin exported, with tools from outside diffkin.

    check_exported_urdf.py FOLDER [FOLDER ...]

Every FOLDER/NAME.urdf comes with FOLDER/NAME.json, written by the language that exported it:

    {"tip": "tool0", "variables": [joint names, the entries of q],
     "cases": [{"q": [...], "T": 4x4 row-major}, ...]}

where T is that language's pose of the robot it exported, T_w_e(q). Each file must pass
urdfdom's check_urdf (Debian's liburdfdom-tools), load in Pinocchio with its mimic joints
(buildModelFromUrdf(..., mimic=True)), and give in Pinocchio the pose of its link `tip`
relative to its root link within 1e-9 of T at every q: the root is base_link, the world
frame of the exported robot (spec/CONVENTIONS.md section 8). Exits 1 naming every file that
fails, 2 when a tool is missing; prints one line per file checked.
"""

import json
import shutil
import subprocess
import sys
from pathlib import Path

TOLERANCE = 1e-9


def pinocchio_pose(pin, model, data, variables, q, tip):
    """Pinocchio's T_root_tip with the named joints at q and every other joint at zero; a
    continuous joint (two entries: cos, sin) at the angle given."""
    import numpy as np

    q_full = pin.neutral(model)
    for name, value in zip(variables, q):
        if not model.existJointName(name):
            raise ValueError(f"joint {name!r} is not a joint of Pinocchio's model")
        joint = model.joints[model.getJointId(name)]
        if joint.nq == 2:
            q_full[joint.idx_q : joint.idx_q + 2] = (np.cos(value), np.sin(value))
        elif joint.nq == 1:
            q_full[joint.idx_q] = value
        else:
            raise ValueError(f"joint {name!r} has {joint.nq} entries in Pinocchio's q, not an entry of q there")
    pin.framesForwardKinematics(model, data, q_full)
    return data.oMf[model.getFrameId(tip)].homogeneous


def check_file(pin, urdf, expected):
    """The problems with one exported file, as strings (none when it passes)."""
    import numpy as np

    checked = subprocess.run(["check_urdf", str(urdf)], capture_output=True, text=True)
    if checked.returncode != 0:
        return [f"check_urdf exits {checked.returncode}: {(checked.stderr or checked.stdout).strip()[:400]}"]
    try:
        model = pin.buildModelFromUrdf(str(urdf), mimic=True)
    except Exception as error:  # Pinocchio raises several types; any is a refusal
        return [f"Pinocchio refuses it: {error}"]
    if not model.existFrame(expected["tip"]):
        return [f"Pinocchio's model has no frame {expected['tip']!r}"]
    data = model.createData()
    problems = []
    for number, entry in enumerate(expected["cases"]):
        try:
            T = pinocchio_pose(pin, model, data, expected["variables"], entry["q"], expected["tip"])
        except ValueError as error:
            return [str(error)]
        difference = float(np.max(np.abs(T - np.asarray(entry["T"]))))
        if not difference <= TOLERANCE:
            problems.append(f"case {number} (q = {entry['q']}): Pinocchio's pose differs by {difference:.3e}")
    return problems


def main(folders):
    if not folders:
        sys.exit(__doc__)
    if shutil.which("check_urdf") is None:
        print(
            "check_exported_urdf.py: check_urdf not found (Debian's liburdfdom-tools; scripts/setup export)",
            file=sys.stderr,
        )
        return 2
    try:
        import pinocchio as pin
    except ImportError:
        print(
            "check_exported_urdf.py: Pinocchio not importable (scripts/setup export makes .venv-pin)", file=sys.stderr
        )
        return 2
    failed, count = [], 0
    for folder in folders:
        files = sorted(Path(folder).glob("*.urdf"))
        if not files:
            failed.append(f"{folder}: no exported URDF files")
        for urdf in files:
            count += 1
            sidecar = urdf.with_suffix(".json")
            if not sidecar.is_file():
                failed.append(f"{urdf}: no {sidecar.name} beside it")
                continue
            problems = check_file(pin, urdf, json.loads(sidecar.read_text(encoding="utf-8")))
            print(f"{urdf}: {'ok' if not problems else 'FAILED'}")
            failed += [f"{urdf}: {problem}" for problem in problems]
    for line in failed:
        print(line, file=sys.stderr)
    print(f"check_exported_urdf.py: {count} files, {len(failed)} problems")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
