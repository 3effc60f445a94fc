"""The receiver-side helper against a server on the bundled sorting scene: interpretation in the
speaker's beliefs, the question, replies by words, ordinals and gestures, the supervisor's loop."""

import pytest

from kbreg import InvalidArgument, Pointing, Receiver, replace


def test_a_dialogue_of_two_turns(kb):
    ear = Receiver(kb, "human_0")
    heard = ear.hear("the red cube with the digit 1")
    assert heard.ambiguous and not heard.resolved
    assert sorted(heard.entities) == ["C11", "C2"]
    assert heard.question == "Do you mean the cube in the black area or the cube in the red area?"
    assert [c.expression.text for c in heard.candidates] == [
        "the cube in the black area",
        "the cube in the red area",
    ]
    assert heard.understood == [("?0", "isA", "Cube"), ("?0", "hasColor", "red"), ("?0", "hasDigit", "one")]
    assert heard.turn == 1
    second = ear.answer("the one in the red area")
    assert second.resolved and second.entity == "C2" and second.turn == 2


def test_ordinals_and_gestures_answer_the_question(kb):
    ear = Receiver(kb, "human_0")
    heard = ear.hear("the red cube with the digit 1")
    assert kb.reply("human_0", heard, "the first").entity == heard.entities[0]
    assert kb.reply("human_0", heard, "the last one").entity == heard.entities[1]
    assert kb.reply("human_0", heard, Pointing("C11")).entity == "C11"
    # a reply no candidate fits keeps the question open
    ear.answer("the yellow one")
    assert ear.turns[-1].outcome == "nothing"
    assert ear.answer(Pointing("C2")).entity == "C2"


def test_the_supervisor_loop_asks_until_one_entity_remains(kb):
    asked = []

    def ask(question, heard):
        asked.append(question)
        return ["the one with the digit 1", "the one in the black area"][len(asked) - 1]

    ear = Receiver(kb, "human_0")
    heard = ear.resolve("the red cube", ask)
    assert heard.resolved and heard.entity == "C11"
    assert len(asked) == 2
    assert asked[1] == "Do you mean the cube in the black area or the cube in the red area?"
    # giving up: ask returns None
    assert not ear.resolve("the red cube", lambda q, h: None).resolved


def test_overlays_triples_unread_words_and_nothing(kb):
    assert kb.interpret("human_0", "the red cube in the red area").entity == "C2"
    moved = Receiver(kb, "human_0", overlay=[replace("C8", "isInArea", ["area_red"])])
    assert sorted(moved.hear("the red cube in the red area").entities) == ["C2", "C8"]
    assert kb.interpret("human_0", triples=[("?0", "isA", "Cube"), ("?0", "hasColor", "yellow")]).entity == "C4"
    heard = kb.interpret("human_0", "the shiny yellow cube")
    assert heard.entity == "C4" and [(u.word, u.unknown) for u in heard.unread] == [("shiny", True)]
    nothing = kb.interpret("human_0", "the yellow cube in the black area")
    assert nothing.outcome == "nothing" and "C4" in nothing.closest and nothing.unmatched


def test_errors_name_their_field(kb):
    heard = kb.interpret("human_0", "the red cube")
    forged = heard.context
    forged.candidates.append("C99")
    with pytest.raises(InvalidArgument, match=r"context\.candidates\[4\]: unknown individual `C99`"):
        kb.reply("human_0", forged, "the first")
    with pytest.raises(TypeError):
        kb.interpret("human_0", "the cube", triples=[("?0", "isA", "Cube")])
    with pytest.raises(RuntimeError):
        Receiver(kb, "human_0").answer("the first")
