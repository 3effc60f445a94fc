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
    # C4 is the only yellow cube, wherever it is
    a = reg.get_re("human_0", planner_state({"C4": "area_black"}), [], {"?0": "C4"}, "C4")
    assert a.success and a.cost == 2.0
    assert a.sparqlResult == ["?0 isA Cube", "?0 hasColor yellow"]
    assert a.result == ["C4 isA Cube", "C4 hasColor yellow"]
    assert a.ambiguous == [] and a.text == "the yellow cube"
    # C12 planned next to C7 (white, digit 1, black area), painted white with a 1: C7 becomes
    # unreferable
    state = planner_state({"C7": "area_black", "C12": "area_black"})
    state.types["Cube"] += ["hasColor", "hasDigit"]
    state.hasColor = {"C7": ["white"], "C12": ["white"]}
    state.hasDigit = {"C7": ["one"], "C12": ["one"]}
    a = reg.get_re("human_0", state, [], {}, "C7")
    assert not a.success and a.ambiguous == ["C12"]
    # with a context: the human looks at the black area, where C12 joins C6 (both blue)
    a = reg.get_re(
        "human_0", planner_state({"C12": "area_black"}), [("?0", "isInArea", "area_black")], {"?0": "C6"}, "C6"
    )
    assert a.success and a.text == "the blue cube with the digit 1"
    assert "isInArea" not in " ".join(a.sparqlResult)
    assert kb.agent("human_0").version == before, "nothing written"
    reg.cleanup()


def test_get_res_batches_targets(address):
    reg = REGHandler(address)
    answers = reg.get_res("human_0", None, [], ["C4", "C3"])
    assert [a.success for a in answers] == [True, True]


def test_get_res_states_weighs_many_planned_states_at_once(kb, address):
    reg = REGHandler(address)
    before = kb.agent("human_0").version
    together = planner_state({"C7": "area_black", "C12": "area_black"})
    together.types["Cube"] += ["hasColor", "hasDigit"]
    together.hasColor = {"C7": ["white"], "C12": ["white"]}
    together.hasDigit = {"C7": ["one"], "C12": ["one"]}
    apart = planner_state({"C7": "area_black", "C12": "area_white"})
    states = [apart, together, None]
    answers = reg.get_res_states("human_0", states, [], ["C7", "C4"])
    assert len(answers) == 3
    for state, got in zip(states, answers):
        assert [(a.success, a.cost, a.text) for a in got] == [
            (a.success, a.cost, a.text) for a in reg.get_res("human_0", state, [], ["C7", "C4"])
        ]
    assert answers[0][0].success and not answers[1][0].success
    assert answers[1][0].ambiguous == ["C12"]
    # one list of targets per state, and brief answers: verdicts and costs only
    brief = reg.get_res_states("human_0", states, [], [["C7"], ["C7"], ["C4", "C7"]], brief=True)
    assert [len(b) for b in brief] == [1, 1, 2]
    assert brief[1][0].ambiguous == ["C12"] and brief[1][0].sparqlResult == [] and brief[1][0].text == ""
    assert brief[0][0].cost == answers[0][0].cost
    with pytest.raises(ValueError):
        reg.get_res_states("human_0", states, [], [["C7"]])
    assert kb.agent("human_0").version == before, "nothing written"
