// The REG explorer: an object picked in a list, in the graph of the hearer's beliefs or in
// the top-down view of kbreg's geometry; what the robot would say to each hearer (Reg/Refer
// in the hearer's beliefs, with the options filled in), on the agents or under a typed-in
// hypothetical change; cost, nodes and time; on failure the distractors and why each is left;
// the next-best expressions (Reg/Next). Several typed states (separated by `---`) are sent
// as one ReferStream, each state's answer shown as it arrives.

import { byId, fill, h, say, num } from "./dom.js";
import * as api from "./api.js";
import { drawGraph, mark } from "./graph.js";
import { apiName, valueText } from "./entity.js";
import { parseStates, locate, OverlayError } from "./overlay.js";
import { readOptions, OptionsError } from "./options.js";
import { TopDown } from "./topdown.js";

const META_CLASSES = [
  "owl:Class", "rdfs:Class", "owl:ObjectProperty", "owl:DatatypeProperty", "owl:AnnotationProperty",
  "rdf:Property", "owl:TransitiveProperty", "owl:SymmetricProperty", "owl:FunctionalProperty",
  "owl:InverseFunctionalProperty", "owl:AsymmetricProperty", "owl:ReflexiveProperty",
  "owl:IrreflexiveProperty", "owl:Ontology", "owl:NamedIndividual", "owl:Restriction", "rdfs:Datatype",
  "owl:AllDisjointClasses", "owl:AllDifferent",
].join(", ");

/** The individuals of an agent, with a type and a label each. */
const OBJECTS = `SELECT ?x (SAMPLE(?t) AS ?type) (SAMPLE(?l) AS ?label) WHERE {
  ?x a ?t . FILTER (isIRI(?x) && ?t NOT IN (${META_CLASSES}))
  FILTER NOT EXISTS { ?x a ?sub . ?sub rdfs:subClassOf ?t . FILTER (?sub != ?t) }
  OPTIONAL { ?x rdfs:label ?l }
} GROUP BY ?x ORDER BY ?x LIMIT 5000`;

/** Relations between IRIs, without those only lifted to a super-property. */
const RELATIONS = `SELECT DISTINCT ?s ?p ?o WHERE {
  ?s ?p ?o . FILTER (isIRI(?o) && ?p != rdf:type)
  FILTER NOT EXISTS { ?s ?q ?o . ?q rdfs:subPropertyOf ?p . FILTER (?q != ?p) }
} LIMIT 5000`;

const MAX_WHY = 6;

export class RegView {
  constructor({ onEntity }) {
    this.onEntity = onEntity;
    this.status = byId("reg-status");
    this.answers = byId("reg-answers");
    this.target = byId("reg-target");
    this.objects = []; // [{iri, name, type, label}]
    this.cy = null;
    this.view = "list";
    this.loadedFor = null;
    this.topdown = new TopDown(byId("reg-top"), (name) => this.pick(name));
    byId("reg-form").addEventListener("submit", (e) => {
      e.preventDefault();
      this.refer();
    });
    byId("reg-filter").addEventListener("input", () => this.showList());
    for (const radio of document.querySelectorAll('input[name="reg-view"]')) {
      radio.addEventListener("change", () => this.setView(radio.value));
    }
  }

  hearers() {
    return [...byId("reg-hearers").querySelectorAll("input:checked")].map((i) => i.value);
  }

  setAgents(names) {
    const was = new Set(this.hearers());
    const first = was.size === 0;
    const fieldset = byId("reg-hearers");
    fill(
      fieldset,
      h("legend", {}, "Hearers"),
      names.map((n) =>
        h("label", { class: "check" }, h("input", { type: "checkbox", value: n, checked: first || was.has(n), onchange: () => this.load() }), ` ${n}`),
      ),
    );
  }

  /** The agent whose objects are listed: the first hearer. */
  source() {
    return this.hearers()[0];
  }

  async load() {
    const agent = this.source();
    if (!agent) return;
    this.loadedFor = agent;
    try {
      const rows = await api.select(agent, OBJECTS);
      this.objects = rows.map((r) => ({
        iri: r.x.value,
        name: apiName(r.x.value),
        type: r.type ? apiName(r.type.value) : "",
        label: r.label ? r.label.value : "",
      }));
      this.objects.sort((a, b) => a.name.localeCompare(b.name, "en", { numeric: true }));
      fill(byId("reg-target-list"), this.objects.map((o) => h("option", { value: o.name }, o.type)));
      this.showList();
      if (this.view === "graph") await this.showGraph();
      if (this.view === "top") await this.topdown.load(agent, this.objects, this.overlay());
    } catch (e) {
      say(this.status, `cannot list ${agent}'s objects: ${e.message}`, "error");
    }
  }

