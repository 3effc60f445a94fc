#!/usr/bin/env python3
"""Writes kitchen.ttl: a semantic map of a kitchen in the shapes KnowRob gives its maps, typed
with SOMA and DUL, as a hearer would know it (see PROVENANCE.md).

    python3 ontologies/kitchen/make_kitchen.py > ontologies/kitchen/kitchen.ttl

Standard library only; the output is deterministic.
"""

SOMA = "http://www.ease-crc.org/ont/SOMA.owl#"
DUL = "http://www.ontologydesignpatterns.org/ont/dul/DUL.owl#"
KNOWROB = "http://knowrob.org/kb/knowrob.owl#"
MAP = "http://knowrob.org/kb/iai-kitchen.owl#"

# The classes the map uses, with their super-classes as SOMA (SOMA-HOME, SOMA-OBJ) and DUL
# declare them (named super-classes only), and the English word a hearer has for them (None:
# no word; the class cannot type a reference).
CLASSES = [
    ("dul", "PhysicalObject", [], None),
    ("dul", "PhysicalArtifact", [("dul", "PhysicalObject")], None),
    ("dul", "DesignedArtifact", [("dul", "PhysicalArtifact")], None),
    ("dul", "PhysicalPlace", [("dul", "PhysicalObject")], None),
    ("dul", "Quality", [], None),
    ("dul", "Region", [], None),
    ("soma", "DesignedComponent", [("dul", "DesignedArtifact")], None),
    ("soma", "DesignedContainer", [("dul", "DesignedArtifact")], None),
    ("soma", "DesignedFurniture", [("dul", "DesignedArtifact")], None),
    ("soma", "DesignedTool", [("dul", "DesignedArtifact")], None),
    ("soma", "Appliance", [("dul", "DesignedArtifact")], None),
    ("soma", "Surface", [("soma", "DesignedFurniture"), ("dul", "PhysicalPlace")], None),
    ("soma", "Room", [("soma", "Surface")], None),
    ("soma", "Kitchen", [("soma", "Room")], "kitchen"),
    ("soma", "KitchenUnit", [("soma", "DesignedFurniture")], "kitchen unit"),
    ("soma", "Cupboard", [("soma", "DesignedContainer"), ("soma", "DesignedFurniture")], "cupboard"),
    ("soma", "KitchenCabinet", [("soma", "Cupboard")], "cabinet"),
    ("soma", "Drawer", [("soma", "DesignedComponent"), ("soma", "DesignedContainer")], "drawer"),
    ("soma", "Door", [("soma", "DesignedComponent")], "door"),
    ("soma", "DesignedHandle", [("soma", "DesignedComponent")], "handle"),
    ("soma", "Sink", [("soma", "DesignedComponent")], "sink"),
    ("soma", "Countertop", [("soma", "DesignedComponent")], "countertop"),
    ("soma", "Refrigerator", [("soma", "Appliance"), ("soma", "DesignedContainer")], "fridge"),
    ("soma", "Oven", [("soma", "Appliance"), ("soma", "DesignedContainer")], "oven"),
    ("soma", "Dishwasher", [("soma", "Appliance"), ("soma", "DesignedContainer")], "dishwasher"),
    ("soma", "TrashContainer", [("soma", "DesignedContainer")], "bin"),
    ("soma", "Tableware", [("soma", "DesignedTool")], None),
    ("soma", "Crockery", [("soma", "DesignedContainer"), ("soma", "Tableware")], None),
    ("soma", "Cutlery", [("soma", "Tableware")], None),
    ("soma", "Cup", [("soma", "Crockery")], "cup"),
    ("soma", "Bowl", [("soma", "Crockery")], "bowl"),
    ("soma", "Plate", [("soma", "Crockery")], "plate"),
    ("soma", "Spoon", [("soma", "Cutlery")], "spoon"),
    ("soma", "Fork", [("soma", "Cutlery")], "fork"),
    ("soma", "Pack", [("soma", "DesignedContainer")], None),
    ("soma", "MilkPack", [("soma", "Pack")], "milk"),
    ("soma", "PhysicalQuality", [("dul", "Quality")], None),
    ("soma", "Extrinsic", [("soma", "PhysicalQuality")], None),
    ("soma", "Color", [("soma", "Extrinsic")], "colour"),
    ("soma", "ColorRegion", [("dul", "Region")], None),
    ("soma", "Joint", [], None),
    ("soma", "FixedJoint", [("soma", "Joint")], None),
    ("soma", "MovableJoint", [("soma", "Joint")], None),
    ("soma", "PrismaticJoint", [("soma", "MovableJoint")], None),
    ("soma", "HingeJoint", [("soma", "MovableJoint")], None),
    ("soma", "RevoluteJoint", [("soma", "HingeJoint")], None),
    ("knowrob", "Map", [], None),
    ("knowrob", "SemanticEnvironmentMap", [("knowrob", "Map")], None),
]

