// Small helpers shared by the views: reading positions and health out of the status stream, numbers.

/// A 2-D position in B from {e, n}, {x, y}, {E, N}, {p_B: [x, y, z]} or [x, y, ...]; null otherwise.
export function position(v) {
  if (!v) return null;
  if (Array.isArray(v)) return v.length >= 2 ? { e: Number(v[0]), n: Number(v[1]) } : null;
  if (typeof v !== "object") return null;
  if (v.p_B) return position(v.p_B);
  const e = v.e ?? v.E ?? v.x, n = v.n ?? v.N ?? v.y;
  if (typeof e !== "number" || typeof n !== "number") return null;
  const out = { e, n };
  if (typeof v.yaw === "number") out.yaw = v.yaw;
  else if (typeof v.yaw_deg === "number") out.yaw = (v.yaw_deg * Math.PI) / 180;
  return out;
}

/// The first numeric field of `obj` among [key, factor] pairs, times its factor.
export function pick(obj, pairs) {
  if (!obj) return null;
  for (const [key, factor] of pairs) {
    const v = obj[key];
    if (typeof v === "number" && Number.isFinite(v)) return v * factor;
  }
  return null;
}

/// A sensor's age in seconds from age_s, age_ms or age_ns (negative or missing: none yet).
export function sensorAgeS(s) {
  const a = pick(s, [["age_s", 1], ["age_ms", 1e-3], ["age_ns", 1e-9]]);
  return a === null || a < 0 ? null : a;
}

export function fixed(v, digits) {
  return typeof v === "number" && Number.isFinite(v) ? v.toFixed(digits) : "—";
}

export function clockTime(ms = Date.now()) {
  return new Date(ms).toLocaleTimeString([], { hour12: false });
}

export function escapeHtml(s) {
  return String(s).replace(/[&<>"']/g, (c) => ({ "&": "&amp;", "<": "&lt;", ">": "&gt;", '"': "&quot;", "'": "&#39;" })[c]);
}