  setView(view) {
    this.view = view;
    byId("reg-list-view").hidden = view !== "list";
    byId("reg-graph-view").hidden = view !== "graph";
    byId("reg-top-view").hidden = view !== "top";
    if (view === "graph") this.showGraph();
    if (view === "top") this.topdown.load(this.source(), this.objects, this.overlay());
  }

  showList() {
    const filter = byId("reg-filter").value.trim().toLowerCase();
    const shown = this.objects.filter((o) => !filter || `${o.name} ${o.type} ${o.label}`.toLowerCase().includes(filter));
    fill(
      byId("reg-objects"),
      shown.slice(0, 500).map((o) =>
        h(
          "li",
          {},
          h(
            "button",
            { type: "button", class: "pick", "aria-pressed": String(o.name === this.target.value), onclick: () => this.pick(o.name) },
            o.name,
            h("span", { class: "small" }, ` ${o.type}${o.label ? ` “${o.label}”` : ""}`),
          ),
        ),
      ),
    );
  }

  async showGraph() {
    const agent = this.source();
    if (!agent) return;
    const known = new Set(this.objects.map((o) => o.iri));
    const rows = await api.select(agent, RELATIONS);
    const triples = rows.filter((r) => known.has(r.s.value) && known.has(r.o.value));
    this.cy = drawGraph(byId("reg-graph"), triples, { onNode: (iri) => this.pick(apiName(iri)) });
    mark(this.cy, this.iriOf(this.target.value));
  }

  iriOf(name) {
    return this.objects.find((o) => o.name === name)?.iri;
  }

  /** An object picked: its expressions. */
  pick(name) {
    this.target.value = name;
    for (const b of byId("reg-objects").querySelectorAll("button.pick")) {
      b.setAttribute("aria-pressed", String(b.firstChild.textContent === name));
    }
    this.refer();
  }

  /** Opens the view on `name` (from another view). */
  open(name) {
    this.pick(name);
  }

  /** The typed states and options, or null (and the status says why) when one is unreadable. */
  typed() {
    try {
      return { states: parseStates(byId("reg-overlay").value), ...readOptions() };
    } catch (e) {
      if (e instanceof OverlayError) say(this.status, `hypothetical change, ${e.message}`, "error");
      else if (e instanceof OptionsError) say(this.status, `options, ${e.message}`, "error");
      else throw e;
      return null;
    }
  }

  /** The first typed state as an overlay (undefined when it changes nothing). */
  overlay() {
    const first = this.typed()?.states[0];
    return first?.changes.length ? { changes: first.changes } : undefined;
  }

  async refer() {
    const target = this.target.value.trim();
    if (!target) {
      say(this.status, "pick an object first", "error");
      return;
    }
    const typed = this.typed();
    if (!typed) return;
    const { states, options, said } = typed;
    const first = states[0];
    const overlay = first.changes.length ? { changes: first.changes } : undefined;
    if (this.view === "top") this.topdown.load(this.source(), this.objects, overlay);
    const hearers = this.hearers();
    say(this.status, `referring to ${target} for ${hearers.join(", ")}…`);
    const cards = hearers.map((hearer) =>
      states.length > 1 ? this.planCard(hearer, target, states, options) : this.card(hearer, target, overlay, first.lines, options),
    );
    fill(this.answers, cards.map((c) => c.el));
    const results = await Promise.all(cards.map((c) => c.done));
    const distractors = results.flatMap((r) => r?.answer?.distractors || []);
    mark(this.cy, this.iriOf(target), distractors.map((d) => this.iriOf(d)).filter(Boolean));
    this.topdown.mark(target, distractors);
    const failed = results.filter((r) => r === null).length;
    const changes = first.changes.length;
    const under = states.length > 1 ? `, in ${states.length} hypothetical states` : overlay ? `, under ${changes} hypothetical change${changes === 1 ? "" : "s"}` : "";
    say(
      this.status,
      `${target}${under}${said.length ? ` (${said.join("; ")})` : ""}: ${hearers.length - failed} answer${hearers.length - failed === 1 ? "" : "s"}${failed ? `, ${failed} error${failed === 1 ? "" : "s"}` : ""}`,
      failed ? "error" : "ok",
    );
  }

