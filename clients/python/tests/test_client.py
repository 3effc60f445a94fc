"""The friendly client against a server started on the bundled sorting scene."""

import json
import pathlib

import pytest

from kbreg import (
    AlreadyExists,
    FailedPrecondition,
    InvalidArgument,
    Literal,
    NotFound,
    add,
    place,
    remove,
    replace,
)

ROOT = pathlib.Path(__file__).resolve().parents[3]


def test_bundled_agents(kb):
    names = [a.name for a in kb.agents()]
    assert "robot" in names and "human_0" in names
    assert kb.agent("human_0").asserted_facts > 0


def test_refer_returns_plain_objects(kb):
    e = kb.refer("human_0", "C4")
    assert e.success and e.cost == 2.0
    assert e.text == "the yellow cube"
    assert [str(t) for t in e.triples] == ["?0 isA Cube", "?0 hasColor yellow"]
    assert [t.concrete() for t in e.triples] == ["C4 isA Cube", "C4 hasColor yellow"]
    assert e.relations == 2 and e.version == kb.agent("human_0").version


def test_overlay_is_a_planned_state_never_written(kb):
    before = kb.agent("human_0").version
    twin = [add("C13", "isA", "Cube"), add("C13", "hasColor", "yellow"), add("C13", "isInArea", "area_white")]
    e = kb.refer("human_0", "C4", overlay=twin)
    assert not e.success and e.distractors == ["C13"]
    e = kb.refer("human_0", "C4", overlay=twin + [replace("C4", "isInArea", ["area_black"])])
    assert e.success and e.text == "the yellow cube in the black area"
    assert kb.agent("human_0").version == before
    assert kb.refer("human_0", "C4").text == "the yellow cube"
    # a dict is a shorthand for replace-values: C4 painted white with a 1, next to C7
    e = kb.refer(
        "human_0",
        "C7",
        overlay={("C4", "hasColor"): ["white"], ("C4", "hasDigit"): ["one"], ("C4", "isInArea"): ["area_black"]},
    )
    assert not e.success and e.distractors == ["C4"]


def test_context_and_symbols(kb):
    e = kb.refer("human_0", "C12", context=[("?0", "isInArea", "?1")], symbols={"?1": "area_white"})
    assert e.success
    assert "isInArea" not in [t.predicate for t in e.triples]
    assert e.text == "the blue cube with the digit 2 in the white area"


def test_batch_rank_and_next(kb):
    b = kb.refer_batch("human_0", ["C4", "C3", {"target": "C1", "costs": {"hasColor": 5}}])
    assert b.all_succeeded and len(b.answers) == 3
    assert b.total_cost == pytest.approx(sum(a.cost for a in b.answers))
    assert b.answers[2].cost == 6.0, "per-target options: colour costs 5 for C1"
    ranked = kb.rank("human_0", ["C3", "C4", "C1"])
    assert [r.target for r in ranked] == ["C1", "C4", "C3"]
    first = kb.refer("human_0", "C2", keep_cursor=True)
    assert first.cursor
    second = kb.next(first.cursor)
    assert second.success and second.cost >= first.cost
    assert [str(t) for t in second.triples] != [str(t) for t in first.triples]


def test_plans_answer_each_state_as_a_batch_would(kb):
    states = [
        (None, ["C4", "C7"]),
        # C12 painted white with a 1 next to C7: C7 can no longer be told apart
        (
            [
                replace("C12", "isInArea", ["area_black"]),
                replace("C12", "hasColor", ["white"]),
                replace("C12", "hasDigit", ["one"]),
            ],
            ["C7", {"target": "C4", "costs": {"hasColor": 5}}],
        ),
        ([replace("C4", "isInArea", ["area_black"])], ["C4"]),
    ]
    plan = kb.refer_plan("human_0", states)
    assert len(plan) == 3
    for (overlay, targets), got in zip(states, plan):
        alone = kb.refer_batch("human_0", targets, overlay=overlay)
        assert [a.text for a in got.answers] == [a.text for a in alone.answers]
        assert got.total_cost == alone.total_cost and got.all_succeeded == alone.all_succeeded
    assert plan[0].all_succeeded and not plan[1].answers[0].success
    assert plan[1].answers[0].distractors == ["C12"]
    assert plan[1].answers[1].cost == 6.0, "per-target options hold in a plan"
    brief = kb.refer_plan("human_0", states, brief=True)
    assert [b.total_cost for b in brief] == [b.total_cost for b in plan]
    assert all(a.text == "" and a.triples == [] for b in brief for a in b.answers)
    with pytest.raises(NotFound) as e:
        kb.refer_plan("human_0", [(None, ["C4"]), (None, ["C4", "nobody"])])
    assert "states[1].targets[1].target" in e.value.message


