"""The director task (Keysar et al. 2000; Buisan 2021, ch. 5) as kbreg agents: a robot and a
human on either side of a shelf of 3 × 3 compartments, three of them closed on the human's
side. Each agent's beliefs hold only what it can see, in its own frame: the compartment the
robot calls "the top left compartment" is the human's "top right" one.

The robot's own beliefs (`ROBOT`) and its estimate of the human's (`HUMAN`) are written from
one scene table, so that what each can see is the only difference between them.
"""

from __future__ import annotations

import pathlib

from kbreg import Client, NotFound

HERE = pathlib.Path(__file__).resolve().parent
ROBOT, HUMAN = "director_robot", "director_human"

ROWS = {"T": "top", "M": "middle", "B": "bottom"}
# columns as the robot sees them; the human, facing it, sees them mirrored
COLUMNS = {"L": "left", "C": "centre", "R": "right"}
MIRROR = {"L": "R", "C": "C", "R": "L"}

# closed on the human's side: the robot sees into them, the human does not
CLOSED_FOR_HUMAN = {"k_T_C", "k_M_L", "k_B_R"}

# (object, class, colour or None, diameter in cm or None, compartment in the robot's frame)
OBJECTS = [
    ("ball_1", "Ball", "red", None, "k_T_L"),
    ("cup_1", "Cup", "green", None, "k_T_C"),
    ("apple_m", "Apple", None, 6.0, "k_T_R"),
    ("cube_3", "Cube", "yellow", None, "k_T_R"),
    ("apple_s", "Apple", None, 4.0, "k_M_L"),
    ("ball_3", "Ball", "blue", None, "k_M_C"),
    ("cube_2", "Cube", "red", None, "k_M_C"),
    ("cup_2", "Cup", "green", None, "k_M_R"),
    ("apple_l", "Apple", None, 9.0, "k_B_L"),
    ("cube_1", "Cube", "red", None, "k_B_L"),
    ("ball_2", "Ball", "red", None, "k_B_C"),
    ("cube_4", "Cube", "blue", None, "k_B_R"),
]


def compartment_label(k: str, human: bool) -> str:
    """"the top left compartment", in the robot's frame or the human's (columns mirrored); the
    middle one is "the centre compartment"."""
    _, row, col = k.split("_")
    if human:
        col = MIRROR[col]
    if (row, col) == ("M", "C"):
        return "the centre compartment"
    return f"the {ROWS[row]} {COLUMNS[col]} compartment"


def object_facts(name: str, cls: str, colour, diameter, compartment: str) -> str:
    facts = [f":{name} a :{cls}"]
    if colour:
        facts.append(f":hasColor :{colour}")
    if diameter is not None:
        facts.append(f':hasDiameter "{diameter}"^^xsd:double')
    facts.append(f":isInCompartment :{compartment}")
    return " ; ".join(facts) + " ."


def beliefs(human: bool) -> str:
    """The Turtle of one agent's beliefs: every compartment (each can see the whole shelf),
    labelled in the agent's frame, and the objects it can see."""
    lines = [
        "@prefix : <http://kbreg.org/onto#> .",
        "@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .",
        "@prefix xsd: <http://www.w3.org/2001/XMLSchema#> .",
    ]
    for row in ROWS:
        for col in COLUMNS:
            k = f"k_{row}_{col}"
            lines.append(f':{k} a :Compartment ; rdfs:label "{compartment_label(k, human)}"@en .')
    for name, cls, colour, diameter, k in OBJECTS:
        if human and k in CLOSED_FOR_HUMAN:
            continue
        lines.append(object_facts(name, cls, colour, diameter, k))
    return "\n".join(lines) + "\n"


def create_agents(kb: Client) -> None:
    """Creates (afresh) the robot and its estimate of the human."""
    cleanup(kb)
    vocabulary = (HERE / "vocabulary.ttl").read_text(encoding="utf-8")
    kb.create_agent(ROBOT, texts={"vocabulary.ttl": vocabulary, "robot.ttl": beliefs(human=False)})
    kb.create_agent(HUMAN, texts={"vocabulary.ttl": vocabulary, "human.ttl": beliefs(human=True)})


def cleanup(kb: Client) -> None:
    for name in (ROBOT, HUMAN):
        try:
            kb.delete_agent(name)
        except NotFound:
            pass
