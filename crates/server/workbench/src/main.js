// The workbench page: tabs, the agents and their versions (followed live), and the views.

import { byId, fill, h } from "./dom.js";
import * as api from "./api.js";
import { setPrefixes } from "./terms.js";
import { SparqlView } from "./sparql.js";
import { DiffView } from "./diff.js";
import { RegView } from "./reg.js";
import { InterpretView } from "./interpret.js";
import { AgentsView } from "./agents.js";
import { EntityPanel } from "./entity.js";

const TABS = ["sparql", "diff", "reg", "interpret", "agents"];

function select(tab, focus = false) {
  for (const t of TABS) {
    const button = byId(`tab-${t}`);
    const on = t === tab;
    button.setAttribute("aria-selected", String(on));
    button.tabIndex = on ? 0 : -1;
    byId(`panel-${t}`).hidden = !on;
    if (on && focus) button.focus();
  }
  history.replaceState(null, "", `#${tab}`);
}

function setUpTabs() {
  TABS.forEach((t, i) => {
    const button = byId(`tab-${t}`);
    button.addEventListener("click", () => select(t));
    button.addEventListener("keydown", (e) => {
      const step = { ArrowRight: 1, ArrowLeft: -1 }[e.key];
      if (step) select(TABS[(i + step + TABS.length) % TABS.length], true);
      else if (e.key === "Home") select(TABS[0], true);
      else if (e.key === "End") select(TABS[TABS.length - 1], true);
      else return;
      e.preventDefault();
    });
  });
  const wanted = location.hash.slice(1);
  select(TABS.includes(wanted) ? wanted : "sparql");
}

function askToken(why) {
  const dialog = byId("token-dialog");
  fill(byId("token-why"), why || "Every call needs a bearer token (kbreg serve --tokens).");
  byId("token-input").value = "";
  dialog.showModal();
  return new Promise((resolve) => {
    const done = (token) => {
      dialog.close();
      byId("token-form").onsubmit = null;
      byId("token-cancel").onclick = null;
      resolve(token);
    };
    byId("token-form").onsubmit = (e) => {
      e.preventDefault();
      done(byId("token-input").value.trim() || null);
    };
    byId("token-cancel").onclick = () => done(null);
  });
}

async function start() {
  setUpTabs();
  api.onTokenNeeded(askToken);
  let names = [];
  const entity = new EntityPanel({
    agents: () => names,
    onRefer: (n) => {
      select("reg");
      reg.open(n);
    },
    onCompare: (n) => {
      select("diff");
      diff.run(n);
    },
  });
  const onEntity = (iri, agent) => entity.show(iri, agent);
  const sparql = new SparqlView({ onEntity });
  const diff = new DiffView({ onEntity });
  const reg = new RegView({ onEntity });
  const interpret = new InterpretView({ onEntity });
  const views = [sparql, diff, reg, interpret, new AgentsView()];
  const versions = new Map();

  const onAgents = (agents) => {
    const now = agents.map((a) => a.name);
    const changed = agents.filter((a) => versions.has(a.name) && versions.get(a.name) !== a.version).map((a) => a.name);
    const listChanged = now.join() !== names.join();
    fill(
      byId("agents"),
      agents.map((a) =>
        h("li", { class: changed.includes(a.name) ? "agent changed" : "agent" }, h("span", { class: "name" }, a.name), " ", h("span", { class: "version", title: "version" }, `v${a.version}`)),
      ),
    );
    versions.clear();
    agents.forEach((a) => versions.set(a.name, a.version));
    if (listChanged) {
      names = now;
      views.forEach((v) => v.setAgents(names));
      if (!reg.loadedFor || !names.includes(reg.loadedFor)) reg.load();
    }
    for (const a of changed) views.forEach((v) => v.changed?.(a));
  };
  api.followAgents(onAgents, (up, why) => {
    byId("live").textContent = up ? "live: changes appear as they happen" : why ? `not following changes: ${why}` : "reconnecting…";
    byId("live").className = up ? "live up" : "live down";
  });
  try {
    const prefixes = await api.getJson("/api/prefixes");
    setPrefixes({ ...prefixes.known, ...prefixes.declared });
    sparql.setPrefixes(prefixes);
  } catch (e) {
    byId("live").textContent = e.message;
  }
}

document.addEventListener("DOMContentLoaded", start);