  /**
   * One hearer's answers in several states, as a card: one ReferStream, a row per state
   * filled in as its answer arrives; `done` resolves to the first state's answer (null on
   * error).
   */
  planCard(hearer, target, states, options) {
    const rows = states.map((s, i) =>
      h("tr", {}, h("th", { scope: "row" }, `state ${i + 1}`), h("td", { class: "small" }, s.changes.length ? `${s.changes.length} change${s.changes.length === 1 ? "" : "s"}` : "as believed"), h("td", { class: "said" }, "…"), h("td", {}, ""), h("td", {}, "")),
    );
    const table = h(
      "table",
      { class: "grid compact states" },
      h("caption", { class: "small" }, `what the robot would say to ${hearer} in each state (one ReferStream)`),
      h("thead", {}, h("tr", {}, h("th", { scope: "col" }, "state"), h("th", { scope: "col" }, "changes"), h("th", { scope: "col" }, "expression"), h("th", { scope: "col" }, "cost"), h("th", { scope: "col" }, "search"))),
      h("tbody", {}, rows),
    );
    const status = h("p", { class: "small" }, "streaming…");
    const el = h("article", { class: "card", "aria-label": `what the robot would say to ${hearer}` }, h("h3", {}, `to ${hearer}`), table, status);
    const requests = states.map((s) => ({
      agent: hearer,
      defaults: options,
      states: [{ overlay: s.changes.length ? { changes: s.changes } : undefined, targets: [{ target }] }],
    }));
    const done = (async () => {
      let firstAnswer = null;
      let version = "";
      try {
        await api.referStream(requests, (i, response) => {
          version = response.version;
          const a = response.states[0].answers[0];
          if (i === 0) firstAnswer = { answer: a };
          const cells = rows[i].children;
          fill(cells[2], a.success ? `“${a.text}”` : `no expression: ${a.distractors.length} distractor${a.distractors.length === 1 ? "" : "s"} left (${a.distractors.join(", ")})`);
          cells[2].className = a.success ? "said ok" : "said failed";
          fill(cells[3], num(a.cost));
          fill(cells[4], `${a.nodes} nodes`);
        });
        fill(status, `${states.length} states answered in order, on version ${version} of ${hearer}`);
        return firstAnswer;
      } catch (e) {
        const m = /^requests\[(\d+)\]: ?(.*)$/s.exec(e.message);
        const i = m ? Number(m[1]) : -1;
        fill(status, h("span", { class: "status error" }, m ? `state ${i + 1}: ${locate(m[2].replace(/^states\[0\]\./, ""), states[i]?.lines || [])}` : e.message));
        return null;
      }
    })();
    return { el, done };
  }

  /** One hearer's answer, as a card; `done` resolves to the response (null on error). */
  card(hearer, target, overlay, lines, options) {
    const body = h("div", {}, h("p", { class: "small" }, "searching…"));
    const el = h("article", { class: "card", "aria-label": `what the robot would say to ${hearer}` }, h("h3", {}, `to ${hearer}`), body);
    const done = (async () => {
      try {
        // the search resumes for the next-best in the optimal style only (the server says so)
        const resumable = !options?.style;
        const r = await api.call("Reg/Refer", { agent: hearer, target, overlay, options, keepCursor: resumable });
        fill(body, this.answer(r.answer, r._ms, r.version, overlay));
        const alternatives = h("ol", { class: "alternatives", "aria-label": `next-best expressions for ${hearer}` });
        const next = h("button", { type: "button" }, "Next-best expression");
        next.addEventListener("click", async () => {
          try {
            const n = await api.call("Reg/Next", { cursor: r.cursor });
            if (n.answer.exhausted && !n.answer.success) {
              alternatives.append(h("li", { class: "small" }, "no other expression"));
              next.disabled = true;
            } else {
              alternatives.append(h("li", {}, this.answer(n.answer, n._ms, n.version, overlay, true)));
            }
          } catch (e) {
            alternatives.append(h("li", { class: "status error" }, e.message));
            next.disabled = true;
          }
        });
        if (r.answer.success && r.cursor) body.append(h("div", { class: "row" }, next), alternatives);
        else if (r.answer.success) body.append(h("p", { class: "small" }, "next-best expressions are searched in the optimal style"));
        if (!r.answer.success && r.answer.distractors.length) body.append(await this.why(hearer, target, r.answer, overlay, options));
        return r;
      } catch (e) {
        fill(body, h("p", { class: "status error" }, locate(e.message, lines)));
        return null;
      }
    })();
    return { el, done };
  }

