// Runs of the WebAssembly module in headless Chromium for
// bench/bench_web.sh: each run a new browser with a new profile (a first
// visit: nothing compiled or cached), a page of the package's origin that
// imports meshcoarsen.js, fetches MESH, reads it, coarsens it to N twice on
// the page's thread and writes binary PLY; then opens the page again in the
// same browser (a returning visit: the module from the browser's cache, with
// its compiled code where the browser kept it) for one more call, and once
// more after the browser was closed and started again on the same profile
// (a visit another day). Prints one JSON line per run of the seconds of the
// first and the second call and of the returning visits' calls, and writes
// the first output to OUT.
//
//   node bench/bench_wasm_browser.mjs PACKAGE_DIR MESH N OUT RUNS
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { serve, launch, open } from '../tests/browser.mjs';

const [pkg, mesh, n, out, runs] = process.argv.slice(2);
const server = await serve(pkg, {
  '/__bench__.html': () => '<!doctype html><title>bench</title>',
  '/__mesh__/mesh.ply': () => fs.readFileSync(mesh),
});
const folder = fs.mkdtempSync(path.join(os.tmpdir(), 'bench-browser-'));
try {
  for (let run = 0; run < Number(runs || 1); ++run) {
    const tab = await launch(folder);
    try {
      if (!(await open(tab, `${server.url}/__bench__.html`))) throw new Error('the page did not load');
      // the page's part: the package and the mesh, read
      const load = `const m = await import('/meshcoarsen.js');
        const input = await m.readMesh(new Uint8Array(await (await fetch('/__mesh__/mesh.ply')).arrayBuffer()), 'mesh.ply');`;
      const once = `(async () => {
        ${load}
        const t = performance.now();
        await m.coarsen(input.positions, input.indices, ${JSON.stringify(n)});
        return (performance.now() - t) / 1000;
      })()`;
      const r = await tab.evaluate(`(async () => {
        ${load}
        let t = performance.now();
        const result = await m.coarsen(input.positions, input.indices, ${JSON.stringify(n)});
        const first = (performance.now() - t) / 1000;
        t = performance.now();
        await m.coarsen(input.positions, input.indices, ${JSON.stringify(n)});
        const second = (performance.now() - t) / 1000;
        const ply = await m.writeMesh(result.positions, result.indices, 'ply');
        let binary = '';
        for (let i = 0; i < ply.length; i += 32768) binary += String.fromCharCode(...ply.subarray(i, i + 32768));
        return { first, second, ply: btoa(binary) };
      })()`);
      if (run === 0) fs.writeFileSync(out, Buffer.from(r.ply, 'base64'));
      await new Promise((resolve) => setTimeout(resolve, 3000)); // time for the browser to keep the code
      if (!(await open(tab, `${server.url}/__bench__.html?again`))) throw new Error('the page did not load again');
      const returning = await tab.evaluate(once);
      await tab.close();
      const later = await launch(folder, tab.profile);
      let restarted;
      try {
        if (!(await open(later, `${server.url}/__bench__.html?later`))) throw new Error('the page did not load later');
        restarted = await later.evaluate(once);
      } finally {
        await later.close();
      }
      console.log(JSON.stringify({ first: r.first, second: r.second, returning, restarted }));
    } finally {
      await tab.close();
    }
  }
} finally {
  server.close();
  fs.rmSync(folder, { recursive: true, force: true });
}
