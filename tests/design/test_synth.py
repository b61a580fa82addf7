"""The design generator: every design loads and validates, joints are real contacts, same seed, same bytes."""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robarch.design import load_design
from robarch.design.contacts import all_contacts
from robarch.design.synth import KINDS, MAX_SIZE, MIN_SIZE, SynthDesign, design_name, synthesize
from robarch.geometry import robot_for_design


def _load(d: SynthDesign, folder: Path):
    for name, text in d.files().items():
        (folder / name).write_text(text)
    return load_design(folder / f"{d.name}.json")


def _check(d: SynthDesign, folder: Path) -> None:
    design = _load(d, folder)  # the loader checks schema, joints as contacts, no other pair touching, the order
    assert design.warnings == ()
    assert design.name == design_name(d.kind, d.size, d.seed)
    ids = [b.id for b in design.beams]
    contacts = set(all_contacts(design.beams))
    joined = {tuple(sorted(j.key, key=ids.index)) for j in design.joints}
    assert contacts == joined  # every joint a contact, every contact a joint
    assert design.assembly_order is not None and list(design.assembly_order) == ids
    assert {b.method for b in design.beams} <= {"ground_connection", "clamped", "screwed"}
    for b in design.beams:
        if b.method == "clamped":
            assert design.joints_into(b.id) and all(j.clamp_type in ("CL3", "CL3M") for j in design.joints_into(b.id))
    # the pickup station and the structure lie within the robot's gantry travel
    model = robot_for_design(design)
    names = list(model.joint_names)
    gx, gy = names.index("gantry_x"), names.index("gantry_y")
    pick = design.pickup_station.origin
    assert model.lower[gx] <= pick[0] <= model.upper[gx] and model.lower[gy] <= pick[1] <= model.upper[gy]
    for b in design.beams:
        for p in (b.start, b.end):
            assert model.lower[gx] < p[0] < model.upper[gx] and model.lower[gy] < p[1] < model.upper[gy]
    assert (d.urdf is None) == ("builtin" in d.document["robot"])


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(kind=st.sampled_from(KINDS), size=st.integers(MIN_SIZE, 70), seed=st.integers(0, 10_000))
def test_every_generated_design_loads_and_validates(kind, size, seed):
    d = synthesize(kind, size, seed)
    with tempfile.TemporaryDirectory() as tmp:
        _check(d, Path(tmp))


@pytest.mark.parametrize("kind", KINDS)
def test_large_designs_load(kind, tmp_path):
    d = synthesize(kind, 200, 0)
    assert 150 <= d.beam_count <= 230
    _check(d, tmp_path)


@settings(max_examples=15, deadline=None)
@given(kind=st.sampled_from(KINDS), size=st.integers(MIN_SIZE, 60), seed=st.integers(0, 10_000))
def test_same_seed_same_bytes(kind, size, seed):
    a, b = synthesize(kind, size, seed), synthesize(kind, size, seed)
    assert a.files() == b.files()
    json.loads(a.design_text())


def test_seeds_and_kinds_differ():
    texts = {synthesize(k, 20, s).design_text() for k in KINDS for s in (0, 1)}
    assert len(texts) == 2 * len(KINDS)


def test_small_cells_use_the_builtin_robot_and_large_ones_their_own():
    assert synthesize("portal", 10, 0).urdf is None
    big = synthesize("portal", 200, 0)
    assert big.urdf is not None and big.document["robot"] == {"urdf": f"{big.name}.urdf"}


def test_bad_arguments():
    with pytest.raises(ValueError, match="expected a kind"):
        synthesize("dome", 10, 0)
    with pytest.raises(ValueError, match="expected a size"):
        synthesize("wall", MAX_SIZE + 1, 0)
