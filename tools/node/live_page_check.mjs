// Opens maglev-live's built-in page in headless Chromium (Debian's /usr/bin/chromium, driven by
// playwright-core; no browser download), waits until the page has received and drawn samples
// (its own counters, window.maglevLive — no sleeps), saves a screenshot, and optionally kills
// the browser with SIGKILL while the run goes on.
//
//   node live_page_check.mjs (--url http://HOST:PORT/ | --port-file FILE) --screenshot FILE.png
//        [--min-samples N] [--min-draws N] [--settle-ms MS] [--kill] [--timeout-s S]
//        [--ready-file FILE] [--min-step K]
//
// --ready-file is written once the browser is up, before the page is opened: a caller can
// start the run then (a browser can take seconds to start on a loaded machine).
//
// Prints JSON: the page's counters, the run state it shows, the browser's pid. Exits 1 when the
// page did not draw samples in time or reported errors.
import { chromium } from "playwright-core";
import { readFile, writeFile } from "node:fs/promises";

const options = { minSamples: 500, minDraws: 6, minStep: 0, settleMs: 0, kill: false, timeoutS: 120 };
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
    case "--ready-file": options.readyFile = next(); break;
    case "--min-step": options.minStep = Number(next()); break;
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

let browser;
let server;
let exitCode = 0;
try {
  // The flags keep Chromium off the network (closed here) and fit running as root in CI;
  // Playwright gives it a fresh temporary profile of its own (--user-data-dir).
  server = await chromium.launchServer({
    executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
    headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
      "--disable-background-networking", "--disable-component-update", "--disable-sync"],
  });
  browser = await chromium.connect(server.wsEndpoint());  // a loopback pipe to our own browser
  const page = await browser.newPage({ viewport: { width: 1400, height: 1000 } });
  const consoleErrors = [];
  page.on("console", (m) => { if (m.type() === "error") consoleErrors.push(m.text()); });
  page.on("pageerror", (e) => consoleErrors.push(String(e)));
  if (options.readyFile) await writeFile(options.readyFile, `${server.process()?.pid}\n`);
  const url = await pageUrl();  // the browser is up first: a short run is not over before it is
  await page.goto(url);
  await page.waitForFunction(
    ([samples, draws, step]) => window.maglevLive && window.maglevLive.samples >= samples &&
      window.maglevLive.draws >= draws && window.maglevLive.runStates > 0 &&
      (window.maglevLive.lastRunState?.step ?? 0) >= step,
    [options.minSamples, options.minDraws, options.minStep], { timeout: options.timeoutS * 1000, polling: 100 });
  if (options.settleMs > 0) await page.waitForTimeout(options.settleMs);
  const counters = await page.evaluate(() => ({ ...window.maglevLive }));
  if (options.screenshot) await page.screenshot({ path: options.screenshot, fullPage: true });
  const pid = server.process()?.pid ?? null;
  const report = { url, pid, counters, consoleErrors, killed: false };
  if (options.kill && server.process()) {
    server.process().kill("SIGKILL");  // the run must not notice
    report.killed = true;
    browser = null;
    server = null;
  }
  if (counters.errors.length > 0 || consoleErrors.length > 0) exitCode = 1;
  console.log(JSON.stringify(report));
} catch (error) {
  console.error(`live_page_check: ${error.stack ?? error}`);
  exitCode = 1;
} finally {
  if (browser) await browser.close().catch(() => {});
  if (server) await server.close().catch(() => {});
}
process.exit(exitCode);
