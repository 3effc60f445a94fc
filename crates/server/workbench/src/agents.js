// The Agents view: the agents the server holds (Agents/ListAgents), a new one (empty, a fork,
// or from files the person picks, sent inline), files loaded into one (Agents/Load), its
// reasoning profile (Agents/SetProfile), its deletion; what each load read.

import { byId, fill, h, say, setOptions } from "./dom.js";
import * as api from "./api.js";

/** The picked files as the API's inline documents. */
async function documents(input) {
  return Promise.all([...input.files].map(async (f) => ({ name: f.name, content: await f.text() })));
}

/** What a load read, in a few lines. */
function summary(loaded) {
  if (!loaded || !(loaded.sources || []).length) return [];
  const ignored = Object.entries(loaded.ignored || {});
  return [
    h("p", {}, `${loaded.statements || 0} statements read from ${(loaded.sources || []).join(", ") || "nothing"}${loaded.dialect ? ` (${loaded.dialect} names${loaded.dialectReason ? `: ${loaded.dialectReason}` : ""})` : ""}`),
    ignored.length ? h("p", { class: "small" }, `left out: ${ignored.map(([p, n]) => `${n} × ${p}`).join(", ")}`) : null,
    (loaded.importsMissing || []).length ? h("p", { class: "small" }, `imports not found: ${loaded.importsMissing.join(", ")}`) : null,
    (loaded.warnings || []).map((w) => h("p", { class: "small" }, w)),
  ];
}

export class AgentsView {
  constructor() {
    this.status = byId("agents-status");
    this.detail = byId("agents-detail");
    byId("create-form").addEventListener("submit", (e) => {
      e.preventDefault();
      this.create();
    });
    byId("load-form").addEventListener("submit", (e) => {
      e.preventDefault();
      this.loadInto();
    });
    byId("profile-form").addEventListener("submit", (e) => {
      e.preventDefault();
      this.setProfile();
    });
  }

  setAgents(names) {
    setOptions(byId("create-fork"), [{ value: "", label: "— none" }, ...names]);
    setOptions(byId("load-agent"), names);
    setOptions(byId("profile-agent"), names);
    this.list();
  }

  changed() {
    this.list();
  }

  /** The table of agents. */
  async list() {
    let agents;
    try {
      agents = (await api.call("Agents/ListAgents", {})).agents || [];
    } catch (e) {
      say(this.status, `cannot list the agents: ${e.message}`, "error");
      return;
    }
    fill(
      byId("agents-table").tBodies[0],
      agents.map((a) =>
        h(
          "tr",
          {},
          h("th", { scope: "row" }, a.name),
          h("td", {}, a.version),
          h("td", {}, `${a.assertedFacts || 0} / ${a.visibleFacts || 0}`),
          h("td", {}, a.language || ""),
          h("td", {}, a.profile || "core"),
          h("td", {}, h("button", { type: "button", "aria-label": `delete ${a.name}`, onclick: () => this.remove(a.name) }, "Delete")),
        ),
      ),
    );
  }

  async create() {
    const name = byId("create-name").value.trim();
    const forkOf = byId("create-fork").value;
    const docs = await documents(byId("create-files"));
    if (forkOf && docs.length) {
      say(this.status, "a new agent is a copy of another or made from files, not both", "error");
      return;
    }
    say(this.status, `creating ${name}…`);
    try {
      const r = await api.call("Agents/CreateAgent", { name, forkOf, documents: docs });
      say(this.status, `${r.agent.name} created${forkOf ? ` as a copy of ${forkOf}` : ""} (version ${r.agent.version})`, "ok");
      fill(this.detail, summary(r.loaded));
      byId("create-name").value = "";
      byId("create-files").value = "";
    } catch (e) {
      say(this.status, `cannot create ${name || "an agent without a name"}: ${e.message}`, "error");
    }
  }

  async loadInto() {
    const agent = byId("load-agent").value;
    const docs = await documents(byId("load-files"));
    if (!docs.length) {
      say(this.status, "pick one or more files to load", "error");
      return;
    }
    say(this.status, `loading into ${agent}…`);
    try {
      const r = await api.call("Agents/Load", { agent, documents: docs });
      say(this.status, `loaded into ${agent}: now version ${r.agent.version}`, "ok");
      fill(this.detail, summary(r.loaded));
      byId("load-files").value = "";
    } catch (e) {
      say(this.status, `cannot load into ${agent}: ${e.message}`, "error");
    }
  }

  async setProfile() {
    const agent = byId("profile-agent").value;
    const profile = byId("profile-name").value;
    try {
      const r = await api.call("Agents/SetProfile", { agent, profile });
      say(this.status, `${agent} reasons by ${r.agent.profile} now (version ${r.agent.version})`, "ok");
      fill(this.detail);
    } catch (e) {
      say(this.status, `cannot switch ${agent} to ${profile}: ${e.message}`, "error");
    }
  }

  async remove(name) {
    if (!confirm(`Delete the agent ${name} and everything it believes?`)) return;
    try {
      await api.call("Agents/DeleteAgent", { name });
      say(this.status, `${name} deleted`, "ok");
    } catch (e) {
      say(this.status, `cannot delete ${name}: ${e.message}`, "error");
    }
  }
}
