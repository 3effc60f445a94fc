"""A small task planner whose communication actions are costed by kbreg's REG.

The robot knows the goal (which cube goes to which area) and the human does the moving; every
step is an instruction: "take <the cube> and put it in <the area>". The robot can only say it
when REG finds an expression that singles the cube out *in the human's beliefs in the planned
state*: the planner sends that state as an overlay (replace-values of `isInArea`, as a
HATP/EHDA state), so nothing is ever written. An action's cost is a fixed cost plus the REG
cost of the words; an optional pointing action has a constant cost instead.

The search is uniform-cost over task states (where each cube is) — optimal for these costs —
with the REG answers of a state fetched in one ReferBatch call (every cube and every area) and
cached.
"""

from __future__ import annotations

import heapq
import itertools
import time
from dataclasses import dataclass
from types import SimpleNamespace
from typing import Optional

from kbreg import Client, Expression, state_overlay


@dataclass(frozen=True)
class Step:
    """One action of a plan, with the REG answer for its cube in the state it is taken in."""

    kind: str  # "say" or "point"
    cube: str
    area: str
    cost: float
    expression: Expression  # the cube's expression (for "point": the words not used)
    area_words: str

    @property
    def relations(self) -> int:
        """Relations of the cube's expression (the thesis' count); 0 when unreferable."""
        return self.expression.relations if self.expression.success else 0

    def sentence(self) -> str:
        """What the robot says (and does)."""
        if self.kind == "point":
            return f"[points at {self.cube}] Take this cube and put it in {self.area_words}."
        return f"Take {self.expression.text} and put it in {self.area_words}."

    def why(self) -> str:
        """The cost, and for pointing the words it saved."""
        e = self.expression
        if self.kind == "say":
            return f"cost {self.cost:g}: {self.relations} relations"
        if not e.success:
            return f"cost {self.cost:g}: pointing; no words tell it from {', '.join(e.distractors)}"
        return f"cost {self.cost:g}: pointing; words need {self.relations} relations: \"{e.text}\""


@dataclass
class Plan:
    """A plan, its cost and what the search did."""

    steps: list
    cost: float
    expanded: int
    reg_calls: int
    seconds: float

    @property
    def moves(self) -> list:
        """(cube, area) of each step."""
        return [(s.cube, s.area) for s in self.steps]


class Sorting:
    """The sorting domain on a kbreg server.

    `robot` is whose beliefs give the initial state (read with SPARQL), `human` the hearer
    whose beliefs REG reads; `goal` maps cubes to areas; `order`, when given, is the fixed
    order in which the cubes must be moved (each exactly once, straight to its goal area);
    `pointing_cost`, when given, enables pointing at that constant cost.
    """

    def __init__(
        self,
        kb: Client,
        robot: str,
        human: str,
        goal: dict,
        *,
        speak_cost: float = 1.0,
        pointing_cost: Optional[float] = None,
        order: Optional[list] = None,
        reg_options: Optional[dict] = None,
    ):
        self.kb, self.robot, self.human = kb, robot, human
        self.goal = dict(goal)
        self.speak_cost = speak_cost
        self.pointing_cost = pointing_cost
        self.order = list(order) if order else None
        # The human sees every cube: a missing digit is as visible as a digit.
        self.reg_options = {"soft_difference_cost": 0.0, **(reg_options or {})}
        self.reg_calls = 0
        self._answers: dict = {}
        rows = kb.query(robot, "SELECT ?c ?a WHERE { ?c a :Cube ; :isInArea ?a }").rows
        self.initial = tuple(sorted((r["c"], r["a"]) for r in rows))
        self.cubes = sorted({c for c, _ in self.initial}, key=natural)
        areas = kb.query(robot, "SELECT ?a WHERE { ?a a :Area }").rows
        self.areas = sorted((r["a"] for r in areas), key=AREA_ORDER.get)

    # -- states

    @staticmethod
    def hatp_state(state: tuple) -> SimpleNamespace:
        """A task state as HATP/EHDA would hold it: the managed relation per entity type."""
        where = dict(state)
        return SimpleNamespace(
            types={"Cube": ["isInArea"]},
            individuals={"Cube": sorted(where)},
            isInArea={c: [a] for c, a in where.items()},
        )

    def answers(self, state: tuple) -> dict:
        """REG on the human's beliefs in `state`, for every cube and area (one batch call)."""
        if state not in self._answers:
            batch = self.kb.refer_batch(
                self.human,
                self.cubes + self.areas,
                overlay=state_overlay(self.hatp_state(state)),
                **self.reg_options,
            )
            self.reg_calls += 1
            self._answers[state] = {a.target: a for a in batch.answers}
        return self._answers[state]

    def is_goal(self, state: tuple, done: int) -> bool:
        where = dict(state)
        if self.order is not None:
            return done == len(self.order)
        return all(where[c] == a for c, a in self.goal.items())

    def actions(self, state: tuple, done: int):
        """(step, next state) for each applicable action."""
        where = dict(state)
        if self.order is not None:
            if done >= len(self.order):
                return
            moves = [(self.order[done], self.goal[self.order[done]])]
        else:
            moves = [(c, a) for c in self.cubes for a in self.areas if where[c] != a]
        answers = self.answers(state)
        for cube, area in moves:
            after = tuple(sorted({**where, cube: area}.items()))
            area_words = answers[area].text
            e = answers[cube]
            if e.success:
                cost = self.speak_cost + e.cost + answers[area].cost
                yield Step("say", cube, area, cost, e, area_words), after
            if self.pointing_cost is not None:
                cost = self.speak_cost + self.pointing_cost + answers[area].cost
                yield Step("point", cube, area, cost, e, area_words), after

    # -- search

    def plan(self) -> Optional[Plan]:
        """The cheapest plan (ties: the first found, actions in cube then area order)."""
        started = time.perf_counter()
        counter = itertools.count()
        start = (self.initial, 0)
        frontier = [(0.0, next(counter), start, [])]
        best = {start: 0.0}
        expanded = 0
        while frontier:
            g, _, node, steps = heapq.heappop(frontier)
            if g > best.get(node, float("inf")):
                continue
            state, done = node
            if self.is_goal(state, done):
                return Plan(steps, g, expanded, self.reg_calls, time.perf_counter() - started)
            expanded += 1
            for step, after in self.actions(state, done):
                child = (after, done + 1 if self.order is not None else 0)
                cost = g + step.cost
                if cost < best.get(child, float("inf")):
                    best[child] = cost
                    heapq.heappush(frontier, (cost, next(counter), child, steps + [step]))
        return None

    def refer_in(self, state: dict, cube: str):
        """REG of one cube in a state given as {cube: area} (for explanations)."""
        return self.answers(tuple(sorted(state.items())))[cube]


AREA_ORDER = {"area_red": 0, "area_white": 1, "area_black": 2}


def natural(name: str):
    """C2 before C10."""
    head = name.rstrip("0123456789")
    tail = name[len(head):]
    return (head, int(tail) if tail else -1)


def show(title: str, plan: Plan) -> str:
    """A readable plan: each step with what the robot says."""
    lines = [title]
    for i, s in enumerate(plan.steps, 1):
        lines.append(f"  {i}. {s.sentence()}   ({s.why()})")
    lines.append(
        f"  total cost {plan.cost:g}; {plan.expanded} states expanded, {plan.reg_calls} REG batch calls, "
        f"{plan.seconds * 1e3:.1f} ms"
    )
    return "\n".join(lines)
