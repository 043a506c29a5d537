"""Method and ablation parsing: names, knob aliases, value types, and the error messages."""

from __future__ import annotations

import pytest

from pyroneld.config import TrackerConfig
from pyroneld.methods import MethodError, all_methods, parse_ablation, parse_methods


def test_methods_keep_the_given_order_and_drop_duplicates() -> None:
    specs = parse_methods("roneldv2, Original,roneld,roneldv2")
    assert [(s.label, s.preset) for s in specs] == [
        ("roneldv2", "roneldv2"),
        ("original", None),
        ("roneld", "roneld"),
    ]


@pytest.mark.parametrize(
    ("text", "field", "values"),
    [
        ("alpha=0.25,0.5,0.75,1", "alpha", [0.25, 0.5, 0.75, 1.0]),
        ("match_sigma=0,1,2,3", "match_sigma", [0.0, 1.0, 2.0, 3.0]),
        ("merge=off,on", "use_merge", [False, True]),
        ("use_variance=false,TRUE", "use_variance", [False, True]),
        ("cache_capacity=4,8", "cache_capacity", [4, 8]),
        ("weighting=linear,ewma", "weighting", ["linear", "ewma"]),
    ],
)
def test_ablations_vary_one_roneldv2_knob(text: str, field: str, values: list[object]) -> None:
    specs = parse_ablation(text)
    knob, raw = text.split("=")
    assert [s.label for s in specs] == [f"roneldv2 {knob}={v}" for v in raw.split(",")]
    assert [s.knobs for s in specs] == [((field, v),) for v in values]
    for spec, value in zip(specs, values, strict=True):
        assert type(dict(spec.knobs)[field]) is type(value)
        assert spec.preset == "roneldv2" and spec.ablation == knob
        config = spec.make_runner().config  # the tracker really gets the knob
        assert config is not None and getattr(config, field) == value


def test_every_tracker_config_scalar_is_accepted() -> None:
    base = TrackerConfig.preset("roneldv2")
    for name, value in base.as_dict().items():
        if isinstance(value, bool | int | float | str):
            raw = "on" if value is True else "off" if value is False else str(value)
            assert parse_ablation(f"{name}={raw}")[0].knobs == ((name, value),), name


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("alpha", "expected KNOB=VALUE"),
        ("=1", "expected KNOB=VALUE"),
        ("alpha=", "expected KNOB=VALUE"),
        ("speed=1", "unknown knob 'speed'"),
        ("alpha=fast", "'fast' is not a number"),
        ("cache_capacity=2.5", "'2.5' is not a number (cache_capacity takes int)"),
        ("merge=2", "'2' is not a boolean"),
        ("alpha=0", "alpha=0.0 (valid: (0, 1])"),
        ("weighting=cubic", "weighting='cubic'"),
        ("ego_maps=1", "ego_maps cannot be ablated"),
    ],
)
def test_bad_ablations_say_what_is_wrong(text: str, message: str) -> None:
    with pytest.raises(MethodError) as caught:
        parse_ablation(text)
    assert message in str(caught.value)


def test_all_methods_append_ablations_without_repeating_a_label() -> None:
    specs = all_methods("original,roneldv2", ["merge=off", "merge=off,on"])
    assert [s.label for s in specs] == [
        "original",
        "roneldv2",
        "roneldv2 merge=off",
        "roneldv2 merge=on",
    ]
    with pytest.raises(MethodError, match="unknown method 'scnn'"):
        all_methods("scnn", [])
