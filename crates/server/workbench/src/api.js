// The listener's APIs: the JSON API (/api/kbreg.v1.SERVICE/METHOD, the gRPC calls in the
// proto3 JSON mapping; ReferStream in newline-delimited JSON; /api/space, an agent's
// geometry), the SPARQL 1.1 Protocol endpoints, the event stream. A bearer token, when the
// server wants one, is asked for once and kept for the tab (sessionStorage).

const TOKEN_KEY = "kbreg-token";

/** An answer the server refused, with its status and message. */
export class ApiError extends Error {
  constructor(status, code, message) {
    super(message);
    this.status = status;
    this.code = code;
  }
}

let askToken = async () => null;
let asking = null; // one question at a time, however many calls were refused

/** Sets the function that asks the person for a token (it resolves to one, or null). */
export function onTokenNeeded(ask) {
  askToken = ask;
}

function authHeaders() {
  const t = sessionStorage.getItem(TOKEN_KEY);
  return t ? { Authorization: `Bearer ${t}` } : {};
}

/** fetch with the token; on 401, asks for one and tries again. */
export async function authed(url, init = {}) {
  for (;;) {
    const response = await fetch(url, { ...init, headers: { ...(init.headers || {}), ...authHeaders() } });
    if (response.status !== 401) return response;
    const why = (await response.text()).trim();
    const tried = sessionStorage.getItem(TOKEN_KEY);
    if (!asking) {
      asking = askToken(tried ? `${why} (the token given was refused)` : why).then((token) => {
        if (token) sessionStorage.setItem(TOKEN_KEY, token);
        return token;
      });
      asking.finally(() => (asking = null));
    }
    const token = sessionStorage.getItem(TOKEN_KEY) !== tried ? sessionStorage.getItem(TOKEN_KEY) : await asking;
    if (!token) throw new ApiError(401, "UNAUTHENTICATED", why || "a token is needed");
  }
}

/** The error of a refused answer's text: its JSON `{code, message}`, or the plain text. */
function refusal(status, text) {
  let code = "", message = text;
  try {
    ({ code, message } = JSON.parse(text));
  } catch {
    /* a plain-text error from the listener */
  }
  return new ApiError(status, code, String(message).trim());
}

/** POSTs `body` as JSON to `path`: the decoded answer, with `_ms` (Server-Timing) added. */
export async function post(path, body) {
  const response = await authed(path, {
    method: "POST",
    headers: { "Content-Type": "application/json" },
    body: JSON.stringify(body || {}),
  });
  const text = await response.text();
  if (!response.ok) throw refusal(response.status, text);
  const answer = JSON.parse(text);
  const timing = /dur=([0-9.]+)/.exec(response.headers.get("server-timing") || "");
  answer._ms = timing ? Number(timing[1]) : null;
  return answer;
}

/**
 * A JSON API call: call("Reg/Refer", {agent, target}) → the response message, with
 * `_ms` (the server's time for the call, from Server-Timing) added.
 */
export function call(method, request) {
  return post(`/api/kbreg.v1.${method}`, request);
}

/** The geometry `agent` holds as kbreg reads it (poses in the world, shapes, viewpoint). */
export function space(agent, overlay) {
  return post("/api/space", { agent, overlay });
}

/**
 * ReferStream in newline-delimited JSON: one ReferPlanRequest per element of `requests`;
 * `onAnswer(i, response)` as each answer arrives, in order. An error line (the stream's
 * end) is thrown as an ApiError.
 */
export async function referStream(requests, onAnswer) {
  const response = await authed("/api/kbreg.v1.Reg/ReferStream", {
    method: "POST",
    headers: { "Content-Type": "application/x-ndjson" },
    body: requests.map((r) => JSON.stringify(r)).join("\n") + "\n",
  });
  if (!response.ok) throw refusal(response.status, await response.text());
  const reader = response.body.pipeThrough(new TextDecoderStream()).getReader();
  let buffer = "";
  let i = 0;
  const take = (line) => {
    if (!line.trim()) return;
    const message = JSON.parse(line);
    if (message.code) throw new ApiError(200, message.code, message.message);
    onAnswer(i++, message);
  };
  for (;;) {
    const { value, done } = await reader.read();
    if (done) break;
    buffer += value;
    let end;
    while ((end = buffer.indexOf("\n")) >= 0) {
      take(buffer.slice(0, end));
      buffer = buffer.slice(end + 1);
    }
  }
  take(buffer);
}

/** GET a JSON document of the listener (api/prefixes). */
export async function getJson(path) {
  const response = await authed(path);
  if (!response.ok) throw new ApiError(response.status, "", (await response.text()).trim());
  return response.json();
}

/** The SPARQL endpoint of an agent, or of the whole dataset (agent null). */
export function endpoint(agent) {
  return agent ? `/agents/${encodeURIComponent(agent)}/sparql` : "/sparql";
}

/** Runs a query; the Response (its Content-Type says what it is). */
export async function sparql(agent, query, accept) {
  const response = await authed(endpoint(agent), {
    method: "POST",
    headers: { "Content-Type": "application/sparql-query", Accept: accept },
    body: query,
  });
  if (!response.ok) throw new ApiError(response.status, "", (await response.text()).trim());
  return response;
}

/** The bindings of a SELECT query, as arrays of {var: term}. */
export async function select(agent, query) {
  const response = await sparql(agent, query, "application/sparql-results+json");
  return (await response.json()).results.bindings;
}

/**
 * Follows the agents' versions (server-sent events over fetch, which carries the token):
 * `onAgents([{name, version}])` at once and after each change. Reconnects after a failure.
 */
export function followAgents(onAgents, onState) {
  let stopped = false;
  (async () => {
    while (!stopped) {
      try {
        const response = await authed("/api/events", { headers: { Accept: "text/event-stream" } });
        if (!response.ok || !response.body) throw new Error(`events: ${response.status}`);
        onState(true);
        const reader = response.body.pipeThrough(new TextDecoderStream()).getReader();
        let buffer = "";
        for (;;) {
          const { value, done } = await reader.read();
          if (done) break;
          buffer += value;
          let end;
          while ((end = buffer.indexOf("\n\n")) >= 0) {
            const block = buffer.slice(0, end);
            buffer = buffer.slice(end + 2);
            const data = block.split("\n").filter((l) => l.startsWith("data:")).map((l) => l.slice(5)).join("\n");
            if (data) onAgents(JSON.parse(data).agents);
          }
        }
      } catch (e) {
        if (e instanceof ApiError) {
          onState(false, e.message);
          return;
        }
      }
      onState(false);
      await new Promise((r) => setTimeout(r, 2000));
    }
  })();
  return () => {
    stopped = true;
  };
}
