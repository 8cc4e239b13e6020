// The event log: the service's events (reliable, numbered) and this page's own notes (link, commands),
// newest first, bounded.

import { clockTime, escapeHtml, fixed } from "./format.js";

const kMaxEntries = 500;

function describe(ev) {
  switch (ev.kind) {
    case "phase":
      return `${ev.from ?? "?"} → <b>${escapeHtml(ev.to ?? "?")}</b>${ev.reason ? `: ${escapeHtml(ev.reason)}` : ""}`;
    case "mark":
      return `marked <b>${escapeHtml(ev.target_id ?? "?")}</b> at E ${fixed(ev.e, 4)} N ${fixed(ev.n, 4)}`;
    case "target":
      return `target <b>${escapeHtml(ev.target_id ?? ev.index ?? "?")}</b> ${escapeHtml(ev.status ?? "")}` +
             `${ev.reason ? `: ${escapeHtml(ev.reason)}` : ""}`;
    case "mission":
      return `mission ${escapeHtml(ev.mission_id ?? "")} <b>${escapeHtml(ev.state ?? "")}</b>` +
             `${ev.reason ? `: ${escapeHtml(ev.reason)}` : ""}` +
             `${ev.points_left !== undefined ? ` (${escapeHtml(ev.points_left)} points left)` : ""}`;
    case "warning":
    case "fault":
      return escapeHtml(ev.message ?? "");
    default: {
      const rest = Object.fromEntries(Object.entries(ev).filter(([k]) => !["op", "seq", "kind"].includes(k)));
      const text = ev.message ?? (Object.keys(rest).length ? JSON.stringify(rest) : "");
      return escapeHtml(text);
    }
  }
}

export class EventLog {
  constructor(list, counter) {
    this.list_ = list;
    this.counter_ = counter;
    this.count_ = 0;
  }

  add(ev) {
    this.insert_(ev.kind ?? "event", describe(ev), ev.seq !== undefined ? `#${ev.seq}` : "");
  }

  /// A note from this page (not from the service): kind "info", "warning" or "command".
  local(text, kind = "info") {
    this.insert_(`local ${kind}`, escapeHtml(text), "");
  }

  insert_(kind, html, seq) {
    const li = document.createElement("li");
    li.className = `ev ev-${kind.replace(/\s+/g, " ev-")}`;
    li.innerHTML = `<time>${clockTime()}</time><span class="kind">${escapeHtml(kind.replace("local ", ""))}</span>` +
                   `<span class="text">${html}</span><span class="seq">${seq}</span>`;
    this.list_.prepend(li);
    while (this.list_.childElementCount > kMaxEntries) this.list_.lastElementChild.remove();
    this.counter_.textContent = String(++this.count_);
  }
}
