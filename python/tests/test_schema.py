"""spec/model.schema.json accepts every model file and every vector model, and rejects the
structurally invalid cases of the invalid corpus."""

from __future__ import annotations

import json

import jsonschema
import pytest
from conftest import MODELS, SPEC

SCHEMA = json.loads((SPEC / "model.schema.json").read_text())
VALIDATOR = jsonschema.Draft202012Validator(SCHEMA)
STRUCTURAL = {
    "wrong_type",
    "missing_field",
    "unknown_field",
    "model_form",
    "empty_chain",
    "unknown_convention",
    "unknown_joint_type",
    "unknown_form",
    "unknown_angle_unit",
    "wrong_shape",
}


def test_schema_is_valid() -> None:
    jsonschema.Draft202012Validator.check_schema(SCHEMA)


@pytest.mark.parametrize("path", sorted(MODELS.glob("*.json")), ids=lambda p: p.name)
def test_model_files_validate(path) -> None:
    VALIDATOR.validate(json.loads(path.read_text()))


def test_vector_models_validate() -> None:
    for path in sorted((SPEC / "vectors").glob("*.json")):
        for group in json.loads(path.read_text())["groups"]:
            VALIDATOR.validate(group["model"])


def test_structurally_invalid_models_are_rejected() -> None:
    cases = [
        c for p in sorted((SPEC / "vectors" / "invalid").glob("*.json")) for c in json.loads(p.read_text())["cases"]
    ]
    # poe.joints must be as long as poe.screws: a relation between two arrays, checked by the
    # loaders, not by the schema.
    structural = [
        c
        for c in cases
        if c["expected_error"] in STRUCTURAL and isinstance(c.get("input"), dict) and c["id"] != "poe-joints-length"
    ]
    assert len(structural) >= 10
    for case in structural:
        assert not VALIDATOR.is_valid(case["input"]), case["id"]
