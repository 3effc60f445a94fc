"""The HATP/EHDA drop-in: planned states as overlays, the seed's answer fields."""

from types import SimpleNamespace

import pytest

from kbreg import REGHandler, state_overlay


def planner_state(areas):
    """A HATP/EHDA-style state: the planner manages `isInArea` of the cubes."""
    return SimpleNamespace(
        types={"Cube": ["isInArea"]},
        individuals={"Cube": sorted(areas)},
        isInArea={c: [a] for c, a in areas.items()},
    )


def test_state_becomes_replace_values():
    changes = state_overlay(planner_state({"C1": "area_black", "C2": "area_red"}))
    assert [(c.replace.subject, c.replace.predicate, [v.entity for v in c.replace.values]) for c in changes] == [
        ("C1", "isInArea", ["area_black"]),
        ("C2", "isInArea", ["area_red"]),
    ]
    # without `individuals`, the subjects of the relation; single values are accepted
    bare = SimpleNamespace(types={"Cube": ["isInArea"]}, isInArea={"C3": "area_white"})
    assert [c.replace.subject for c in state_overlay(bare)] == ["C3"]
    with pytest.raises(TypeError):
        state_overlay(SimpleNamespace(types={"Cube": ["isOnTopOf"]}))


def test_get_re_on_a_planned_state(kb, address):
    reg = REGHandler(address, soft_difference_cost=0)
    before = kb.agent("human_0").version
    # C12 (yellow) is alone in its colour: one relation besides its type
    a = reg.get_re("human_0", planner_state({"C12": "area_black"}), [], {"?0": "C12"}, "C12")
    assert a.success and a.cost == 2.0
    assert a.sparqlResult == ["?0 isA Cube", "?0 hasColor yellow"]
    assert a.result == ["C12 isA Cube", "C12 hasColor yellow"]
    assert a.ambiguous == [] and a.text == "the yellow cube"
    # C7 (red, no digit, black area) and C12 painted red in the same area: the planned state
    # makes C7 unreferable
    state = planner_state({"C7": "area_black", "C12": "area_black"})
    state.types["Cube"].append("hasColor")
    state.hasColor = {"C7": ["red"], "C12": ["red"]}
    a = reg.get_re("human_0", state, [], {}, "C7")
    assert not a.success and a.ambiguous == ["C12"]
    # with a context: the human looks at the black area
    a = reg.get_re("human_0", planner_state({"C12": "area_black"}), [("?0", "isInArea", "area_black")], {"?0": "C9"}, "C9")
    assert a.success and "isInArea" not in " ".join(a.sparqlResult)
    assert kb.agent("human_0").version == before, "nothing written"
    reg.cleanup()


def test_get_res_batches_targets(address):
    reg = REGHandler(address)
    answers = reg.get_res("human_0", None, [], ["C12", "C3"])
    assert [a.success for a in answers] == [True, True]