def test_streams_answer_message_by_message(kb):
    def plans():
        for area in ["area_black", "area_red", "area_white"]:
            yield [([replace("C4", "isInArea", [area])], ["C4", "C1"])] * 3

    got = list(kb.refer_stream("human_0", plans(), brief=True))
    assert len(got) == 3 and all(len(states) == 3 for states in got)
    for area, states in zip(["area_black", "area_red", "area_white"], got):
        alone = kb.refer_plan("human_0", [([replace("C4", "isInArea", [area])], ["C4", "C1"])], brief=True)
        assert states[0].total_cost == alone[0].total_cost
    with pytest.raises(NotFound) as e:
        list(kb.refer_stream("human_0", [[(None, ["C4"])], [(None, ["nobody"])]]))
    assert "requests[1]" in e.value.message


def test_describe_and_query(kb):
    d = kb.describe("human_0", "C1")
    assert d.types["Cube"] is True and d.types["Pickable"] is False
    area = [f for f in d.outgoing if f.predicate == "isInArea"]
    assert area[0].object == "area_red" and area[0].asserted
    r = kb.query("human_0", "SELECT ?c ?d WHERE { ?c :isInArea :area_red ; :hasDigit ?d } ORDER BY ?c")
    assert r.variables == ["c", "d"]
    assert r.rows == [{"c": "C10", "d": "two"}, {"c": "C2", "d": "one"}, {"c": "C3", "d": "two"}]
    r = kb.query("human_0", "SELECT (COUNT(?c) AS ?n) WHERE { ?c a :Cube }", format="json")
    assert r.rows == [{"n": 12}]
    assert json.loads(r.serialized)["results"]["bindings"][0]["n"]["value"] == "12"
    assert kb.query("human_0", "ASK { :C4 :hasColor :yellow }").boolean is True
    labels = kb.query("human_0", "SELECT ?l WHERE { :one rdfs:label ?l }").rows
    assert labels == [{"l": Literal("1", "", "en")}]


def test_updates_versions_and_sparql_update(kb, scratch):
    v = kb.agent(scratch).version
    v1 = kb.update(scratch, [replace("C1", "isInArea", ["area_black"])], expected_version=v)
    assert v1 == v + 1
    with pytest.raises(FailedPrecondition) as e:
        kb.update(scratch, [remove("C1", "hasColor", "green")], expected_version=v)
    assert "expected" in e.value.message
    v2 = kb.sparql_update(scratch, "INSERT DATA { :C1 :hasDigit :two }")
    assert v2 == v1 + 1
    diff = kb.diff(scratch, "human_0", entity="C1")
    assert ("C1", "hasDigit", "two") in diff.only_in_first
    assert ("C1", "isInArea", "area_red") in diff.only_in_second
    assert (diff.first_version, diff.second_version) == (v2, kb.agent("human_0").version)


def test_create_from_files_and_texts(kb):
    name = "pytest_files"
    try:
        info = kb.create_agent(
            name,
            files=[ROOT / "ontologies/common/tabletop.ttl", ROOT / "ontologies/examples/keys.ttl"],
            texts={"extra.ttl": "@prefix : <http://kbreg.org/onto#> .\n:key_4 a :Key ; :hasColor :green ."},
        )
        assert info.version == 1
        assert kb.refer(name, "key_4").text == "the green key"
        with pytest.raises(AlreadyExists):
            kb.create_agent(name)
    finally:
        kb.delete_agent(name)


