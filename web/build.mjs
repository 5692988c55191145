// Bundles the viewer's page (src/main.js with three.js) into the Python package, where
// diffkin's server finds it: python/diffkin/viewer/page/bundle/ (ignored by git, made by
// scripts/setup). The bundle is one ES module that loads nothing from the network, and
// THIRD_PARTY_LICENSES.txt beside it carries the license of every package bundled.
import { build } from "esbuild";
import { mkdirSync, readFileSync, writeFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const here = dirname(fileURLToPath(import.meta.url));
const out = join(here, "..", "python", "diffkin", "viewer", "page", "bundle");
const bundled = ["three"]; // every runtime dependency of package.json, whose code the bundle holds

mkdirSync(out, { recursive: true });
await build({
  entryPoints: [join(here, "src", "main.js")],
  outfile: join(out, "viewer.js"),
  bundle: true,
  format: "esm",
  target: "es2020",
  minify: true,
  legalComments: "none", // the licenses go, whole, into THIRD_PARTY_LICENSES.txt
  logLevel: "warning",
});

const sections = bundled.map((name) => {
  const root = join(here, "node_modules", name);
  const { version, license, homepage } = JSON.parse(readFileSync(join(root, "package.json"), "utf8"));
  const text = readFileSync(join(root, "LICENSE"), "utf8").trim();
  return `${name} ${version} (${license}), ${homepage}\n\n${text}\n`;
});
writeFileSync(join(out, "THIRD_PARTY_LICENSES.txt"),
  "The viewer's page (viewer.js) bundles the following packages from npm.\n\n" +
  sections.join("\n" + "-".repeat(78) + "\n\n"));
