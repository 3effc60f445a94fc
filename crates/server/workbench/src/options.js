// The REG explorer's options, as a person fills them in, → the API's RegOptions (proto3
// JSON): the style, the usable and unusable property roots, property costs ("hasColor=3,
// isInArea=0.5"), the cost of a type, a node budget, completeness, lifted comparison.

import { byId } from "./dom.js";

/** A field that could not be read, with what is wrong. */
export class OptionsError extends Error {}

/** Names separated by commas or spaces. */
function names(text) {
  return text.split(/[\s,]+/).map((s) => s.trim()).filter(Boolean);
}

/** "hasColor=3, isInArea=0.5" → {hasColor: 3, isInArea: 0.5}. */
export function parseCosts(text) {
  const costs = {};
  for (const entry of text.split(/[,;\n]+/).map((s) => s.trim()).filter(Boolean)) {
    const m = /^(\S+)\s*[=:]\s*(\S+)$/.exec(entry);
    const cost = m ? Number(m[2]) : NaN;
    if (!m || !Number.isFinite(cost) || cost < 0) {
      throw new OptionsError(`property costs: \`${entry}\` is not PROPERTY=COST (a number, 0 or more)`);
    }
    costs[m[1]] = cost;
  }
  return costs;
}

function number(id, what, integer) {
  const text = byId(id).value.trim();
  if (!text) return undefined;
  const n = Number(text);
  if (!Number.isFinite(n) || n < 0 || (integer && (!Number.isInteger(n) || n < 1))) {
    throw new OptionsError(`${what}: \`${text}\` is not ${integer ? "a whole number of at least 1" : "a number, 0 or more"}`);
  }
  return n;
}

/**
 * The options as filled in: {options, said} — the RegOptions to send (undefined when all are
 * the defaults) and a few words saying which differ from them.
 */
export function readOptions() {
  const options = {};
  const said = [];
  const style = byId("reg-style").value;
  if (style !== "REG_STYLE_OPTIMAL") {
    options.style = style;
    said.push(`style ${byId("reg-style").selectedOptions[0].textContent.split(":")[0]}`);
  }
  const usable = names(byId("reg-usable").value);
  if (usable.length) {
    options.usableProperties = usable;
    said.push(`only ${usable.join(", ")}`);
  }
  const unusable = names(byId("reg-unusable").value);
  if (unusable.length) {
    options.unusableProperties = unusable;
    said.push(`not ${unusable.join(", ")}`);
  }
  const costs = parseCosts(byId("reg-costs").value);
  if (Object.keys(costs).length) {
    options.propertyCosts = costs;
    said.push(`costs ${Object.entries(costs).map(([p, c]) => `${p} ${c}`).join(", ")}`);
  }
  const typing = number("reg-typing-cost", "cost of a type", false);
  if (typing !== undefined) {
    options.typingCost = typing;
    said.push(`types cost ${typing}`);
  }
  const nodes = number("reg-max-nodes", "search nodes at most", true);
  if (nodes !== undefined) {
    options.maxNodes = String(nodes);
    said.push(`at most ${nodes} nodes`);
  }
  if (byId("reg-complete").checked) {
    options.complete = true;
    said.push("complete");
  }
  if (byId("reg-lifted").checked) {
    options.lifted = true;
    said.push("lifted");
  }
  return { options: said.length ? options : undefined, said };
}
