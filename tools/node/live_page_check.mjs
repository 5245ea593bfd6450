// Opens maglev-live's built-in page in headless Chromium (Debian's /usr/bin/chromium, driven by
// playwright-core; no browser download), waits until the page has received and drawn samples
// (its own counters, window.maglevLive — no sleeps), saves a screenshot, and optionally kills
// the browser with SIGKILL while the run goes on.
//
//   node live_page_check.mjs (--url http://HOST:PORT/ | --port-file FILE) --screenshot FILE.png
//        [--min-samples N] [--min-draws N] [--settle-ms MS] [--kill] [--timeout-s S]
//
// Prints JSON: the page's counters, the run state it shows, the browser's pid. Exits 1 when the
// page did not draw samples in time or reported errors.
import { chromium } from "playwright-core";
import { mkdtemp, readFile, rm } from "node:fs/promises";
import { tmpdir } from "node:os";
import { join } from "node:path";

const options = { minSamples: 500, minDraws: 6, settleMs: 0, kill: false, timeoutS: 120 };
const argv = process.argv.slice(2);
for (let i = 0; i < argv.length; ++i) {
  const next = () => argv[++i];
  switch (argv[i]) {
    case "--url": options.url = next(); break;
    case "--port-file": options.portFile = next(); break;
    case "--screenshot": options.screenshot = next(); break;
    case "--min-samples": options.minSamples = Number(next()); break;
    case "--min-draws": options.minDraws = Number(next()); break;
    case "--settle-ms": options.settleMs = Number(next()); break;
    case "--kill": options.kill = true; break;
    case "--timeout-s": options.timeoutS = Number(next()); break;
    default: console.error(`unknown argument ${argv[i]}`); process.exit(2);
  }
}
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function pageUrl() {
  if (options.url) return options.url;
  const deadline = Date.now() + options.timeoutS * 1000;
  while (Date.now() < deadline) {
    try {
      const port = (await readFile(options.portFile, "utf8")).trim();
      if (port) return `http://127.0.0.1:${port}/`;
    } catch {}
    await sleep(50);
  }
  throw new Error(`no port in ${options.portFile}`);
}

const profile = await mkdtemp(join(tmpdir(), "maglev-chromium-"));
let browser;
let exitCode = 0;
try {
  const url = await pageUrl();
  // The flags keep Chromium off the network (closed here) and fit running as root in CI.
  browser = await chromium.launch({
    executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
    headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync",
      `--user-data-dir=${profile}`],
  });
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  const consoleErrors = [];
  page.on("console", (m) => { if (m.type() === "error") consoleErrors.push(m.text()); });
  page.on("pageerror", (e) => consoleErrors.push(String(e)));
  await page.goto(url);
  await page.waitForFunction(
    ([samples, draws]) => window.maglevLive && window.maglevLive.samples >= samples &&
      window.maglevLive.draws >= draws && window.maglevLive.runStates > 0,
    [options.minSamples, options.minDraws], { timeout: options.timeoutS * 1000, polling: 100 });
  if (options.settleMs > 0) await page.waitForTimeout(options.settleMs);
  const counters = await page.evaluate(() => ({ ...window.maglevLive }));
  if (options.screenshot) await page.screenshot({ path: options.screenshot, fullPage: true });
  const pid = browser.process()?.pid ?? null;
  const report = { url, pid, counters, consoleErrors, killed: false };
  if (options.kill && browser.process()) {
    browser.process().kill("SIGKILL");  // the run must not notice
    report.killed = true;
    browser = null;
  }
  if (counters.errors.length > 0 || consoleErrors.length > 0) exitCode = 1;
  console.log(JSON.stringify(report));
} catch (error) {
  console.error(`live_page_check: ${error.stack ?? error}`);
  exitCode = 1;
} finally {
  if (browser) await browser.close().catch(() => {});
  await rm(profile, { recursive: true, force: true });
}
process.exit(exitCode);