def test_errors_name_the_field(kb):
    with pytest.raises(NotFound) as e:
        kb.refer("human_0", "C99")
    assert "C99" in e.value.message
    with pytest.raises(NotFound) as e:
        kb.refer("nobody", "C1")
    assert "nobody" in e.value.message
    with pytest.raises(InvalidArgument) as e:
        kb.refer("human_0", "C1", overlay=[add("C1", "isOnTop", "table_1")])
    assert "overlay.changes[0]" in e.value.message and "isOnTop" in e.value.message
    with pytest.raises(InvalidArgument) as e:
        kb.query("human_0", "SELECT ?x WHERE {")
    assert "query" in e.value.message
    with pytest.raises(TypeError):
        kb.refer("human_0", "C1", colour="red")


def test_query_rows_keep_iris_of_other_namespaces(kb):
    """A row gives kbreg's own names short and any other IRI whole: two ontologies' `Cup`s
    stay apart."""
    name = "cups_two_namespaces"
    ttl = (
        "@prefix a: <http://example.org/a#> . @prefix b: <http://example.org/b#> .\n"
        "a:cup a a:Cup . b:cup a b:Cup . <http://kbreg.org/onto#mine> a a:Cup ."
    )
    kb.create_agent(name, texts={"cups.ttl": ttl})
    try:
        rows = kb.query(name, "SELECT ?x WHERE { ?x a ?c } ORDER BY ?x").rows
        assert {r["x"] for r in rows} >= {"http://example.org/a#cup", "http://example.org/b#cup", "mine"}
        assert kb.last_load.dialect == "standard"
    finally:
        kb.delete_agent(name)


def test_ontologenius_files_in_their_dialect(kb):
    """The launch set, sent inline: detected as Ontologenius' dialect, names merged, and the
    merged isOn reasoned on (its inverse)."""
    files = [ROOT / "corpora/ontologenius" / f for f in ("attribute.owl", "positionProperty.owl", "test_individuals.owl",
                                                          "objects.owl", "color.owl", "agents.owl")]
    name = "ontologenius_launch"
    kb.create_agent(name, files=files)
    try:
        assert kb.last_load.dialect == "ontologenius"
        assert any("Affair" in m for m in kb.last_load.merged_iris)
        assert kb.query(name, "ASK { :red_cube :isUnder :blue_cube }").boolean is True
        kb.load(name, texts={"more.ttl": "<http://example.org/x> a <http://example.org/Y> ."}, dialect="standard")
        assert kb.last_load.dialect == "standard"
    finally:
        kb.delete_agent(name)


LAB = """@prefix : <http://example.org/lab#> .
@prefix soma: <http://www.ease-crc.org/ont/SOMA.owl#> .
@prefix dul: <http://www.ontologydesignpatterns.org/ont/dul/DUL.owl#> .
@prefix knowrob: <http://knowrob.org/kb/knowrob.owl#> .
:table a :Table ; soma:hasLocalization [ soma:hasSpaceRegion :table_pose ] ;
  soma:hasShape [ dul:hasRegion [ soma:hasDepth 1 ; soma:hasWidth 1 ; soma:hasHeight 0.8 ] ] .
:table_pose knowrob:translation "0 0 0.4" .
:cube_a a :Cube ; soma:hasLocalization [ soma:hasSpaceRegion :cube_a_pose ] ;
  soma:hasShape [ dul:hasRegion [ soma:hasDepth 0.05 ; soma:hasWidth 0.05 ; soma:hasHeight 0.05 ] ] .
:cube_a_pose knowrob:translation "0 0 0.825" .
:cup a :Cup .
"""


def test_place_moves_an_object_by_its_pose(kb):
    """`place` writes a pose where the object's facts keep it, in an overlay or an update."""
    name = "lab_place"
    kb.create_agent(name, texts={"lab.ttl": LAB})
    on_table = "PREFIX lab: <http://example.org/lab#> ASK { lab:cube_a space:onTopOf lab:table }"
    try:
        assert kb.query(name, on_table).boolean is True
        lifted = [place("cube_a", (0, 0, 1.5))]
        assert kb.query(name, on_table, overlay=lifted).boolean is False
        assert kb.query(name, on_table).boolean is True
        kb.update(name, [place("cube_a", (0, 3, 0.825))])
        with pytest.raises(InvalidArgument) as e:
            kb.update(name, [place("cube_a", (0, 0, 0.825), rotation=(0, 0, 0, 1))])
        assert "no rotation" in str(e.value)
        assert kb.query(name, on_table).boolean is False
        with pytest.raises(InvalidArgument) as e:
            kb.update(name, [place("cup", (0, 0, 0))])
        assert "has no pose" in str(e.value)
    finally:
        kb.delete_agent(name)


