"""The robot as receiver: what a person says, interpreted in *their* beliefs (the director task
of Buisan 2021, ch. 5), with clarification questions until one entity remains.

    from kbreg import Client, Receiver

    kb = Client("127.0.0.1:50051")
    ear = Receiver(kb, "human_0")                  # the speaker's agent
    heard = ear.hear("the red cube")
    while heard.ambiguous:
        heard = ear.answer(input(heard.question + " "))   # "the one in the red area", "the first"
    print(heard.entity)

or, with the supervisor's own way of asking, `ear.resolve("the red cube", ask)` where
`ask(question, interpretation)` returns the person's reply (words, or `Pointing("C2")` for a
gesture). The server keeps nothing between turns: each answer carries the dialogue's context,
which the receiver sends back with the reply.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Callable, Iterable, Optional, Union

from kbreg.answers import Expression, _expression, _from_value
from kbreg.v1 import interpret_pb2, interpret_pb2_grpc
from kbreg.values import Changes, TripleLike, _overlay, _triple

RESOLVED = "resolved"
AMBIGUOUS = "ambiguous"
NOTHING = "nothing"

_OUTCOMES = {
    interpret_pb2.OUTCOME_RESOLVED: RESOLVED,
    interpret_pb2.OUTCOME_AMBIGUOUS: AMBIGUOUS,
    interpret_pb2.OUTCOME_NOTHING: NOTHING,
}


@dataclass(frozen=True)
class Pointing:
    """A pointing gesture at an entity, as a reply."""

    entity: str


@dataclass
class Candidate:
    """An entity the description may designate: the bindings of the description's other
    variables and, when ambiguous, the expression that tells it from the other candidates."""

    entity: str
    bindings: dict
    expression: Optional[Expression]


@dataclass
class Unread:
    """A word that was not read: `unknown` when the speaker's vocabulary lacks it."""

    word: str
    offset: int
    unknown: bool


@dataclass
class Interpretation:
    """The outcome of a description or a reply: `resolved` (one entity), `ambiguous` (ask
    `question`) or `nothing` (`unmatched` parts, `closest` candidates)."""

    outcome: str
    candidates: list
    question: str
    understood: list  # (subject, predicate, object) with variables
    indefinite: bool
    unread: list
    unmatched: list
    closest: list
    message: str
    version: int
    context: Any = field(repr=False)  # the DialogueContext message, sent back with the reply
    # with `learn=True`: the speaker's version once its habits learned the description (None
    # when nothing was learned)
    learned_version: Optional[int] = None

    @property
    def resolved(self) -> bool:
        return self.outcome == RESOLVED

    @property
    def ambiguous(self) -> bool:
        return self.outcome == AMBIGUOUS

    @property
    def entity(self) -> Optional[str]:
        """The entity, when resolved."""
        return self.candidates[0].entity if self.resolved else None

    @property
    def entities(self) -> list:
        """The candidates' entities, in the question's order."""
        return [c.entity for c in self.candidates]

    @property
    def turn(self) -> int:
        return self.context.turn


def _interpretation(r: interpret_pb2.InterpretResponse) -> Interpretation:
    return Interpretation(
        outcome=_OUTCOMES.get(r.outcome, NOTHING),
        candidates=[
            Candidate(
                entity=c.entity,
                bindings=dict(c.bindings),
                expression=_expression(c.expression, r.version) if c.HasField("expression") else None,
            )
            for c in r.candidates
        ],
        question=r.question,
        understood=[(t.subject, t.predicate, _from_value(t.object)) for t in r.understood],
        indefinite=r.indefinite,
        unread=[Unread(u.word, u.offset, u.unknown) for u in r.unread],
        unmatched=list(r.unmatched),
        closest=list(r.closest),
        message=r.message,
        version=r.version,
        context=r.context,
        learned_version=r.learned_version if r.HasField("learned_version") else None,
    )


def _clarify(max_alternatives: Optional[int], options: dict) -> interpret_pb2.ClarifyOptions:
    from kbreg.client import Client

    c = interpret_pb2.ClarifyOptions(reg=Client._options(None, None, options))
    if max_alternatives is not None:
        c.max_alternatives = max_alternatives
    return c


