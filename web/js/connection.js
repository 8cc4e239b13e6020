// The WebSocket link to the service (docs/api.md): hello, auth, subscribe, requests with replies matched
// by id, stream messages handed to listeners, and automatic reconnection with exponential backoff.
//
// States: "connecting" -> "authenticating" -> "online"; "offline" between attempts (with the delay of the
// next one); "rejected" when the token is refused (no retry: a wrong token stays wrong).

const kBackoffStartMs = 500;
const kBackoffMaxMs = 10000;
const kRequestTimeoutMs = 10000;

export class Connection {
  constructor({ url, token, streams, rateHz }) {
    this.url_ = url;
    this.token_ = token;
    this.streams_ = streams;
    this.rateHz_ = rateHz;
    this.ws_ = null;
    this.nextId_ = 1;
    this.pending_ = new Map();  // id -> {resolve, reject, timer}
    this.listeners_ = new Map();  // op -> [fn]
    this.state_ = "offline";
    this.role_ = null;
    this.backoffMs_ = kBackoffStartMs;
    this.retryTimer_ = null;
    this.closedByUser_ = false;
    this.hello_ = null;
  }

  get state() { return this.state_; }
  get role() { return this.role_; }
  get hello() { return this.hello_; }

  /// fn(message) for every message whose op is `op` ("status", "telemetry", "event"), or for the
  /// pseudo-ops "state" (fn(state, detail)) and "online" (fn(role)).
  on(op, fn) {
    if (!this.listeners_.has(op)) this.listeners_.set(op, []);
    this.listeners_.get(op).push(fn);
  }

  emit_(op, ...args) {
    for (const fn of this.listeners_.get(op) ?? []) {
      try {
        fn(...args);
      } catch (e) {
        console.warn(`plumbline: a ${op} listener failed:`, e);
      }
    }
  }

  setState_(state, detail = {}) {
    this.state_ = state;
    this.emit_("state", state, detail);
  }

  open() {
    this.closedByUser_ = false;
    this.connect_();
  }

  close() {
    this.closedByUser_ = true;
    clearTimeout(this.retryTimer_);
    if (this.ws_) this.ws_.close(1000, "log out");
    this.ws_ = null;
    this.failPending_("closed");
    this.setState_("offline", { closed: true });
  }

  connect_() {
    clearTimeout(this.retryTimer_);
    this.setState_("connecting");
    let ws;
    try {
      ws = new WebSocket(this.url_);
    } catch (e) {
      this.scheduleRetry_(String(e));
      return;
    }
    this.ws_ = ws;
    ws.onmessage = (ev) => this.onMessage_(ev.data);
    ws.onclose = (ev) => {
      if (this.ws_ !== ws) return;
      this.ws_ = null;
      this.role_ = null;
      this.failPending_("connection closed");
      if (this.closedByUser_ || this.state_ === "rejected") return;
      this.scheduleRetry_(ev.reason || `closed (${ev.code})`);
    };
    // onerror is always followed by onclose, which reconnects.
    ws.onerror = () => {};
  }

  scheduleRetry_(why) {
    const delay = this.backoffMs_ * (0.8 + 0.4 * Math.random());
    this.backoffMs_ = Math.min(this.backoffMs_ * 2, kBackoffMaxMs);
    this.setState_("offline", { why, retryAt: Date.now() + delay });
    this.retryTimer_ = setTimeout(() => this.connect_(), delay);
  }

  failPending_(why) {
    for (const [, p] of this.pending_) {
      clearTimeout(p.timer);
      p.reject(new RequestError("unavailable", why));
    }
    this.pending_.clear();
  }

  async onHello_() {
    this.setState_("authenticating");
    try {
      const auth = await this.request("auth", { token: this.token_ });
      this.role_ = auth.role;
    } catch (e) {
      if (e.code === "unauthenticated") {
        this.setState_("rejected", { why: e.message });
        this.ws_?.close(1000, "bad token");
      }
      return;
    }
    try {
      await this.request("subscribe", { streams: this.streams_, rate_hz: this.rateHz_ });
    } catch (e) {
      console.warn("plumbline: subscribe failed:", e.message);
    }
    this.backoffMs_ = kBackoffStartMs;
    this.setState_("online", { role: this.role_ });
    this.emit_("online", this.role_);
  }

  onMessage_(text) {
    let msg;
    try {
      msg = JSON.parse(text);
    } catch {
      console.warn("plumbline: a message that is not JSON");
      return;
    }
    if (msg.op === "hello") {
      this.hello_ = msg;
      this.onHello_();
      return;
    }
    if (msg.op === "result") {
      const p = this.pending_.get(msg.id);
      if (!p) return;
      this.pending_.delete(msg.id);
      clearTimeout(p.timer);
      if (msg.ok) {
        p.resolve(msg);
      } else {
        const err = msg.error ?? {};
        p.reject(new RequestError(err.code ?? "internal", err.message ?? "request failed", err.details));
      }
      return;
    }
    this.emit_(msg.op, msg);
  }

  /// Sends {"op": op, "id", ...fields}; resolves with the reply, rejects with a RequestError.
  request(op, fields = {}) {
    return new Promise((resolve, reject) => {
      if (!this.ws_ || this.ws_.readyState !== WebSocket.OPEN) {
        reject(new RequestError("unavailable", "not connected to the service"));
        return;
      }
      const id = this.nextId_++;
      const timer = setTimeout(() => {
        this.pending_.delete(id);
        reject(new RequestError("timeout", `${op}: no reply within ${kRequestTimeoutMs / 1000} s`));
      }, kRequestTimeoutMs);
      this.pending_.set(id, { resolve, reject, timer });
      this.ws_.send(JSON.stringify({ op, id, ...fields }));
    });
  }
}

export class RequestError extends Error {
  constructor(code, message, details) {
    super(message);
    this.code = code;
    this.details = details ?? [];
  }
}
