// The top-down view: the hearer's objects drawn from above as kbreg itself places them
// (/api/space: every pose resolved to the world through the frames it was written in, box,
// cylinder and sphere shapes, RGB colours, and the viewpoint the spatial facts are derived
// in), under the hypothetical change typed in when there is one. World frame, metres, z up:
// x to the right, y up the screen. Each object is a button (keyboard: Tab, Enter).

import { fill, h, num } from "./dom.js";
import * as api from "./api.js";

const SVG = "http://www.w3.org/2000/svg";

function svg(tag, attrs, ...children) {
  const el = document.createElementNS(SVG, tag);
  for (const [k, v] of Object.entries(attrs)) el.setAttribute(k, String(v));
  for (const c of children) el.append(c);
  return el;
}

function text(s) {
  return document.createTextNode(s);
}

/** The footprint of a placement in its own frame: [along x, along y], or a radius. */
function footprint(p) {
  const s = p.shape || {};
  if (s.box) return { rect: [s.box.depth, s.box.width] };
  if (s.cylinder) return { radius: s.cylinder.radius };
  if (s.sphere) return { radius: s.sphere.radius };
  return null;
}

/** A CSS colour of an RGBA in 0…1. */
function colour(rgba) {
  if (!rgba) return null;
  const [r, g, b] = rgba.map((c) => Math.round(Math.min(1, Math.max(0, c)) * 255));
  return `rgb(${r} ${g} ${b})`;
}

/** The area of a placement's world box from above (larger ones are drawn first). */
function area(p) {
  const { min, max } = p.bounds;
  return (max[0] - min[0]) * (max[1] - min[1]);
}

export class TopDown {
  constructor(container, onPick) {
    this.container = container;
    this.onPick = onPick;
    this.shapes = new Map();
  }

  /** Reads `agent`'s geometry (under `overlay`, when given) and draws it. */
  async load(agent, objects, overlay) {
    if (!agent) return;
    let space;
    try {
      space = await api.space(agent, overlay);
    } catch (e) {
      fill(this.container, h("p", { class: "status error" }, `cannot read ${agent}'s geometry: ${e.message}`));
      return;
    }
    const items = space.placements;
    if (!items.length) {
      fill(this.container, h("p", { class: "small" }, `${agent}'s beliefs hold no poses (SOMA's hasLocalization → a 6D pose, or KnowRob 1's perceptions): nothing to draw from above. Load a scene with poses into an agent in the Agents tab.`));
      return;
    }
    const types = new Map(objects.map((o) => [o.name, o.type]));
    const view = space.viewpoint;
    const xs = items.flatMap((i) => [i.bounds.min[0], i.bounds.max[0]]);
    const ys = items.flatMap((i) => [i.bounds.min[1], i.bounds.max[1]]);
    if (view?.origin) {
      xs.push(view.origin[0]);
      ys.push(view.origin[1]);
    }
    const [x0, x1, y0, y1] = [Math.min(...xs), Math.max(...xs), Math.min(...ys), Math.max(...ys)];
    const pad = Math.max(x1 - x0, y1 - y0, 0.5) * 0.08;
    const box = [x0 - pad, -(y1 + pad), x1 - x0 + 2 * pad, y1 - y0 + 2 * pad];
    const unit = Math.max(box[2], box[3]) / 60;
    const caption = `${agent}'s objects seen from above${space.hypothetical ? ", under the hypothetical change" : ""} (x right, y up)`;
    const root = svg("svg", { viewBox: box.join(" "), role: "group", "aria-label": caption });
    this.shapes = new Map();
    for (const i of [...items].sort((a, b) => area(b) - area(a))) {
      root.append(this.thing(i, types.get(i.entity), unit));
    }
    if (view?.origin) root.append(this.viewer(view, unit));
    const said = view ? `seen from ${view.text}` : "";
    fill(
      this.container,
      root,
      h("p", { class: "small", id: "reg-top-caption" }, `${items.length} objects placed by kbreg in ${agent}'s beliefs (version ${space.version}${space.hypothetical ? " + hypothetical change" : ""}); left and right ${said}`),
    );
  }

  /** One placed object: its footprint, turned by its heading, and its name. */
  thing(p, type, unit) {
    const [x, y] = p.position;
    const foot = footprint(p);
    const shape = foot?.rect
      ? svg("rect", { x: -foot.rect[0] / 2, y: -foot.rect[1] / 2, width: foot.rect[0], height: foot.rect[1], rx: unit * 0.3, class: "thing" })
      : svg("circle", { cx: 0, cy: 0, r: foot?.radius || unit, class: "thing" });
    // through the CSSOM, which the page's content security policy allows (a style attribute
    // it would not)
    const fillColour = colour(p.rgba);
    if (fillColour) shape.style.fill = fillColour;
    const deg = (-p.yaw * 180) / Math.PI;
    const where = `${num(x)}, ${num(y)}${p.frame ? ` (posed on ${p.frame})` : ""}`;
    const g = svg(
      "g",
      { tabindex: 0, role: "button", "aria-label": `${p.entity}${type ? `, ${type}` : ""} at ${where}`, class: "pose", "data-entity": p.entity },
      svg("title", {}, text(`${p.entity} at ${where}`)),
      svg("g", { transform: `translate(${x} ${-y}) rotate(${deg})` }, shape),
      svg("text", { x, y: -y + unit * 1.4, "font-size": unit * 1.2, "text-anchor": "middle" }, text(p.entity)),
    );
    g.addEventListener("click", () => this.onPick(p.entity));
    g.addEventListener("keydown", (e) => {
      if (e.key === "Enter" || e.key === " ") {
        e.preventDefault();
        this.onPick(p.entity);
      }
    });
    this.shapes.set(p.entity, g);
    return g;
  }

  /** Where the viewer stands, and where it looks (left and right are its). */
  viewer(view, unit) {
    const [x, y] = view.origin;
    const [fx, fy] = view.forward;
    const len = unit * 5;
    return svg(
      "g",
      { class: "viewer", role: "img", "aria-label": `the viewpoint: ${view.text}, looking along ${num(fx)}, ${num(fy)}` },
      svg("circle", { cx: x, cy: -y, r: unit * 0.8 }),
      svg("line", { x1: x, y1: -y, x2: x + fx * len, y2: -(y + fy * len), "stroke-width": unit * 0.4 }),
    );
  }

  /** Marks the target and its distractors. */
  mark(target, distractors = []) {
    const others = new Set(distractors);
    for (const [name, g] of this.shapes) {
      g.classList.toggle("selected", name === target);
      g.classList.toggle("distractor", others.has(name));
    }
  }
}
