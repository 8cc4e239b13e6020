// Debian's chromium, headless, driven by playwright-core (no browser download): a fresh profile per
// run, no network beyond the service, every console error and page error of every page recorded.

import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { chromium } from "playwright-core";

export const kChromiumArgs = [
  "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
  "--disable-component-update", "--disable-sync",
];

export class Browser {
  constructor({ out, viewport = { width: 1280, height: 800 } }) {
    this.out_ = out;
    this.viewport_ = viewport;
    this.errors = [];  // {page, text}
  }

  async start() {
    this.profile_ = fs.mkdtempSync(path.join(os.tmpdir(), "plumbline-chromium-"));
    this.context_ = await chromium.launchPersistentContext(this.profile_, {
      executablePath: process.env.PLUMBLINE_CHROMIUM ?? "/usr/bin/chromium",
      headless: true,
      args: kChromiumArgs,
      viewport: this.viewport_,
      deviceScaleFactor: 1,
    });
    this.context_.setDefaultTimeout(15000);
  }

  /// A new tab named `name` (for error messages and screenshots) at `url`.
  async open(name, url) {
    const page = await this.context_.newPage();
    page.on("console", (m) => {
      if (m.type() === "error") this.errors.push({ page: name, text: m.text() });
    });
    page.on("pageerror", (e) => this.errors.push({ page: name, text: `uncaught: ${e.message}` }));
    page.on("requestfailed", (r) => {
      // A WebSocket closed on purpose is not a failure; a file that did not load is.
      if (!r.url().includes("/api/v1/ws")) this.errors.push({ page: name, text: `request failed: ${r.url()}` });
    });
    await page.goto(url);
    return page;
  }

  async screenshot(page, file) {
    const p = path.join(this.out_, file);
    await page.screenshot({ path: p });
    return p;
  }

  async stop() {
    await this.context_?.close();
    if (this.profile_) fs.rmSync(this.profile_, { recursive: true, force: true });
  }
}
