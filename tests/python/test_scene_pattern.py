"""The pattern every scene follows: a frozen config with quick() and study() presets, a run
function, and a result that saves, reads back its own JSON and says in its figure which variant
it shows and why a quantity is undefined."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from dem_shapes.errors import InvalidParameterError
from dem_shapes.scenes import (
    CONFIGS,
    SCENES,
    JenikeConfig,
    Plate1Config,
    ReposeConfig,
    ReposeResult,
    repose,
)
from dem_shapes.scenes._combine import RESULTS


def _texts(fig):
    return "\n".join(t.get_text() for t in fig.texts)


@pytest.mark.parametrize("scene", sorted(CONFIGS))
def test_config_presets_are_frozen_and_round_trip(scene):
    cls = CONFIGS[scene]
    q, s = cls.quick(), cls.study()
    assert (q.variant, s.variant) == ("quick", "study")
    assert q.changed() == [] and s.changed() == []
    assert q.variant_note() == "quick variant"
    assert q != s and q.labels and s.labels
    with pytest.raises(dataclasses.FrozenInstanceError):
        q.labels = ("SQ(N4)",)  # type: ignore[misc]
    assert cls.from_dict(json.loads(json.dumps(q.to_dict()))) == q
    assert RESULTS[scene].CONFIG is cls and RESULTS[scene].SCENE == scene == cls.SCENE
    assert scene in SCENES
    # a field changed from its preset is named; the shapes run are not a change of variant
    name = next(
        f.name
        for f in dataclasses.fields(cls)
        if f.name not in cls.NOT_VARIANT and _other(getattr(q, f.name)) != getattr(q, f.name)
    )
    other = q.with_overrides(labels=["SQ(N4)"], **{name: _other(getattr(q, name))})
    assert other.changed() == [name]
    assert other.variant_note() == f"quick variant (changed: {name})"


def _other(v):
    if isinstance(v, bool):
        return not v
    if isinstance(v, int | float):
        return v * 2 + 1
    if isinstance(v, tuple):
        return v + v[:1]
    return v


def test_jenike_has_the_half_size_preset():
    h = JenikeConfig.half()
    assert h.variant == "half" and h.changed() == []
    assert h.diameter == 0.5 * JenikeConfig.study().diameter
    assert JenikeConfig.preset("half") == h
    with pytest.raises(InvalidParameterError) as e:
        ReposeConfig.preset("half")
    assert e.value.parameter == "variant"


def test_config_of_another_scene_is_refused():
    with pytest.raises(InvalidParameterError) as e:
        repose(JenikeConfig.quick())
    assert e.value.parameter == "config"


# Small runs of the single-particle scenes (seconds): each result saved and read back.
SMALL = {
    "impact": {"labels": ["SQ(N4)"]},
    "interlocking": {"labels": ["SQ(N4)"], "n_x0": 2, "max_settle_time": 0.02},
    "sliding": {"labels": ["SQ(N10)"], "speed": 0.05, "samples": 20},
    "plate1": {"labels": ["SQ(N10)"], "margin_deg": 1.0},
    "plate2": {"labels": ["SQ(N10)"], "frictions": [0.3], "margin_deg": 1.0},
}


@pytest.mark.parametrize("scene", sorted(SMALL))
def test_single_particle_results_read_back_their_own_json(scene, tmp_path):
    res = SCENES[scene](quick=True, progress=False, processes=1, **SMALL[scene])
    j, png = res.save(tmp_path)
    assert j.name == f"{scene}.json" and png.stat().st_size > 10_000
    back = RESULTS[scene].from_json(j)
    assert type(back) is type(res) and back.config == res.config
    assert back.wall_seconds == res.wall_seconds
    assert back.cases.keys() == res.cases.keys()
    for k, c in res.cases.items():
        b = back.cases[k]
        if isinstance(c, np.ndarray):
            np.testing.assert_array_equal(b, c, strict=True)
            continue
        for f in dataclasses.fields(c):
            got, want = getattr(b, f.name), getattr(c, f.name)
            np.testing.assert_array_equal(np.asarray(got), np.asarray(want), err_msg=f.name)
    assert "quick variant" in _texts(res.plot())
    assert res.table().count("\n") >= 1
    other = "impact" if scene != "impact" else "sliding"
    with pytest.raises(InvalidParameterError, match=f"expected '{other}'"):
        RESULTS[other].from_json(j)


def test_plate_figure_says_where_no_critical_angle_exists():
    res = SCENES["plate1"](quick=True, progress=False, processes=1, **SMALL["plate1"])
    c = res.cases[("SQ(N10)", 0.45)]
    stuck = dataclasses.replace(c, critical_angle_deg=math.nan, mode="none", moved=False)
    res.cases[("SQ(N4)", 0.45)] = stuck
    text = _texts(res.plot())
    assert "SQ(N4) at μ = 0.45: no critical angle" in text and "60°" in text
    assert "quick variant (changed: margin_deg)" in text
    assert Plate1Config.quick().margin_deg == 3.0


@pytest.fixture(scope="module")
def flat_spheres():
    """The quick repose with spheres and no rolling resistance: they roll flat."""
    return repose(labels=["sphere"], quick=True, progress=False)


def test_repose_figure_says_why_the_sphere_angle_is_undefined(flat_spheres, tmp_path):
    c = flat_spheres.cases["sphere"]
    assert math.isnan(c.angle_deg)
    assert "monolayer" in c.angle_undefined
    fig = flat_spheres.plot()
    text = _texts(fig)
    assert "sphere: angle of repose undefined: the" in text and "monolayer" in text
    assert text.splitlines()[0] == "quick variant"
    j, _ = flat_spheres.save(tmp_path)
    assert ReposeResult.from_json(j).cases["sphere"].angle_undefined == c.angle_undefined


def test_a_defined_angle_has_no_note(flat_spheres):
    c = dataclasses.replace(flat_spheres.cases["sphere"], angle_deg=20.0, angle_undefined="")
    res = ReposeResult({"sphere": c}, flat_spheres.config.with_overrides(dt=1e-6), 1.0)
    text = _texts(res.plot())
    assert "undefined" not in text
    assert text == "quick variant (changed: dt)"


@pytest.mark.parametrize("scene", sorted(CONFIGS))
def test_scene_configs_name_the_bad_field(scene):
    cls = CONFIGS[scene]
    for preset in (cls.quick(), cls.study()):
        preset.validate()  # every preset is valid
    with pytest.raises(InvalidParameterError) as e:
        cls.quick().with_overrides(no_such_field=1)
    assert e.value.parameter == "no_such_field" and "labels" in str(e.value)
    with pytest.raises(InvalidParameterError) as e:
        cls.quick().with_overrides(labels=["cube"]).validate()
    assert e.value.parameter == "label"


def test_bulk_config_errors_name_the_field_before_any_run():
    bad = {
        "outlet_radius": 20e-3,  # wider than the funnel's top
        "settle_time": -1.0,
        "discharge_time": 0.0,
        "drain_fraction": 1.0,
        "rolling": "sideways",
    }
    for name, value in bad.items():
        with pytest.raises(InvalidParameterError) as e:
            repose(ReposeConfig.quick(), progress=False, **{name: value})
        assert e.value.parameter == name, (name, str(e.value))
