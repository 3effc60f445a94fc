// Graphs drawn with Cytoscape.js: a CONSTRUCT result, or the hearer's objects and their
// relations. Nodes are IRIs (and blank nodes); each literal is a node of its own; `rdf:type`
// edges go to class nodes drawn apart.

import cytoscape from "cytoscape";
import { shorten, termText } from "./terms.js";

const RDF_TYPE = "http://www.w3.org/1999/02/22-rdf-syntax-ns#type";

const STYLE = [
  {
    selector: "node",
    style: {
      label: "data(label)",
      "font-size": 11,
      "text-valign": "center",
      color: "#1b2733",
      "background-color": "#9cc3e6",
      width: "label",
      height: 22,
      padding: "6px",
      shape: "round-rectangle",
    },
  },
  { selector: "node.class", style: { "background-color": "#f3d9a4", shape: "ellipse" } },
  { selector: "node.literal", style: { "background-color": "#e3e3e3", shape: "rectangle" } },
  { selector: "node.selected", style: { "background-color": "#e5735c", color: "#fff" } },
  { selector: "node.distractor", style: { "background-color": "#f2b134" } },
  { selector: "node.focused", style: { "border-width": 3, "border-color": "#1d5fa8" } },
  {
    selector: "edge",
    style: {
      label: "data(label)",
      "font-size": 9,
      color: "#44515e",
      width: 1.5,
      "line-color": "#8a99a8",
      "target-arrow-color": "#8a99a8",
      "target-arrow-shape": "triangle",
      "curve-style": "bezier",
      "text-rotation": "autorotate",
      "text-background-color": "#fff",
      "text-background-opacity": 0.8,
    },
  },
  { selector: "edge.used", style: { "line-color": "#e5735c", "target-arrow-color": "#e5735c", width: 3 } },
];

function key(t) {
  return t.type === "uri" ? `<${t.value}>` : t.type === "bnode" ? `_:${t.value}` : null;
}

/**
 * Draws `triples` ({s, p, o} SPARQL JSON-like terms) into `container`; `onNode(iri)` on a
 * click on an IRI node. The graph, for marking nodes later.
 */
export function drawGraph(container, triples, { onNode }) {
  const nodes = new Map();
  const edges = [];
  const node = (t, cls) => {
    const id = key(t) ?? `lit${nodes.size}`;
    if (!nodes.has(id)) {
      nodes.set(id, {
        data: { id, label: termText(t), iri: t.type === "uri" ? t.value : null },
        classes: cls || (t.type === "literal" ? "literal" : ""),
      });
    }
    return id;
  };
  triples.forEach((t, i) => {
    const source = node(t.s);
    const isType = t.p.value === RDF_TYPE;
    const target = node(t.o, isType ? "class" : "");
    edges.push({ data: { id: `e${i}`, source, target, label: isType ? "a" : shorten(t.p.value), p: t.p.value } });
  });
  const cy = cytoscape({
    container,
    elements: [...nodes.values(), ...edges],
    style: STYLE,
    layout: { name: "cose", animate: false, randomize: false, nodeRepulsion: () => 9000, idealEdgeLength: () => 90 },
    wheelSensitivity: 0.3,
  });
  cy.on("tap", "node", (e) => {
    const iri = e.target.data("iri");
    if (iri) onNode(iri);
  });
  keyboard(container, cy, onNode);
  return cy;
}

/**
 * The graph by keyboard: focused, the arrows (and Home, End) move among the IRI nodes in the
 * order of their labels, each announced in a live line under the graph; Enter or Space picks
 * it, as a click does.
 */
function keyboard(container, cy, onNode) {
  const order = cy
    .nodes()
    .filter((n) => n.data("iri"))
    .sort((a, b) => a.data("label").localeCompare(b.data("label"), "en", { numeric: true }));
  let live = container.nextElementSibling;
  if (!live?.classList.contains("graph-focus")) {
    live = document.createElement("p");
    live.className = "small graph-focus";
    live.setAttribute("aria-live", "polite");
    container.after(live);
  }
  live.textContent = order.length ? "Focus the graph, then the arrow keys move among its nodes and Enter picks one." : "";
  container.tabIndex = 0;
  let at = -1;
  const move = (to) => {
    if (!order.length) return;
    order.removeClass("focused");
    at = (to + order.length) % order.length;
    const n = order[at];
    n.addClass("focused");
    live.textContent = `${n.data("label")} (${at + 1} of ${order.length}): Enter picks it`;
  };
  // one handler per container, however often it is drawn again
  container.onkeydown = (e) => {
    const step = { ArrowRight: 1, ArrowDown: 1, ArrowLeft: -1, ArrowUp: -1 }[e.key];
    if (step) move(at + step);
    else if (e.key === "Home") move(0);
    else if (e.key === "End") move(order.length - 1);
    else if ((e.key === "Enter" || e.key === " ") && at >= 0) onNode(order[at].data("iri"));
    else return;
    e.preventDefault();
  };
}

/** Marks the node of `iri` as selected, and those of `others` as distractors. */
export function mark(cy, iri, others = []) {
  if (!cy) return;
  cy.nodes().removeClass("selected distractor");
  cy.nodes().filter((n) => n.data("iri") === iri).addClass("selected");
  const set = new Set(others);
  cy.nodes().filter((n) => set.has(n.data("iri"))).addClass("distractor");
}