def interpret(
    client,
    agent: str,
    text: Optional[str] = None,
    *,
    triples: Optional[Iterable[TripleLike]] = None,
    overlay: Changes = None,
    language: str = "",
    hearer: str = "",
    max_alternatives: Optional[int] = None,
    learn: bool = False,
    timeout: Optional[float] = None,
    **options,
) -> Interpretation:
    """Interprets `text` (or `triples` with variables, as REG returns them) in the beliefs of
    the speaker `agent`; "you" is the `hearer` individual (and "left" is read from where it
    stands when the words name no perspective). Options: REG options for the clarification
    expressions (costs...). With `learn=True`, a description that resolves to one entity
    teaches the speaker's habits (the adapted style speaks like them): a write of the agent
    (`learned_version`), which needs a token of the write role."""
    if (text is None) == (triples is None):
        raise TypeError("give the description as `text` or as `triples`, not both")
    req = interpret_pb2.InterpretRequest(
        agent=agent,
        language=language,
        hearer=hearer,
        clarify=_clarify(max_alternatives, options),
        overlay=_overlay(overlay),
        learn=learn,
    )
    if text is not None:
        req.text = text
    else:
        req.triples.CopyFrom(interpret_pb2.DescriptionTriples(triples=[_triple(t) for t in triples]))
    stub = interpret_pb2_grpc.InterpretStub(client._channel)
    return _interpretation(client._call(stub.Interpret, req, timeout))


def reply(
    client,
    agent: str,
    context,
    answer: Union[str, Pointing],
    *,
    overlay: Changes = None,
    language: str = "",
    hearer: str = "",
    max_alternatives: Optional[int] = None,
    timeout: Optional[float] = None,
    **options,
) -> Interpretation:
    """Interprets the person's `answer` (words, or a `Pointing`) to the question of an earlier
    interpretation whose `context` (its DialogueContext) is sent back."""
    if isinstance(context, Interpretation):
        context = context.context
    req = interpret_pb2.ReplyRequest(
        agent=agent,
        context=context,
        language=language,
        hearer=hearer,
        clarify=_clarify(max_alternatives, options),
        overlay=_overlay(overlay),
    )
    if isinstance(answer, Pointing):
        req.entity = answer.entity
    else:
        req.text = answer
    stub = interpret_pb2_grpc.InterpretStub(client._channel)
    return _interpretation(client._call(stub.Reply, req, timeout))


class Receiver:
    """A receiver-side helper for a supervisor: interprets what the speaker (`agent`) says in
    the speaker's beliefs (on `overlay`, a hypothetical state, when given), keeps the dialogue
    of the last ambiguous interpretation, and reads the replies to its question."""

    def __init__(
        self,
        client,
        agent: str,
        *,
        overlay: Changes = None,
        language: str = "",
        max_alternatives: Optional[int] = None,
        timeout: Optional[float] = None,
        **options,
    ):
        self.client = client
        self.agent = agent
        self._common = dict(
            overlay=overlay, language=language, max_alternatives=max_alternatives, timeout=timeout, **options
        )
        self.last: Optional[Interpretation] = None
        self.turns: list = []

    def hear(self, text: Optional[str] = None, *, triples: Optional[Iterable[TripleLike]] = None) -> Interpretation:
        """A new description: the dialogue starts again."""
        self.last = interpret(self.client, self.agent, text, triples=triples, **self._common)
        self.turns = [self.last]
        return self.last

    def answer(self, answer: Union[str, Pointing]) -> Interpretation:
        """The reply to the last question ("the red one", "the first", `Pointing("C2")`). A reply
        that matches no candidate keeps the question open (outcome `nothing`)."""
        if self.last is None or not self.last.context.candidates:
            raise RuntimeError("no question to answer: hear() a description first")
        heard = reply(self.client, self.agent, self.last.context, answer, **self._common)
        self.turns.append(heard)
        if heard.outcome != NOTHING:
            self.last = heard
        return heard

    def resolve(
        self,
        text: Optional[str],
        ask: Callable[[str, Interpretation], Union[str, Pointing, None]],
        *,
        triples: Optional[Iterable[TripleLike]] = None,
        max_turns: int = 5,
    ) -> Interpretation:
        """The supervisor's loop: hears the description, then while it is ambiguous (or a reply
        matched nothing) asks `ask(question, interpretation)` and reads the reply, for at most
        `max_turns` questions. `ask` returning None gives up. Returns the last interpretation."""
        heard = self.hear(text, triples=triples)
        for _ in range(max_turns):
            if heard.outcome == RESOLVED or not self.last.context.candidates:
                break
            question = heard.question or self.last.question
            said = ask(question, heard)
            if said is None:
                break
            heard = self.answer(said)
        return heard
