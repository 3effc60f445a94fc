"""A drop-in for the planner-side REG client of HATP/EHDA domains (the `REGHandler` that
called the ROS disambiguation service on a copied, committed and checked-out planning
ontology). Same shape, so that a domain moves to kbreg by changing one import:

    from kbreg import REGHandler          # was: from reg_handler import REGHandler

    reg = REGHandler("127.0.0.1:50051")
    answer = reg.get_re("human_0", state, [("?0", "isAbove", "table_1")], {"?0": "C1"}, "C1")
    if answer.success:
        cost += answer.cost               # "the cube with the digit 1 in the red area"

The planner's state becomes an *overlay*: for every entity type in `state.types`, for every
relation the planner manages for that type, each entity's values replace the agent's asserted
ones. Nothing is copied, committed or written: the agent stays as it is, and two planning
branches never see each other.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping, Optional

from kbreg.answers import Expression
from kbreg.client import Client
from kbreg.values import replace


@dataclass
class REGAnswer:
    """The fields of the seed's disambiguation response, plus `cost` and `text`.

    - `success`: the target can be referred to;
    - `sparqlResult`: the expression as `"?0 isA Cube"`-style strings (context excluded);
    - `result`: the same triples with the entities (`"C1 isA Cube"`);
    - `ambiguous`: on failure, the entities the target cannot be told apart from;
    - `cost`: the expression's cost (of the best partial one on failure);
    - `text`: its English rendering ("the cube in the black area").
    """

    success: bool
    sparqlResult: list
    result: list
    ambiguous: list
    cost: float
    text: str
    expression: Optional[Expression] = field(default=None, repr=False)


def _values(v: Any) -> list:
    if v is None:
        return []
    if isinstance(v, (str, int, float, bool)):
        return [v]
    return list(v)


def state_overlay(state: Any) -> list:
    """The replace-values changes that put a HATP/EHDA world state on top of an agent.

    `state.types` maps an entity type to the names of the relations the planner manages for
    it; `getattr(state, relation)` maps a subject to its value (or list of values). The
    subjects are those of `state.individuals[type]` when the state lists them (as HATP/EHDA
    states do), else those present in the relation's mapping. A managed subject absent from a
    relation's mapping has no value for it.
    """
    types = getattr(state, "types", None)
    if not isinstance(types, Mapping):
        raise TypeError("state.types must map entity types to the relation names the planner manages")
    individuals = getattr(state, "individuals", None)
    changes, seen = [], set()
    for type_name, relations in types.items():
        for relation in relations:
            values = getattr(state, relation, None)
            if values is None:
                raise TypeError(f"state.{relation} is missing (listed in state.types[{type_name!r}])")
            if isinstance(individuals, Mapping) and type_name in individuals:
                subjects = list(individuals[type_name])
            else:
                subjects = sorted(values)
            for subject in subjects:
                if (subject, relation) in seen:
                    continue
                seen.add((subject, relation))
                changes.append(replace(subject, relation, _values(values.get(subject))))
    return changes


def answer(e: Expression) -> REGAnswer:
    """A kbreg expression in the seed's shape."""
    return REGAnswer(
        success=e.success,
        sparqlResult=[str(t) for t in e.triples],
        result=[t.concrete() for t in e.triples],
        ambiguous=[] if e.success else list(e.distractors),
        cost=e.cost,
        text=e.text,
        expression=e,
    )


class REGHandler:
    """The seed's `REGHandler`, on kbreg. `options` are REG options for every call (costs,
    usable properties…, see `kbreg.reg_options`)."""

    def __init__(self, address: str = "127.0.0.1:50051", client: Optional[Client] = None, **options):
        self.client = client or Client(address)
        self.options = options

    def cleanup(self) -> None:
        """Nothing to clean: no planning ontology is ever made."""

    def get_re(self, agent_name: str, state: Any, ctx: Iterable, symbols: Mapping[str, str], target: str) -> REGAnswer:
        """The referring expression for `target` in `agent_name`'s beliefs in the planned
        `state`, with the context triples `ctx` (`("?0", "isAbove", "table_1")`) and their
        `symbols` (`{"?0": target}`)."""
        e = self.client.refer(
            agent_name,
            target,
            context=[tuple(t) for t in ctx or []],
            symbols=dict(symbols or {}),
            overlay=state_overlay(state) if state is not None else None,
            **self.options,
        )
        return answer(e)

    def get_res(self, agent_name: str, state: Any, ctx: Iterable, targets: Iterable[str]) -> list:
        """Several targets on one planned state (one communication), with a shared context."""
        return self.get_res_states(agent_name, [state], ctx, list(targets))[0]

    def get_res_states(
        self, agent_name: str, states: Iterable, ctx: Iterable, targets: Iterable, *, brief: bool = False
    ) -> list:
        """Targets in many planned states at once (one call, the states searched in parallel on
        the server): for each state, the list of answers. `targets` is either one list of names
        for every state or one list per state. `brief` leaves the expressions out (success, cost
        and `ambiguous` only: `sparqlResult`, `result` and `text` are empty), for a planner
        that only weighs its states."""
        states = list(states)
        targets = list(targets)
        if targets and not isinstance(targets[0], str):
            if len(targets) != len(states):
                raise ValueError(f"{len(targets)} target lists for {len(states)} states")
            per_state = [list(t) for t in targets]
        else:
            per_state = [targets] * len(states)
        batches = self.client.refer_plan(
            agent_name,
            [(state_overlay(s) if s is not None else None, t) for s, t in zip(states, per_state)],
            context=[tuple(t) for t in ctx or []],
            brief=brief,
            **self.options,
        )
        return [[answer(e) for e in b.answers] for b in batches]
