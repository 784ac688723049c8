// Snapshots of a `belay view` page in headless Chromium (scripts/view-snapshots runs this):
//
//   node snapshots.cjs --node-modules DIR --page PAGE.html --out DIR [--prefix P] [--count N]
//
// writes, into DIR:
//   P side.png      the side view with N translucent snapshots of the motion, evenly spaced in
//                   time, and the final pose (as the paper's Fig. 3b / 4b);
//   P frame_K.png   four 3/4 views at 0, 1/3, 2/3 and 3/3 of the horizon, with force arrows;
//   P page.png      the whole page (controls, plots and their cursors) at mid-horizon.
// A page without a 3D view (a model without URDF) gives P page.png only. Each file written is
// printed. Exits 1 if the page logs an error or makes a request.
"use strict";
const fs = require("fs");
const path = require("path");
const browser = require("./browser.cjs");

function args() {
  const out = { prefix: "", count: "8" };
  const argv = process.argv.slice(2);
  for (let i = 0; i < argv.length; i += 2) out[argv[i].replace(/^--/, "")] = argv[i + 1];
  for (const k of ["node-modules", "page", "out"])
    if (!out[k]) {
      console.error("usage: node snapshots.cjs --node-modules DIR --page PAGE.html --out DIR " +
                    "[--prefix P] [--count N]");
      process.exit(2);
    }
  return out;
}

async function shot(a, hash, width, height, file, selector, prepare) {
  const { page, close, errors, requests } =
    await browser.open(a["node-modules"], a.page, { width, height, hash });
  try {
    if (prepare) await prepare(page);
    await browser.settle(page);
    const png = await page.locator(selector).screenshot();
    const target = path.join(a.out, a.prefix + file);
    fs.writeFileSync(target, png);
    console.log(target);
    return { hasScene: await page.evaluate(() => window.belayView.hasScene), errors, requests };
  } finally {
    await close();
  }
}

async function main() {
  const a = args();
  const why = browser.missing(a["node-modules"]);
  if (why) {
    console.error("snapshots: " + why);
    process.exit(1);
  }
  fs.mkdirSync(a.out, { recursive: true });
  const count = Math.max(0, parseInt(a.count, 10) || 0);
  const problems = [];
  const note = (r) => {
    problems.push(...r.errors, ...r.requests.map((u) => "request: " + u));
    return r;
  };
  const page = note(await shot(a, "", 1400, 860, "page.png", "body", async (p) => {
    await p.evaluate(() => window.belayView.setTime((window.belayView.t0 + window.belayView.t1) / 2));
  }));
  if (page.hasScene) {
    note(await shot(a, `plots=0&controls=0&camera=side&forces=0&ghosts=${count}`, 1000, 900,
                    "side.png", "#stage", async (p) => {
      await p.evaluate(() => window.belayView.setTime(window.belayView.t1));
    }));
    for (let k = 0; k <= 3; ++k)
      note(await shot(a, "plots=0&controls=0&camera=three_quarter", 900, 720, `frame_${k}.png`,
                      "#stage", async (p) => {
        await p.evaluate((f) => {
          const v = window.belayView;
          v.setTime(v.t0 + f * (v.t1 - v.t0));
        }, k / 3);
      }));
  }
  if (problems.length) {
    console.error("snapshots: the page had problems:\n  " + problems.join("\n  "));
    process.exit(1);
  }
}

main().catch((e) => {
  console.error("snapshots: " + (e.stack || e));
  process.exit(1);
});
