// The mission sequencer's state machine (docs/sequencer.md) drawn as SVG, the current phase highlighted.
// Main flow on two rows (the per-target loop TRANSIT -> ... -> RETRACT -> TRANSIT closes on the right),
// the overrides PAUSED, ABORTING and FAILSAFE below (reachable from any flying phase).

const NS = "http://www.w3.org/2000/svg";
const W = 104, H = 22, GX = 18, GY = 11;

// [phase, column, row]: a snake through the per-target loop, the overrides on the last row.
const kNodes = [
  ["IDLE", 0, 0], ["PREFLIGHT", 1, 0], ["TAKEOFF", 2, 0],
  ["SPRING_LOAD", 0, 1], ["DEPTH_SERVO", 1, 1], ["TRANSIT", 2, 1],
  ["NAVIGATE", 0, 2], ["MARK", 1, 2], ["RETRACT", 2, 2],
  ["DONE", 0, 3], ["LAND", 1, 3], ["RETURN", 2, 3],
  ["PAUSED", 0, 4.6], ["ABORTING", 1, 4.6], ["FAILSAFE", 2, 4.6],
];

const kEdges = [
  ["IDLE", "PREFLIGHT"], ["PREFLIGHT", "TAKEOFF"], ["TAKEOFF", "TRANSIT"], ["TRANSIT", "DEPTH_SERVO"],
  ["DEPTH_SERVO", "SPRING_LOAD"], ["SPRING_LOAD", "NAVIGATE"], ["NAVIGATE", "MARK"], ["MARK", "RETRACT"],
  ["RETRACT", "TRANSIT"], ["RETRACT", "RETURN"], ["RETURN", "LAND"], ["LAND", "DONE"],
];

function el(name, attrs = {}, text) {
  const e = document.createElementNS(NS, name);
  for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
  if (text !== undefined) e.textContent = text;
  return e;
}

function box(col, row) {
  return { x: 4 + col * (W + GX), y: 4 + row * (H + GY) };
}

export class StateMachineView {
  constructor(container) {
    this.nodes_ = new Map();
    const width = 8 + 3 * W + 2 * GX;
    const height = 8 + 4.6 * (H + GY) + H;
    const svg = el("svg", { viewBox: `0 0 ${width} ${height}`, class: "sm", role: "img",
                            "aria-label": "mission state machine" });
    const defs = el("defs");
    const marker = el("marker", { id: "sm-arrow", viewBox: "0 0 8 8", refX: 7, refY: 4, markerWidth: 6,
                                  markerHeight: 6, orient: "auto-start-reverse" });
    marker.append(el("path", { d: "M0,0 L8,4 L0,8 z", class: "sm-arrowhead" }));
    defs.append(marker);
    svg.append(defs);
    const pos = new Map(kNodes.map(([p, c, r]) => [p, box(c, r)]));
    for (const [from, to] of kEdges) {
      const a = pos.get(from), b = pos.get(to);
      let d;
      if (a.y === b.y) {
        const forward = b.x > a.x;
        const y = a.y + H / 2;
        d = `M${forward ? a.x + W : a.x},${y} L${forward ? b.x - 1 : b.x + W + 1},${y}`;
      } else {
        const x = a.x + W / 2;
        d = a.y < b.y ? `M${x},${a.y + H} L${x},${b.y - 1}` : `M${x},${a.y} L${x},${b.y + H + 1}`;
      }
      svg.append(el("path", { d, class: "sm-edge", "marker-end": "url(#sm-arrow)" }));
    }
    // The overrides' band: "from any flying phase".
    const band = box(0, 4.6);
    svg.append(el("line", { x1: 4, x2: width - 4, y1: band.y - 8, y2: band.y - 8, class: "sm-rule" }));
    svg.append(el("text", { x: width - 4, y: band.y - 11, class: "sm-note", "text-anchor": "end" },
                  "operator overrides and failsafes, from any flying phase"));
    for (const [phase] of kNodes) {
      const p = pos.get(phase);
      const g = el("g", { class: "sm-node", "data-phase": phase });
      g.append(el("rect", { x: p.x, y: p.y, width: W, height: H, rx: 5 }));
      g.append(el("text", { x: p.x + W / 2, y: p.y + H / 2 + 4, "text-anchor": "middle" }, phase));
      svg.append(g);
      this.nodes_.set(phase, g);
    }
    container.replaceChildren(svg);
  }

  /// Highlights `phase` (unknown phases highlight nothing); `visited` phases are drawn as passed.
  set(phase, visited = new Set()) {
    for (const [p, g] of this.nodes_) {
      g.classList.toggle("current", p === phase);
      g.classList.toggle("visited", p !== phase && visited.has(p));
      g.classList.toggle("fault", p === phase && (p === "FAILSAFE" || p === "ABORTING"));
      g.classList.toggle("paused", p === phase && p === "PAUSED");
    }
  }
}
