// Headless Chromium for belay view's browser tests and snapshots: Debian's /usr/bin/chromium
// (or $BELAY_CHROMIUM) driven by playwright-core from the build tree's node_modules, with a fresh
// user-data directory, no network services, software WebGL. The page is opened from a file: URL
// and every request it makes other than that file is recorded (a self-contained page makes none).
"use strict";
const fs = require("fs");
const os = require("os");
const path = require("path");

const CHROMIUM_ARGS = [
  "--headless",
  "--no-sandbox",
  "--disable-gpu",
  "--disable-quic",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
  "--disable-extensions",
  "--use-angle=swiftshader",
  "--enable-unsafe-swiftshader",
  "--hide-scrollbars",
  "--mute-audio",
];

function chromiumPath() {
  return process.env.BELAY_CHROMIUM || "/usr/bin/chromium";
}

// What is missing to run the browser (a message), or null.
function missing(nodeModules) {
  if (!nodeModules || !fs.existsSync(path.join(nodeModules, "playwright-core", "package.json")))
    return "playwright-core is not installed in " + nodeModules +
           " (the build's npm ci did not run: see apps/belay/view/CMakeLists.txt)";
  if (!fs.existsSync(chromiumPath()))
    return chromiumPath() + " not found (Debian: apt-get install chromium, as scripts/install-deps does)";
  return null;
}

// Opens `file` (an HTML page) at width x height CSS pixels; returns {page, close, errors,
// requests}: errors collects console errors and uncaught exceptions, requests every URL other
// than the page itself.
async function open(nodeModules, file, { width = 1280, height = 800, hash = "" } = {}) {
  const { chromium } = require(path.join(path.resolve(nodeModules), "playwright-core"));
  const userData = fs.mkdtempSync(path.join(os.tmpdir(), "belay-view-chromium-"));
  const context = await chromium.launchPersistentContext(userData, {
    executablePath: chromiumPath(),
    headless: true,
    args: CHROMIUM_ARGS,
    viewport: { width, height },
    deviceScaleFactor: 1,
    offline: true,
  });
  const page = context.pages()[0] || (await context.newPage());
  const errors = [];
  const requests = [];
  const url = "file://" + path.resolve(file);
  page.on("console", (m) => {
    if (m.type() === "error") errors.push("console error: " + m.text());
  });
  page.on("pageerror", (e) => errors.push("uncaught: " + (e.stack || e.message || e)));
  page.on("request", (r) => {
    if (r.url().split("#")[0] !== url && !r.url().startsWith("data:")) requests.push(r.url());
  });
  await page.goto(url + (hash ? "#" + hash : ""), { waitUntil: "load" });
  await page.waitForFunction(() => window.belayView && window.belayView.ready, null,
                             { timeout: 30000 }).catch((e) => errors.push("not ready: " + e.message));
  const close = async () => {
    await context.close();
    fs.rmSync(userData, { recursive: true, force: true });
  };
  return { page, close, errors, requests };
}

// Waits until the 3D view has rendered the current state (two animation frames).
async function settle(page) {
  await page.evaluate(() => new Promise((done) =>
    requestAnimationFrame(() => requestAnimationFrame(() => done()))));
}

// Statistics of a PNG (a Buffer), decoded by the browser: {width, height, mean, variance,
// colours} over the RGB values of every pixel (colours: distinct values, up to 4096 counted).
async function pngStats(page, png) {
  return page.evaluate(async (b64) => {
    const img = new Image();
    img.src = "data:image/png;base64," + b64;
    await img.decode();
    const c = document.createElement("canvas");
    c.width = img.width;
    c.height = img.height;
    const ctx = c.getContext("2d");
    ctx.drawImage(img, 0, 0);
    const px = ctx.getImageData(0, 0, c.width, c.height).data;
    let sum = 0, sum2 = 0, n = 0;
    const seen = new Set();
    for (let i = 0; i < px.length; i += 4) {
      const v = (px[i] + px[i + 1] + px[i + 2]) / 3;
      sum += v;
      sum2 += v * v;
      n++;
      if (seen.size < 4096) seen.add((px[i] << 16) | (px[i + 1] << 8) | px[i + 2]);
    }
    const mean = sum / n;
    return { width: c.width, height: c.height, mean, variance: sum2 / n - mean * mean,
             colours: seen.size };
  }, png.toString("base64"));
}

// The fraction of pixels that differ (by more than 8 in a channel) between two PNGs of one size.
async function pngDifference(page, a, b) {
  return page.evaluate(async ([a64, b64]) => {
    const load = async (b) => {
      const img = new Image();
      img.src = "data:image/png;base64," + b;
      await img.decode();
      const c = document.createElement("canvas");
      c.width = img.width;
      c.height = img.height;
      c.getContext("2d").drawImage(img, 0, 0);
      return c.getContext("2d").getImageData(0, 0, c.width, c.height);
    };
    const [x, y] = [await load(a64), await load(b64)];
    if (x.width !== y.width || x.height !== y.height) return 1;
    let diff = 0;
    for (let i = 0; i < x.data.length; i += 4)
      if (Math.abs(x.data[i] - y.data[i]) > 8 || Math.abs(x.data[i + 1] - y.data[i + 1]) > 8 ||
          Math.abs(x.data[i + 2] - y.data[i + 2]) > 8)
        diff++;
    return diff / (x.width * x.height);
  }, [a.toString("base64"), b.toString("base64")]);
}

module.exports = { open, settle, pngStats, pngDifference, missing, chromiumPath, CHROMIUM_ARGS };
