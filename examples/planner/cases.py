"""The planning case studies of Buisan 2021, §3.4.3, on kbreg: each builds its scene (a robot
agent and, as a fork, the human's), plans, and checks the plan and its costs.

The costs: an instruction costs 1 plus the REG cost of the cube's expression (one per relation:
type, colour, digit, area; areas are named, "the red area", so the destination costs nothing);
pointing, when allowed, costs 1 + 2.5.
"""

from __future__ import annotations

import pathlib

from kbreg import Client, NotFound
from planner import Plan, Sorting

ROOT = pathlib.Path(__file__).resolve().parents[2]
COMMON = ["ontologies/common/tabletop.ttl", "ontologies/sorting/table.ttl"]


class CaseFailed(AssertionError):
    """A case's plan or costs are not the thesis'."""


def check(ok: bool, what: str) -> None:
    if not ok:
        raise CaseFailed(what)


def scene(cubes) -> str:
    """Turtle for cubes given as (name, colour, digit or None, area colour)."""
    lines = ["@prefix : <http://kbreg.org/onto#> ."]
    for name, colour, digit, area in cubes:
        digit = f" :hasDigit :{digit} ;" if digit else ""
        lines.append(f":{name} a :Cube ; :hasColor :{colour} ;{digit} :isInArea :area_{area} .")
    return "\n".join(lines) + "\n"


def make_agents(kb: Client, case: str, turtle: str):
    """A robot agent on the scene and the human's estimate as its fork; returns their names."""
    robot, human = f"{case}_robot", f"{case}_human"
    for name in (human, robot):
        try:
            kb.delete_agent(name)
        except NotFound:
            pass
    texts = {path: (ROOT / path).read_text(encoding="utf-8") for path in COMMON}
    texts[f"{case}.ttl"] = turtle
    kb.create_agent(robot, texts=texts)
    kb.create_agent(human, fork_of=robot)
    return robot, human


def deadlock(kb: Client):
    """C1 (red area) and C2 (black area) look the same; goal: C1 black, C2 white. Moving C1
    first would put both in the black area, and C2 could no longer be referred to."""
    robot, human = make_agents(
        kb, "deadlock", scene([("C1", "blue", "one", "red"), ("C2", "blue", "one", "black")])
    )
    d = Sorting(kb, robot, human, {"C1": "area_black", "C2": "area_white"})
    plan = d.plan()
    check(plan is not None, "a plan exists")
    check(plan.moves == [("C2", "area_white"), ("C1", "area_black")], f"C2 moves first: {plan.moves}")
    words = [s.expression.text for s in plan.steps]
    check(words == ["the cube in the black area", "the cube in the red area"], f"expressions {words}")
    check([s.cost for s in plan.steps] == [3.0, 3.0] and plan.cost == 6.0, f"costs {plan.cost}")
    e = d.refer_in({"C1": "area_black", "C2": "area_black"}, "C2")
    check(not e.success and e.distractors == ["C1"], "C1 first makes C2 unreferable")
    return plan, ["moving C1 first: C2 would share the black area with C1, no words tell them apart"]


def swap(kb: Client):
    """The same cubes; goal: exchange their areas. Any direct move makes the other cube
    unreferable: the plan goes through the white area."""
    robot, human = make_agents(kb, "swap", scene([("C1", "blue", "one", "red"), ("C2", "blue", "one", "black")]))
    d = Sorting(kb, robot, human, {"C1": "area_black", "C2": "area_red"})
    plan = d.plan()
    check(plan is not None, "a plan exists")
    expected = [("C1", "area_white"), ("C2", "area_red"), ("C1", "area_black")]
    check(plan.moves == expected, f"the extra move through the white area: {plan.moves}")
    check([s.relations for s in plan.steps] == [2, 2, 2] and plan.cost == 9.0, f"costs {plan.cost}")
    for cube, other in (("C1", "C2"), ("C2", "C1")):
        state = {"C1": "area_red", "C2": "area_black", cube: "area_black" if cube == "C1" else "area_red"}
        e = d.refer_in(state, other)
        check(not e.success, f"moving {cube} directly makes {other} unreferable")
    return plan, ["any direct move puts both cubes in one area: neither could be referred to"]


