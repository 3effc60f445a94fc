"""Answers as plain dataclasses, and their conversion from the protocol messages."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Optional

from kbreg.v1 import agents_pb2, reg_pb2, sparql_pb2, types_pb2
from kbreg.values import Literal

XSD = "http://www.w3.org/2001/XMLSchema#"


@dataclass(frozen=True)
class ExpressionTriple:
    """One triple of an expression, with variables and with the entities they stand for."""

    subject: str
    predicate: str
    object: str
    subject_entity: str
    object_entity: str

    def __str__(self) -> str:
        return f"{self.subject} {self.predicate} {self.object}"

    def concrete(self) -> str:
        """`C1 isInArea area_red`."""
        return f"{self.subject_entity} {self.predicate} {self.object_entity}"


@dataclass
class Expression:
    """A referring expression (on failure, the best partial one and the distractors)."""

    target: str
    success: bool
    cost: float
    triples: list
    entities: dict
    text: str
    distractors: list
    nodes: int
    budget_exhausted: bool
    named: bool
    version: int
    cursor: str = ""
    exhausted: bool = False
    """No (further) expression exists: the target is unreferable, or a `next` came after the
    last alternative."""

    @property
    def relations(self) -> int:
        """Number of triples (the thesis' count of relations)."""
        return len(self.triples)


def _expression(a: reg_pb2.RegAnswer, version: int, cursor: str = "") -> Expression:
    return Expression(
        target=a.target,
        success=a.success,
        cost=a.cost,
        triples=[
            ExpressionTriple(t.subject, t.predicate, t.object, t.subject_entity, t.object_entity) for t in a.triples
        ],
        entities=dict(a.entities),
        text=a.text,
        distractors=list(a.distractors),
        nodes=a.nodes,
        budget_exhausted=a.budget_exhausted,
        named=a.named,
        version=version,
        cursor=cursor,
        exhausted=a.exhausted,
    )


@dataclass
class Batch:
    """Several targets referred to on one state."""

    answers: list
    total_cost: float
    all_succeeded: bool
    version: int


def _batches(r: reg_pb2.ReferPlanResponse) -> list:
    return [
        Batch([_expression(a, r.version) for a in s.answers], s.total_cost, s.all_succeeded, r.version) for s in r.states
    ]


@dataclass(frozen=True)
class AgentInfo:
    """An agent's name, version and size."""

    name: str
    version: int
    asserted_facts: int
    visible_facts: int
    language: str
    # the descriptions its habits (the adapted style's) were learned from
    habit_descriptions: int = 0


def _agent(a: agents_pb2.AgentInfo) -> AgentInfo:
    return AgentInfo(
        a.name, a.version, a.asserted_facts, a.visible_facts, a.language, a.habit_descriptions
    )


@dataclass(frozen=True)
class Fact:
    """A relation of a description."""

    subject: str
    predicate: str
    object: Any
    asserted: bool
    direct: bool


@dataclass
class Description:
    """Everything an agent believes of one entity."""

    entity: str
    version: int
    types: dict  # class -> asserted?
    outgoing: list
    incoming: list
    labels: list  # (text, language)


@dataclass
class QueryResult:
    """A SPARQL result: `rows` (dicts variable -> value) for SELECT, `boolean` for ASK,
    `triples` for CONSTRUCT/DESCRIBE; `serialized` in the requested W3C format."""

    version: int
    variables: list = field(default_factory=list)
    rows: list = field(default_factory=list)
    boolean: Optional[bool] = None
    triples: list = field(default_factory=list)
    serialized: bytes = b""
    media_type: str = ""


@dataclass
class Diff:
    """Facts only the first agent holds, and only the second."""

    only_in_first: list
    only_in_second: list
    first_version: int
    second_version: int


_NUMBERS = {"integer": int, "int": int, "long": int, "short": int, "byte": int, "decimal": float, "double": float, "float": float}


def _literal_value(l: types_pb2.Literal) -> Any:
    dt = l.datatype.replace(XSD, "xsd:")
    local = dt[4:] if dt.startswith("xsd:") else ""
    try:
        if local in _NUMBERS:
            return _NUMBERS[local](l.value)
    except ValueError:
        pass
    if local == "boolean":
        return l.value in ("true", "1")
    if local in ("string", "") and not l.language:
        return l.value
    return Literal(l.value, l.datatype, l.language)


def _from_value(v: types_pb2.Value) -> Any:
    kind = v.WhichOneof("kind")
    if kind == "entity":
        return v.entity
    if kind == "literal":
        return _literal_value(v.literal)
    return None


def _from_term(t: sparql_pb2.Term) -> Any:
    kind = t.WhichOneof("kind")
    if kind == "iri":
        return t.name or t.iri
    if kind == "blank_node":
        return "_:" + t.blank_node
    if kind == "literal":
        return _literal_value(t.literal)
    return None


FORMATS = {
    None: sparql_pb2.RESULT_FORMAT_UNSPECIFIED,
    "json": sparql_pb2.RESULT_FORMAT_JSON,
    "xml": sparql_pb2.RESULT_FORMAT_XML,
    "csv": sparql_pb2.RESULT_FORMAT_CSV,
    "tsv": sparql_pb2.RESULT_FORMAT_TSV,
    "ttl": sparql_pb2.RESULT_FORMAT_TURTLE,
    "nt": sparql_pb2.RESULT_FORMAT_N_TRIPLES,
}