  answer(a, ms, version, overlay, brief = false) {
    const verdict = a.success ? "" : a.budgetExhausted ? "search stopped at its budget: " : "no expression refers to it alone: ";
    return h(
      "div",
      { class: a.success ? "answer ok" : "answer failed" },
      h("p", { class: "said" }, verdict, a.text ? `“${a.text}”` : "(nothing to say)"),
      h(
        "p",
        { class: "small" },
        `cost ${num(a.cost)} · ${a.nodes} search nodes · ${num(ms)} ms${brief ? "" : ` · version ${version}${overlay ? " + hypothetical change" : ""}`}${a.named ? " · named by its label" : ""}`,
      ),
      brief
        ? null
        : h(
            "table",
            { class: "grid compact" },
            h("caption", { class: "small" }, "the expression"),
            h("tbody", {}, a.triples.map((t) => h("tr", {}, h("td", {}, t.subject), h("td", {}, t.predicate), h("td", {}, t.object), t.object.startsWith("?") ? h("td", { class: "small" }, `${t.object} is ${t.objectEntity}`) : null))),
          ),
    );
  }

  /**
   * Why each distractor is left: it fits every part of the best partial expression, and the
   * facts of the target it lacks (in the hearer's beliefs) are none, or not ones REG may say.
   */
  async why(hearer, target, a, overlay, options) {
    const unusable = new Set(options?.unusableProperties || []);
    const usable = options?.usableProperties || [];
    const describe = (entity) => api.call("Facts/Describe", { agent: hearer, entity, overlay }).catch(() => null);
    const facts = (d) =>
      new Set([
        ...(d?.outgoing || []).filter((f) => f.direct).map((f) => `${f.predicate} ${valueText(f.object)}`),
        ...(d?.types || []).map((t) => `isA ${t.className}`),
      ]);
    const shown = a.distractors.slice(0, MAX_WHY);
    const [mine, ...theirs] = await Promise.all([describe(target), ...shown.map(describe)]);
    const own = facts(mine);
    const items = shown.map((d, i) => {
      const other = facts(theirs[i]);
      const lacks = [...own].filter((f) => !other.has(f));
      const fits = a.triples.length ? `fits all of “${a.text}”` : "fits an empty description";
      const barred = lacks.filter((f) => unusable.has(f.split(" ")[0]) || (usable.length && !usable.includes(f.split(" ")[0]) && !f.startsWith("isA ")));
      const because = !lacks.length
        ? `${hearer} believes nothing of ${target} that ${d} lacks`
        : barred.length === lacks.length
          ? `${target} has ${barred.slice(0, 4).join("; ")}, which ${d} lacks, but the options bar ${barred.length === 1 ? "that property" : "those properties"} for this hearer`
          : `${target} has ${lacks.slice(0, 4).join("; ")}${lacks.length > 4 ? "…" : ""}, which ${d} lacks, but REG may not say it here (unusable or unlabelled property, or beyond the budget)`;
      return h(
        "li",
        {},
        h("button", { type: "button", class: "iri", onclick: () => this.onEntity(d, hearer) }, d),
        `: ${fits}; ${because}`,
      );
    });
    return h(
      "div",
      { class: "why" },
      h("h4", {}, `${a.distractors.length} distractor${a.distractors.length === 1 ? "" : "s"} left, and why`),
      h("ul", {}, items, a.distractors.length > shown.length ? h("li", { class: "small" }, `and ${a.distractors.length - shown.length} more: ${a.distractors.slice(MAX_WHY).join(", ")}`) : null),
    );
  }

  /** An agent changed: the objects are listed again and the answers recomputed. */
  changed(agent) {
    if (!this.hearers().includes(agent)) return;
    if (agent === this.source()) this.load();
    if (this.target.value) this.refer();
  }
}