# The properties, with their super-properties, inverse and characteristics as DUL, SOMA-OBJ
# and KnowRob declare them (dul:associatedWith, their common root, is left out: it is
# symmetric and transitive, and would relate every two things of the kitchen directly), and
# the words a hearer has for them (None: no words; the realiser falls back to the name).
PROPERTIES = [
    ("dul", "hasPart", [], ("dul", "isPartOf"), ["Transitive"], None),
    ("dul", "isPartOf", [], None, ["Transitive"], None),
    ("dul", "hasProperPart", [("dul", "hasPart")], ("dul", "isPropertPartOf"), ["Transitive"], None),
    ("dul", "isPropertPartOf", [("dul", "isPartOf")], None, ["Transitive"], None),
    ("dul", "hasComponent", [("dul", "hasProperPart")], ("dul", "isComponentOf"), [], "with"),
    ("dul", "isComponentOf", [("dul", "isPropertPartOf")], None, [], "of"),
    ("dul", "hasConstituent", [], ("dul", "isConstituentOf"), [], None),
    ("dul", "isConstituentOf", [], None, [], None),
    ("dul", "hasLocation", [], ("dul", "isLocationOf"), [], None),
    ("dul", "isLocationOf", [], None, [], None),
    ("dul", "nearTo", [], ("dul", "nearTo"), ["Symmetric"], "next to"),
    ("dul", "hasQuality", [], ("dul", "isQualityOf"), [], None),
    ("dul", "isQualityOf", [], None, [], None),
    ("dul", "hasRegion", [], ("dul", "isRegionFor"), [], "in"),
    ("dul", "isRegionFor", [], None, [], None),
    ("soma", "hasParentLink", [("dul", "hasConstituent")], ("soma", "isParentLinkOf"), [], None),
    ("soma", "isParentLinkOf", [("dul", "isConstituentOf")], None, [], None),
    ("soma", "hasChildLink", [("dul", "hasConstituent")], ("soma", "isChildLinkOf"), [], None),
    ("soma", "isChildLinkOf", [("dul", "isConstituentOf")], None, [], None),
    ("soma", "containsObject", [("dul", "isLocationOf")], ("soma", "isInsideOf"), ["Transitive"], "containing"),
    ("soma", "isInsideOf", [("dul", "hasLocation")], None, ["Transitive"], "in"),
    ("soma", "isOntopOf", [("dul", "hasLocation")], None, [], "on"),
    ("soma", "hasColor", [("dul", "hasQuality")], ("soma", "isColorOf"), [], "with"),
    ("soma", "isColorOf", [("dul", "isQualityOf")], None, [], None),
    ("knowrob", "describedInMap", [("dul", "isPartOf")], None, [], None),
]

COLOURS = ["white", "black", "steel", "wood", "red"]


