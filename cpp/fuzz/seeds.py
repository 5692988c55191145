#!/usr/bin/env python3
"""Writes the seed corpora of the fuzzers (cpp/fuzz, python/fuzz, and the Java FuzzTest reads
the same files itself): one folder per reader under OUT (default build/fuzz/seeds), one
file per seed.

    model/    model texts: every 'input' of spec/vectors/invalid (strings as they are,
              objects as JSON), models/*.json, and the model of every group of spec/vectors
    urdf/     every 'urdf' text of spec/vectors/invalid and every URDF under models/ and spec/
    request/  conformance requests: spec/vectors/requests, and a request for every model seed
              that is an object (with the 'q' or 'q_text' of its case when it has one, else
              q = 0 and q_i = 0.1 (i + 1)), one of them with frames

Standard library only. Paths in the seeds are relative to the repository root, where the
fuzzers run.
"""

import argparse
import hashlib
import json
import pathlib
import re

ROOT = pathlib.Path(__file__).resolve().parents[2]


def dof(model):
    """The number of joint variables of a model object, or None when it cannot be told."""
    try:
        if "dh" in model:
            joints = model["dh"]["joints"]
        elif "poe" in model:
            joints = model["poe"].get("joints") or [{} for _ in model["poe"]["screws"]]
        else:
            return None
        return sum(1 for joint in joints if not (isinstance(joint, dict) and "mimic" in joint))
    except (KeyError, TypeError, AttributeError):
        return None


def request(model, qs, frames=None):
    text = '{"model": ' + json.dumps(model) + ', "q": ' + qs
    if frames is not None:
        text += ', "frames": ' + json.dumps(frames)
    return text + "}"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out", nargs="?", default=str(ROOT / "build" / "fuzz" / "seeds"))
    out = pathlib.Path(parser.parse_args().out)
    seeds = {"model": {}, "urdf": {}, "request": {}}

    def add(target, name, text):
        data = text.encode("utf-8", "surrogatepass")
        name = re.sub(r"[^A-Za-z0-9._-]", "_", name)
        seeds[target][f"{name}-{hashlib.sha1(data).hexdigest()[:8]}"] = data

    models = []  # (name, model object, q rows as JSON text or None)
    for path in sorted((ROOT / "spec" / "vectors" / "invalid").glob("*.json")):
        for case in json.loads(path.read_text(encoding="utf-8"))["cases"]:
            name = f"{path.stem}-{case['id']}"
            if "input" in case:
                text = case["input"] if isinstance(case["input"], str) else json.dumps(case["input"])
                add("model", name, text)
                if isinstance(case["input"], dict):
                    qs = case.get("q_text") or (json.dumps(case["q"]) if "q" in case else None)
                    if qs is not None and not qs.lstrip().startswith("[["):
                        qs = "[" + qs + "]"
                    models.append((name, case["input"], qs))
            if "urdf" in case:
                add("urdf", name, case["urdf"])
    for path in sorted((ROOT / "models").glob("*.json")):
        text = path.read_text(encoding="utf-8")
        add("model", f"models-{path.stem}", text)
        models.append((f"models-{path.stem}", json.loads(text), None))
    for path in sorted((ROOT / "spec" / "vectors").glob("*.json")):
        for g, group in enumerate(json.loads(path.read_text(encoding="utf-8")).get("groups", [])):
            model = dict(group["model"])
            if "urdf" in model:  # the fuzzers run in the repository root
                model["urdf"] = dict(model["urdf"], path=str((path.parent / model["urdf"]["path"]).relative_to(ROOT)))
            add("model", f"vectors-{path.stem}-{g}", json.dumps(model))
            qs = [case["q"] for case in group.get("cases", [])[:2] if "q" in case]
            models.append((f"vectors-{path.stem}-{g}", model, json.dumps(qs) if qs else None))
    for path in sorted(list((ROOT / "models").rglob("*.urdf")) + list((ROOT / "spec").rglob("*.urdf"))):
        add("urdf", f"file-{path.stem}", path.read_text(encoding="utf-8"))

    for path in sorted((ROOT / "spec" / "vectors" / "requests").glob("*.json")):
        for case in json.loads(path.read_text(encoding="utf-8"))["cases"]:
            add("request", f"{path.stem}-{case['id']}", case["request"])
    for k, (name, model, qs) in enumerate(models):
        n = dof(model)
        if qs is None:
            if n is None:
                qs = "[[0]]"
            else:
                qs = json.dumps([[0.0] * n, [round(0.1 * (i + 1), 12) for i in range(n)]])
        add("request", name, request(model, qs))
        if k == 0 or name.startswith("models-"):
            add("request", name + "-frames", request(model, qs, [{"link": 1}, {"link": 0, "point": [0, 0, 0.1]}]))

    for target, files in seeds.items():
        folder = out / target
        folder.mkdir(parents=True, exist_ok=True)
        for old in folder.iterdir():
            if old.is_file() and old.name not in files:
                old.unlink()
        for name, data in files.items():
            (folder / name).write_bytes(data)
        print(f"{folder}: {len(files)} seeds")


if __name__ == "__main__":
    main()
