// The bundling step of belay view (run by build_assets.cmake):
//   node bundle.cjs NODE_MODULES ENTRY OUTFILE
// bundles ENTRY (src/main.js) and the three.js it imports, resolved from NODE_MODULES (the pinned
// packages `npm ci` installed in the build tree), into one minified IIFE script, with the
// licence comments of the bundled packages kept at its end.
"use strict";
const path = require("path");

const [nodeModules, entry, outfile] = process.argv.slice(2);
if (!nodeModules || !entry || !outfile) {
  console.error("usage: node bundle.cjs NODE_MODULES ENTRY OUTFILE");
  process.exit(2);
}
const esbuild = require(path.join(path.resolve(nodeModules), "esbuild"));
esbuild.buildSync({
  entryPoints: [entry],
  outfile,
  bundle: true,
  format: "iife",
  minify: true,
  target: "es2020",
  legalComments: "eof",
  nodePaths: [path.resolve(nodeModules)],
  logLevel: "warning",
});