def test_styles_report_the_hearers_cost(kb):
    optimal = kb.refer("human_0", "C4")
    human = kb.refer("human_0", "C4", style="human")
    assert human.success and human.cost >= optimal.cost
    assert str(human.triples[0]) == "?0 isA Cube"
    # nothing learned yet: the agent speaks as people do
    assert kb.refer("human_0", "C4", style="adapted").triples == human.triples
    with pytest.raises(ValueError):
        kb.refer("human_0", "C4", style="loud")


SCENE_07 = pathlib.Path(__file__).resolve().parents[3] / "ontologies" / "gre3d3" / "scene_07.ttl"


def test_the_adapted_style_speaks_as_the_agent_was_heard(kb):
    kb.create_agent("participant", texts={"scene_07.ttl": SCENE_07.read_text()})
    try:
        def said(style):
            return kb.refer("participant", "b1", style=style).text

        assert said("adapted") == "the yellow ball"
        heard = kb.interpret("participant", "the ball", learn=True)
        assert heard.entity == "b1" and heard.learned_version == heard.version + 1
        version, n = kb.learn(
            "participant", [("b1", "the ball"), ("b1", [("?0", "isA", "Ball")], {})]
        )
        assert (version, n) == (heard.learned_version + 1, 3)
        assert kb.agent("participant").habit_descriptions == 3
        assert said("adapted") == "the ball"
        assert said("human") == "the yellow ball"
        with pytest.raises(InvalidArgument) as e:
            kb.learn("participant", [("b1", "the red cube")])
        assert "descriptions[0].text" in str(e.value)
        assert kb.learn("participant", forget=True)[1] == 0
        assert said("adapted") == "the yellow ball"
    finally:
        kb.delete_agent("participant")


TWO_AGENTS = """@prefix : <http://example.org/lab#> .
@prefix soma: <http://www.ease-crc.org/ont/SOMA.owl#> .
@prefix dul: <http://www.ontologydesignpatterns.org/ont/dul/DUL.owl#> .
@prefix knowrob: <http://knowrob.org/kb/knowrob.owl#> .
@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .
:Cube rdfs:label "cube"@en .
:speaker a dul:PhysicalAgent ; soma:hasLocalization [ soma:hasSpaceRegion :speaker_pose ] .
:speaker_pose knowrob:translation "-1 0 1.6" ; knowrob:quaternion "0 0 0 1" .
:partner a dul:PhysicalAgent ; soma:hasLocalization [ soma:hasSpaceRegion :partner_pose ] .
:partner_pose knowrob:translation "1 0 1.6" ; knowrob:quaternion "0 0 1 0" .
:near_speaker a :Cube ; soma:hasLocalization [ soma:hasSpaceRegion :ns_pose ] .
:ns_pose knowrob:translation "-0.4 0 0.825" .
:near_partner a :Cube ; soma:hasLocalization [ soma:hasSpaceRegion :np_pose ] .
:np_pose knowrob:translation "0.4 0 0.825" .
"""


def test_you_is_the_hearer_and_me_the_speaker(kb):
    """`hearer` names who "you" is; "me" is the speaking agent's own individual."""
    kb.create_agent("speaker", texts={"two.ttl": TWO_AGENTS})
    try:
        you = kb.interpret("speaker", "the cube closest to you", hearer="partner")
        me = kb.interpret("speaker", "the cube closest to me", hearer="partner")
        assert [c.entity for c in you.candidates] == ["near_partner"], you
        assert [c.entity for c in me.candidates] == ["near_speaker"], me
    finally:
        kb.delete_agent("speaker")
