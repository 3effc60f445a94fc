"""The director task (Keysar et al. 2000; Buisan 2021, ch. 5) on a kbreg server, both roles,
checked end to end:

- the robot as **director**: its instructions are referring expressions in the *human's*
  beliefs (what the human can see, in the human's frame), and the moves are ordered so that
  the instructions stay shortest (one order makes a ball unreferable, another costs a word
  more);
- the robot as **receiver**: what the human says is interpreted in the human's beliefs ("the
  small apple" is the smallest apple the human sees, not the smaller one hidden from them),
  with clarification questions ("Do you mean ... or ...?") until one object remains.

    cargo run --release -- serve &            # prints its address
    python examples/director/run_director.py --addr 127.0.0.1:50051

Exit status 0 when every check holds.
"""

from __future__ import annotations

import argparse
import itertools
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

import scene  # noqa: E402
from kbreg import Client, KbregError, Pointing, Receiver, add, replace  # noqa: E402
from scene import HUMAN, ROBOT  # noqa: E402


class CaseFailed(AssertionError):
    """A check of the case study does not hold."""


def check(ok: bool, what: str) -> None:
    if not ok:
        raise CaseFailed(what)


def compartment_of(name: str) -> str:
    return next(k for o, _, _, _, k in scene.OBJECTS if o == name)


# -- the robot as director ---------------------------------------------------------------

# the task: the robot takes the cup out of a compartment closed on the human's side and puts
# it in the bottom centre one (the human sees it appear); the human moves the other cup and
# the two red balls
MOVES = [
    ("robot", "cup_1", "k_B_C"),
    ("human", "cup_2", "k_T_L"),
    ("human", "ball_1", "k_B_C"),
    ("human", "ball_2", "k_M_R"),
]


def move_changes(who: str, obj: str, dest: str, known_to_human: set) -> tuple:
    """The move's changes to the robot's beliefs and to the human's: an object the human did
    not see appears in theirs."""
    robot = [replace(obj, "isInCompartment", [dest])]
    if obj in known_to_human:
        return robot, [replace(obj, "isInCompartment", [dest])]
    _, cls, colour, _, _ = next(o for o in scene.OBJECTS if o[0] == obj)
    human = [add(obj, "isA", cls), add(obj, "isInCompartment", dest)]
    if colour:
        human.append(add(obj, "hasColor", colour))
    return robot, human


def plan_cost(kb: Client, order) -> tuple:
    """The instructions of an order of the moves, in the human's beliefs as they change: each
    costs 1 + its expression's REG cost; `None` when an object cannot be referred to."""
    known = {o for o, _, _, _, k in scene.OBJECTS if k not in scene.CLOSED_FOR_HUMAN}
    human_changes: list = []
    steps = []
    total = 0.0
    for who, obj, dest in order:
        if who == "human":
            e = kb.refer(HUMAN, obj, overlay=human_changes)
            if not e.success:
                return None, steps + [(who, obj, dest, e)]
            total += 1 + e.cost
            steps.append((who, obj, dest, e))
        else:
            steps.append((who, obj, dest, None))
        _, h = move_changes(who, obj, dest, known)
        human_changes = human_changes + h
        known.add(obj)
    return total, steps


def instruction(step) -> str:
    who, obj, dest, e = step
    where = scene.compartment_label(dest, human=True)
    if who == "robot":
        return f"[the robot puts {obj} in {where}]"
    return f"Take {e.text} and put it in {where}."