class Map:
    def __init__(self):
        self.lines = []
        self.individuals = []

    def ind(self, name, cls, *facts):
        """An individual of the map: its class (prefix, name) and facts (property, object)."""
        self.individuals.append(name)
        body = [f"a owl:NamedIndividual, {cls[0]}:{cls[1]}"]
        body += [f"{p[0]}:{p[1]} {o}" for p, o in facts]
        body.append("knowrob:describedInMap map:iai_kitchen_map")
        self.lines.append(f"map:{name} " + " ;\n    ".join(body) + " .")

    def coloured(self, name, cls, colour, *facts):
        """An individual with its own colour quality (SOMA: an object has a Color, the
        Color has a ColorRegion)."""
        self.ind(name, cls, (("soma", "hasColor"), f"map:{name}_color"), *facts)
        self.ind(f"{name}_color", ("soma", "Color"), (("dul", "hasRegion"), f"map:{colour}"))

    def joint(self, name, kind, parent, child):
        """A joint between two links, as URDF maps in KnowRob have them."""
        self.ind(name, ("soma", kind),
                 (("soma", "hasParentLink"), f"map:{parent}"),
                 (("soma", "hasChildLink"), f"map:{child}"))

    def component(self, unit, name, cls, colour, handle_colour, joint, *facts):
        """A drawer or door of a unit: its joint, its handle (fixed to it), their colours."""
        self.coloured(name, ("soma", cls), colour, (("dul", "isComponentOf"), f"map:{unit}"), *facts)
        self.joint(f"{name}_joint", joint, unit, name)
        handle = f"{name}_handle"
        self.coloured(handle, ("soma", "DesignedHandle"), handle_colour,
                      (("dul", "isComponentOf"), f"map:{name}"))
        self.joint(f"{handle}_joint", "FixedJoint", name, handle)

    def drawer(self, unit, name, colour, handle_colour, *facts):
        self.component(unit, name, "Drawer", colour, handle_colour, "PrismaticJoint", *facts)

    def door(self, unit, name, colour, handle_colour, *facts):
        self.component(unit, name, "Door", colour, handle_colour, "RevoluteJoint", *facts)


def build():
    m = Map()
    m.ind("iai_kitchen", ("soma", "Kitchen"))
    inside = (("soma", "isInsideOf"), "map:iai_kitchen")
    # the sink area: the sink, the dishwasher, three drawers alike stacked at its left (the
    # upper one holds the cutlery), and the bin's drawer
    m.ind("sink_area", ("soma", "KitchenUnit"), inside)
    m.ind("sink", ("soma", "Sink"), (("dul", "isComponentOf"), "map:sink_area"))
    m.ind("sink_area_surface", ("soma", "Countertop"), (("dul", "isComponentOf"), "map:sink_area"))
    m.ind("dishwasher", ("soma", "Dishwasher"), (("dul", "isComponentOf"), "map:sink_area"))
    m.door("dishwasher", "dishwasher_door", "white", "steel")
    for level in ["upper", "middle", "bottom"]:
        m.drawer("sink_area", f"sink_area_left_{level}_drawer", "white", "steel")
    m.drawer("sink_area", "sink_area_trash_drawer", "white", "steel")
    m.ind("trash_bin", ("soma", "TrashContainer"), (("soma", "isInsideOf"), "map:sink_area_trash_drawer"))
    for i in range(3):
        m.ind(f"spoon_{i}", ("soma", "Spoon"), (("soma", "isInsideOf"), "map:sink_area_left_upper_drawer"))
    for i in range(2):
        m.ind(f"fork_{i}", ("soma", "Fork"), (("soma", "isInsideOf"), "map:sink_area_left_upper_drawer"))
    m.ind("cup_1", ("soma", "Cup"), (("soma", "isOntopOf"), "map:sink_area_surface"))
    # the oven area: the oven and its door, two drawers alike on either side of it
    m.ind("oven_area", ("soma", "KitchenUnit"), inside, (("dul", "nearTo"), "map:sink_area"))
    m.ind("oven", ("soma", "Oven"), (("dul", "isComponentOf"), "map:oven_area"))
    m.door("oven", "oven_door", "black", "steel")
    m.drawer("oven_area", "oven_area_left_drawer", "white", "steel")
    m.drawer("oven_area", "oven_area_right_drawer", "white", "steel")
    # the island: six wooden drawers with black handles; the bowls are in the left upper one,
    # the plates in the middle upper one, the others are alike
    m.ind("kitchen_island", ("soma", "KitchenUnit"), inside)
    m.ind("island_surface", ("soma", "Countertop"), (("dul", "isComponentOf"), "map:kitchen_island"))
    for side in ["left", "middle", "right"]:
        for level in ["upper", "lower"]:
            m.drawer("kitchen_island", f"kitchen_island_{side}_{level}_drawer", "wood", "black")
    for i in range(2):
        m.ind(f"bowl_{i}", ("soma", "Bowl"), (("soma", "isInsideOf"), "map:kitchen_island_left_upper_drawer"))
        m.ind(f"plate_{i}", ("soma", "Plate"), (("soma", "isInsideOf"), "map:kitchen_island_middle_upper_drawer"))
    m.ind("bowl_2", ("soma", "Bowl"), (("soma", "isOntopOf"), "map:island_surface"))
    # the fridge area: the fridge (milk inside), its door, the freezer drawer below
    m.ind("fridge_area", ("soma", "KitchenUnit"), inside, (("dul", "nearTo"), "map:oven_area"))
    m.ind("iai_fridge", ("soma", "Refrigerator"), (("dul", "isComponentOf"), "map:fridge_area"))
    m.door("iai_fridge", "iai_fridge_door", "white", "steel")
    m.drawer("fridge_area", "fridge_area_lower_drawer", "white", "steel")
    m.ind("milk_1", ("soma", "MilkPack"), (("soma", "isInsideOf"), "map:iai_fridge"))
    # wall cabinets above the sink: the first with two doors alike, the second with a red door
    # and the cups
    for i, near in [(1, "sink_area"), (2, "oven_area")]:
        m.ind(f"wall_cabinet_{i}", ("soma", "KitchenCabinet"), inside, (("dul", "nearTo"), f"map:{near}"))
    m.door("wall_cabinet_1", "wall_cabinet_1_left_door", "white", "steel")
    m.door("wall_cabinet_1", "wall_cabinet_1_right_door", "white", "steel")
    m.door("wall_cabinet_2", "wall_cabinet_2_door", "red", "steel")
    for i in range(2, 4):
        m.ind(f"cup_{i}", ("soma", "Cup"), (("soma", "isInsideOf"), "map:wall_cabinet_2"))
    return m


