// Hypothetical changes as a person types them, one per line, into the API's overlay:
//   + S P O     adds a fact          - S P O     removes one
//   = S P O…    replaces every asserted value of (S, P) (none: removes them all)
//   @ S x y z [qx qy qz qw]   places S (a posed object) there, in the frame its pose is in
// A line `---` separates hypothetical states (a plan's), each answered on its own.
// An object is a name (`area_red`, `dul:Region`, `<http://…>`) or a literal: "5", "5"^^xsd:int,
// "red"@en, or a bare number.

const TOKEN = /\s*("(?:[^"\\]|\\.)*"(?:@[A-Za-z0-9-]+|\^\^\S+)?|<[^>]*>|\S+)/y;

function tokens(line) {
  const out = [];
  TOKEN.lastIndex = 0;
  let m;
  while (TOKEN.lastIndex < line.length && (m = TOKEN.exec(line))) out.push(m[1]);
  return out;
}

function name(token) {
  return token.startsWith("<") && token.endsWith(">") ? token.slice(1, -1) : token;
}

/** A value of the API (`{entity}` or `{literal}`) from what was typed. */
export function value(token) {
  const m = /^"((?:[^"\\]|\\.)*)"(?:@([A-Za-z0-9-]+)|\^\^(\S+))?$/.exec(token);
  if (m) {
    const text = JSON.parse(`"${m[1]}"`);
    return { literal: { value: text, datatype: m[3] ? name(m[3]) : "", language: m[2] || "" } };
  }
  if (/^[+-]?\d+$/.test(token)) return { literal: { value: token, datatype: "xsd:integer", language: "" } };
  if (/^[+-]?\d*\.\d+(e[+-]?\d+)?$/i.test(token)) return { literal: { value: token, datatype: "xsd:double", language: "" } };
  return { entity: name(token) };
}

/** A line the parser could not read, with its number (from 1). */
export class OverlayError extends Error {
  constructor(line, message) {
    super(`line ${line}: ${message}`);
    this.line = line;
  }
}

/**
 * The changes typed in `text`, each with the line it came from: {changes, lines}.
 * Empty lines and lines starting with `#` are skipped.
 */
export function parseOverlay(text, first = 0) {
  const changes = [];
  const lines = [];
  text.split("\n").forEach((raw, at) => {
    const i = at + first;
    const line = raw.trim();
    if (!line || line.startsWith("#")) return;
    const op = line[0];
    if (!"+-=@".includes(op)) {
      throw new OverlayError(i + 1, `starts with \`${op}\`: use + (add), - (remove), = (replace) or @ (place)`);
    }
    const t = tokens(line.slice(1));
    if (op === "@") {
      const numbers = t.slice(1).map(Number);
      if (!t.length || ![3, 7].includes(numbers.length) || !numbers.every(Number.isFinite)) {
        throw new OverlayError(i + 1, "@ needs an object, then x y z (and a quaternion qx qy qz qw, or none to keep its rotation)");
      }
      changes.push({ place: { subject: name(t[0]), translation: numbers.slice(0, 3), rotation: numbers.slice(3) } });
    } else if (op === "=") {
      if (t.length < 2) throw new OverlayError(i + 1, "= needs a subject and a property, then the new values");
      changes.push({ replace: { subject: name(t[0]), predicate: name(t[1]), values: t.slice(2).map(value) } });
    } else {
      if (t.length !== 3) throw new OverlayError(i + 1, `${op} needs a subject, a property and an object (got ${t.length} words)`);
      const triple = { subject: name(t[0]), predicate: name(t[1]), object: value(t[2]) };
      changes.push(op === "+" ? { add: triple } : { remove: triple });
    }
    lines.push(i + 1);
  });
  return { changes, lines };
}

/**
 * The hypothetical states typed in `text`, separated by lines `---`: [{changes, lines}], one
 * per state (a single state when there is no separator; line numbers count from the text's
 * first line).
 */
export function parseStates(text) {
  const states = [];
  let block = [];
  let first = 0;
  text.split("\n").forEach((raw, i) => {
    if (raw.trim() === "---") {
      states.push(parseOverlay(block.join("\n"), first));
      block = [];
      first = i + 1;
    } else {
      block.push(raw);
    }
  });
  states.push(parseOverlay(block.join("\n"), first));
  return states;
}

/** A server message naming `overlay.changes[N]…`, with N replaced by the line it came from. */
export function locate(message, lines) {
  return message.replace(/overlay\.changes\[(\d+)\]/g, (all, n) => (lines[Number(n)] ? `${all} (line ${lines[Number(n)]})` : all));
}