COMPLEXITY = [
    ("C1", "blue", "one", "white"),
    ("C2", "blue", "two", "red"),
    ("C3", "blue", "one", "red"),
    ("C4", "green", "one", "red"),
    ("C5", "blue", "two", "white"),
]


def complexity(kb: Client):
    """C2 and C3 must go to the black area. C2 first: C2 by type, digit and area, then C3 by
    type, colour and area (6 relations); C3 first needs type, colour, digit and area (7)."""
    robot, human = make_agents(kb, "complexity", scene(COMPLEXITY))
    d = Sorting(kb, robot, human, {"C2": "area_black", "C3": "area_black"})
    plan = d.plan()
    check(plan is not None, "a plan exists")
    check(plan.moves == [("C2", "area_black"), ("C3", "area_black")], f"C2 first: {plan.moves}")
    used = [sorted(t.predicate for t in s.expression.triples) for s in plan.steps]
    check(used == [["hasDigit", "isA", "isInArea"], ["hasColor", "isA", "isInArea"]], f"relations {used}")
    check(sum(s.relations for s in plan.steps) == 6 and plan.cost == 8.0, f"6 relations, cost {plan.cost}")
    initial = dict(d.initial)
    c3_first = d.refer_in(initial, "C3")
    c2_after = d.refer_in({**initial, "C3": "area_black"}, "C2")
    reverse = c3_first.relations + c2_after.relations
    check(c3_first.relations == 4 and reverse == 7, f"the other order needs 7 relations, not {reverse}")
    check(
        sorted(t.predicate for t in c3_first.triples) == ["hasColor", "hasDigit", "isA", "isInArea"],
        "C3 first: type, colour, digit and area",
    )
    return plan, [f"the other order: \"{c3_first.text}\" (4), then \"{c2_after.text}\" (3): 7 relations"]


# The fixed order and destinations of the twelve cubes of ontologies/sorting/scene.ttl.
POINTING_GOAL = {
    "C1": "area_black",
    "C2": "area_white",
    "C3": "area_black",
    "C4": "area_red",
    "C5": "area_black",
    "C6": "area_red",
    "C7": "area_red",
    "C8": "area_white",
    "C9": "area_black",
    "C10": "area_white",
    "C11": "area_red",
    "C12": "area_red",
}


def pointing(kb: Client):
    """The twelve cubes of the bundled scene (agents robot and human_0), moved in a fixed
    order; pointing costs more than a simple expression (two relations) and less than a
    complex one (three or more): the robot points exactly where words are complex or fail."""
    names = {a.name for a in kb.agents()}
    if {"robot", "human_0"} <= names:
        robot, human = "robot", "human_0"
    else:
        robot, human = make_agents(kb, "pointing", (ROOT / "ontologies/sorting/scene.ttl").read_text())
    order = sorted(POINTING_GOAL, key=lambda c: int(c[1:]))
    d = Sorting(kb, robot, human, POINTING_GOAL, order=order, pointing_cost=2.5)
    plan = d.plan()
    check(plan is not None and plan.moves == [(c, POINTING_GOAL[c]) for c in order], "the fixed order")
    for s in plan.steps:
        complex_words = not s.expression.success or s.relations >= 3
        check((s.kind == "point") == complex_words, f"{s.cube}: {s.kind} with {s.relations} relations")
    kinds = "".join("P" if s.kind == "point" else "S" for s in plan.steps)
    check(kinds == "SPPSPPSPPSPP", f"say/point pattern {kinds}")
    check(plan.cost == 4 * 3.0 + 8 * 3.5, f"cost {plan.cost}")
    return plan, [f"S = words, P = pointing: {kinds}"]


CASES = [
    ("1. Deadlock prevention", deadlock),
    ("2. Swap through the white area", swap),
    ("3. Communication complexity: 6 relations rather than 7", complexity),
    ("4. Pointing versus words, twelve cubes in a fixed order", pointing),
]


def cleanup(kb: Client) -> None:
    """Deletes the agents the cases made."""
    for case in ("deadlock", "swap", "complexity", "pointing"):
        for name in (f"{case}_human", f"{case}_robot"):
            try:
                kb.delete_agent(name)
            except NotFound:
                pass


__all__ = ["CASES", "CaseFailed", "Plan", "cleanup"]