def main():
    m = build()
    out = [
        "# A kitchen's semantic map, as KnowRob shapes its maps (joints between links, the",
        "# map an object is described in), typed with SOMA and DUL, as a hearer knows it.",
        "# Written by ontologies/kitchen/make_kitchen.py; see PROVENANCE.md.",
        f"@prefix soma: <{SOMA}> .",
        f"@prefix dul: <{DUL}> .",
        f"@prefix knowrob: <{KNOWROB}> .",
        f"@prefix map: <{MAP}> .",
        "@prefix owl: <http://www.w3.org/2002/07/owl#> .",
        "@prefix rdfs: <http://www.w3.org/2000/01/rdf-schema#> .",
        "",
        "# Classes (named super-classes as SOMA and DUL declare them; labels: the hearer's words)",
    ]
    for ns, name, supers, word in CLASSES:
        body = ["a owl:Class"] + [f"rdfs:subClassOf {s[0]}:{s[1]}" for s in supers]
        if word:
            body.append(f'rdfs:label "{word}"@en')
        out.append(f"{ns}:{name} " + " ;\n    ".join(body) + " .")
    out += ["", "# Properties (as DUL, SOMA-OBJ and KnowRob declare them, below dul:associatedWith)"]
    for ns, name, supers, inverse, kinds, word in PROPERTIES:
        types = ", ".join(["owl:ObjectProperty"] + [f"owl:{k}Property" for k in kinds])
        body = [f"a {types}"] + [f"rdfs:subPropertyOf {s[0]}:{s[1]}" for s in supers]
        if inverse:
            body.append(f"owl:inverseOf {inverse[0]}:{inverse[1]}")
        if word:
            body.append(f'rdfs:label "{word}"@en')
        out.append(f"{ns}:{name} " + " ;\n    ".join(body) + " .")
    out += ["", "# Colour regions (named: the hearer's colour words)"]
    for c in COLOURS:
        word = {"wood": "wooden"}.get(c, c)
        out.append(f'map:{c} a owl:NamedIndividual, soma:ColorRegion ; rdfs:label "{word}"@en .')
    out += ["", "# The map",
            "map:iai_kitchen_map a owl:NamedIndividual, knowrob:SemanticEnvironmentMap ."]
    out += m.lines
    print("\n".join(out))


if __name__ == "__main__":
    main()
