// The page of `belay view` in headless Chromium (run by CTest, tests/view/CMakeLists.txt):
//
//   node browser_test.cjs --belay BELAY --result RESULT.json --node-modules DIR --work DIR
//                         --mode scene|plots
//
// writes the page with `belay view`, opens it from its file (offline) and checks that
//  * it loads with no console error, no uncaught exception and no request but the page's own;
//  * (scene) it has the 3D view, and a screenshot of it is not blank (pixel variance, colours);
//    (plots) it has no 3D view, and a screenshot of its plots is not blank;
//  * the time advances when Play is clicked, and stops when Pause is;
//  * clicking the time slider at two places moves the time and changes the screenshots (the
//    robot moves, the plots' cursors move).
// Screenshots are left in the work directory. Exits 0 when all hold, 1 when one does not, 77
// (CTest's skip code) when Chromium or playwright-core is missing, unless
// BELAY_REQUIRE_BROWSER_TESTS=1 (CI) makes that a failure.
"use strict";
const { spawnSync } = require("child_process");
const fs = require("fs");
const path = require("path");

function args() {
  const out = {};
  const argv = process.argv.slice(2);
  for (let i = 0; i < argv.length; i += 2) out[argv[i].replace(/^--/, "")] = argv[i + 1];
  for (const k of ["belay", "result", "node-modules", "work", "mode"])
    if (!out[k]) {
      console.error("browser_test: missing --" + k);
      process.exit(2);
    }
  return out;
}

let failures = 0;
function check(ok, what) {
  console.log((ok ? "ok:     " : "FAILED: ") + what);
  if (!ok) failures++;
}

async function main() {
  const a = args();
  const browser = require(path.join(__dirname, "..", "..", "apps", "belay", "view", "browser.cjs"));
  const why = browser.missing(a["node-modules"]);
  if (why) {
    const required = process.env.BELAY_REQUIRE_BROWSER_TESTS === "1";
    console.log((required ? "FAILED (BELAY_REQUIRE_BROWSER_TESTS=1): " : "skipped: ") + why);
    process.exit(required ? 1 : 77);
  }
  fs.mkdirSync(a.work, { recursive: true });
  const name = path.basename(a.result, ".json");
  const html = path.join(a.work, name + ".html");
  const run = spawnSync(a.belay, ["view", a.result, "-o", html], { encoding: "utf8" });
  process.stdout.write(run.stdout + run.stderr);
  check(run.status === 0, "belay view exits 0 (got " + run.status + ")");
  if (run.status !== 0) process.exit(1);
  const text = fs.readFileSync(html, "utf8");
  check(!/<script[^>]+src=/i.test(text) && !/<link[^>]+href=/i.test(text),
        "the page loads no script or stylesheet from elsewhere");

  const { page, close, errors, requests } = await browser.open(a["node-modules"], html);
  try {
    const info = await page.evaluate(() => ({
      hasScene: window.belayView.hasScene, t0: window.belayView.t0, t1: window.belayView.t1,
      plots: window.belayView.plots(), plotsOnly: document.body.classList.contains("plots-only"),
    }));
    console.log("page: " + JSON.stringify(info));
    check(info.t1 > info.t0, "the horizon is not empty");
    check(info.plots > 0, "the page has plots (" + info.plots + ")");
    const shoot = async (selector, file) => {
      await browser.settle(page);
      const png = await page.locator(selector).screenshot();
      fs.writeFileSync(path.join(a.work, name + "-" + file + ".png"), png);
      return png;
    };
    const target = a.mode === "scene" ? "#stage" : "#plots";
    if (a.mode === "scene") {
      check(info.hasScene && !info.plotsOnly, "the page has the 3D view");
      check((await page.evaluate(() => window.belayView.renders())) > 0, "the 3D view rendered");
    } else {
      check(!info.hasScene && info.plotsOnly, "the page has no 3D view, the plots fill it");
    }
    const first = await shoot(target, "start");
    const stats = await browser.pngStats(page, first);
    console.log("screenshot " + target + ": " + JSON.stringify(stats));
    check(stats.variance > 50 && stats.colours > 30,
          "the screenshot is not blank (variance " + stats.variance.toFixed(1) + ", " +
          stats.colours + " colours)");

    // play / pause
    const time = () => page.evaluate(() => window.belayView.time());
    const before = await time();
    await page.click("#play");
    // software WebGL on a loaded machine can be slow: wait up to 20 s for the first step
    await page.waitForFunction((t) => window.belayView.time() > t, before, { timeout: 20000 })
      .catch(() => {});
    await page.waitForTimeout(300);
    const during = await time();
    check(await page.evaluate(() => window.belayView.playing()), "Play starts the playback");
    check(during > before, "the time advances when played (" + before + " -> " + during + ")");
    await page.click("#play");
    const paused = await time();
    await page.waitForTimeout(400);
    check((await time()) === paused && !(await page.evaluate(() => window.belayView.playing())),
          "Pause stops it (t = " + paused + ")");

    // the slider, clicked at 10 % and 90 % of its width
    const box = await page.locator("#slider").boundingBox();
    const at = async (f, file) => {
      await page.mouse.click(box.x + f * box.width, box.y + box.height / 2);
      const t = await time();
      return { t, stage: await shoot(target, file), plots: await shoot("#plots", file + "-plots") };
    };
    const early = await at(0.1, "slider-10");
    const late = await at(0.9, "slider-90");
    const span = info.t1 - info.t0;
    check(early.t < info.t0 + 0.3 * span && late.t > info.t0 + 0.7 * span,
          "the slider sets the time (" + early.t + ", " + late.t + ")");
    const moved = await browser.pngDifference(page, early.stage, late.stage);
    check(moved > 0.002, (a.mode === "scene" ? "the robot moves" : "the plots change") +
          " with the slider (" + (100 * moved).toFixed(2) + " % of the pixels)");
    const cursor = await browser.pngDifference(page, early.plots, late.plots);
    check(cursor > 0.0005, "the plots' cursors move with the slider (" +
          (100 * cursor).toFixed(3) + " % of the pixels)");
    if (a.mode === "scene") {
      // the camera presets and the snapshots render without errors
      for (const c of ["back", "three_quarter", "top", "side"]) await page.click(`[data-camera=${c}]`);
      await page.click("#ghosts");
      await shoot(target, "snapshots");
    }
  } finally {
    await close();
  }
  check(errors.length === 0, "no console errors" + (errors.length ? ":\n  " + errors.join("\n  ") : ""));
  check(requests.length === 0, "no requests but the page" +
        (requests.length ? ":\n  " + requests.join("\n  ") : ""));
  console.log(failures ? failures + " check(s) failed" : "all checks passed");
  process.exit(failures ? 1 : 0);
}

main().catch((e) => {
  console.error("browser_test: " + (e.stack || e));
  process.exit(1);
});