def director(kb: Client) -> list:
    notes = []
    # REG in the human's perspective: the robot's own words would send the human elsewhere
    own = kb.refer(ROBOT, "cup_2")
    theirs = kb.refer(HUMAN, "cup_2")
    check(own.text == "the cup in the middle right compartment", f"the robot's own words: {own.text}")
    check(theirs.text == "the cup" and theirs.cost < own.cost, f"the human's: {theirs.text}")
    misread = kb.interpret(HUMAN, own.text)
    check(misread.outcome == "nothing" and misread.closest == ["cup_2"], f"the robot's words, heard: {misread.message}")
    notes.append(
        f'robot\'s own words for cup_2: "{own.text}" (the human\'s middle right compartment is closed to them: '
        f'{misread.outcome}); in the human\'s perspective: "{theirs.text}"'
    )
    # every order of the moves, in the human's changing beliefs
    results = []
    for order in itertools.permutations(MOVES):
        cost, steps = plan_cost(kb, order)
        results.append((cost, order, steps))
    feasible = [r for r in results if r[0] is not None]
    best_cost, best_order, best_steps = min(feasible, key=lambda r: r[0])
    worst_cost = max(r[0] for r in feasible)
    infeasible = [r for r in results if r[0] is None]
    names = [o for _, o, _ in best_order]
    check(best_cost == 8.0, f"the shortest instructions cost 8, got {best_cost}")
    check(names.index("cup_2") < names.index("cup_1"), "the cup is named before the other one appears")
    check(names.index("ball_2") < names.index("ball_1"), "ball_2 moves before ball_1 joins its compartment")
    check(worst_cost == 9.0, f"naming the cup after the robot's move costs a word more: {worst_cost}")
    check(len(infeasible) == 12, f"12 orders make a ball unreferable, got {len(infeasible)}")
    _, blocked = plan_cost(kb, [MOVES[2], MOVES[3], MOVES[0], MOVES[1]])
    stuck = blocked[-1][3]
    check(not stuck.success and stuck.distractors == ["ball_1"], "ball_1 first: the red balls share a compartment")
    print("  director: the instructions, in the order that keeps them shortest (cost %g):" % best_cost)
    for s in best_steps:
        print("    " + instruction(s))
    # each instruction is understood as meant, in the human's beliefs at its turn
    known = {o for o, _, _, _, k in scene.OBJECTS if k not in scene.CLOSED_FOR_HUMAN}
    changes: list = []
    for who, obj, dest, e in best_steps:
        if e is not None:
            heard = Receiver(kb, HUMAN, overlay=changes).hear(e.text)
            check(heard.entity == obj, f"{e.text!r} is heard as {heard.entities}")
        changes += move_changes(who, obj, dest, known)[1]
        known.add(obj)
    notes.append(f"{len(infeasible)} of 24 orders put both red balls in one compartment; the others cost 8 or 9")
    return notes


# -- the robot as receiver ---------------------------------------------------------------


def receiver(kb: Client) -> list:
    notes = []
    # the robot's own perspective picks the wrong apple: the smallest it sees is hidden
    own = kb.interpret(ROBOT, "the small apple")
    theirs = kb.interpret(HUMAN, "the small apple")
    check(own.entity == "apple_s", f"the robot's own smallest apple: {own.entities}")
    check(compartment_of("apple_s") in scene.CLOSED_FOR_HUMAN, "apple_s is hidden from the human")
    check(theirs.entity == "apple_m", f"the human's small apple: {theirs.entities}")
    notes.append('"the small apple": the robot\'s own beliefs give apple_s (hidden from the human), the human\'s apple_m')
    own = kb.interpret(ROBOT, "the green cup")
    theirs = kb.interpret(HUMAN, "the green cup")
    check(own.ambiguous and theirs.entity == "cup_2", "the hidden cup is no candidate for the human")
    # a clarification dialogue of two turns, in the human's frame
    ear = Receiver(kb, HUMAN)
    heard = ear.hear("the red cube")
    check(heard.ambiguous, heard.message)
    check(
        heard.question == "Do you mean the cube in the bottom right compartment or the cube in the centre compartment?",
        f"question: {heard.question}",
    )
    print(f'  receiver: "the red cube" → {heard.question}')
    heard = ear.answer("the one in the bottom right compartment")
    check(heard.resolved and heard.entity == "cube_1", heard.message)
    robot_words = kb.refer(ROBOT, "cube_1").text
    check(robot_words == "the cube in the bottom left compartment", robot_words)
    print(f'    "the one in the bottom right compartment" → {heard.entity} (the robot\'s "{robot_words}")')
    # three candidates, two questions: the supervisor's loop
    replies = iter(["the red one", "the one in the centre compartment"])
    asked = []

    def ask(question, _heard):
        asked.append(question)
        return next(replies)

    heard = Receiver(kb, HUMAN).resolve("the cube", ask)
    check(heard.resolved and heard.entity == "cube_2" and len(asked) == 2, heard.message)
    for q in asked:
        print(f"    {q}")
    print(f"    → {heard.entity}")
    # a gesture settles it too
    ear.hear("the red cube")
    check(ear.answer(Pointing("cube_2")).entity == "cube_2", "pointing")
    notes.append("clarification: two turns for two red cubes, two questions for three cubes, or a gesture")
    return notes


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--addr", default="127.0.0.1:50051", help="the kbreg server")
    args = parser.parse_args()
    kb = Client(args.addr)
    kb.wait_ready()
    scene.create_agents(kb)
    failed = 0
    try:
        for title, role in [("The robot as director", director), ("The robot as receiver", receiver)]:
            print(title)
            try:
                for n in role(kb):
                    print(f"  ({n})")
            except (CaseFailed, KbregError) as e:
                failed += 1
                print(f"  FAILED: {e}")
            print()
    finally:
        scene.cleanup(kb)
    print(f"director task: {2 - failed} roles passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
