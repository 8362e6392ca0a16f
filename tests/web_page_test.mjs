// The page (web/demo) in headless Chromium, driven through the DevTools
// protocol over a pipe (no package needed): served from a local folder, a
// mesh file set on its file input, n typed, Coarsen clicked; checks exactly
// n vertices out, both pictures drawn, the page responsive while the worker
// works (frames keep coming), the downloaded PLY (read back by the program:
// exactly n vertices, manifold), an n out of range reported with the
// library's message, and Cancel stopping a run, after which a run works;
// then the package as a browser module on the page's own thread: the mesh
// fetched (and a gzip copy of it, decompressed by the browser) and coarsened.
//
//   node tests/web_page_test.mjs PACKAGE_DIR MESH N PROGRAM OUT_DIR
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import { serve, launch, open } from './browser.mjs';

const [pkgArg, mesh, nText, program, outDir] = process.argv.slice(2);
const pkg = path.resolve(pkgArg);
const n = Number(nText);
let failures = 0;
function check(what, ok, detail = '') {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}${ok || !detail ? '' : ': ' + detail}`);
  if (!ok) failures++;
}

// the package's folder, served as it would be from any static server, and
// the mesh (and a gzip copy) for the page's own import of the package
const server = await serve(pkg, {
  '/__mesh__/mesh.ply': () => fs.readFileSync(mesh),
  '/__mesh__/mesh.ply.gz': () => zlib.gzipSync(fs.readFileSync(mesh)),
});
const page = `${server.url}/demo/index.html`;
const downloads = fs.mkdtempSync(path.join(outDir, 'downloads-'));
let tab;
try {
  tab = await launch(outDir);
} catch (e) {
  check('chromium starts', false, e.message);
  process.exit(1);
}
const { send, evaluate, events } = tab;

const deadline = Date.now() + 240000;
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));
// waits until the page's status is one of `states`, and gives it
async function settle(states) {
  while (Date.now() < deadline) {
    const s = await evaluate(`document.querySelector('#status').dataset.state`);
    if (states.includes(s)) return s;
    await sleep(100);
  }
  return 'timeout';
}
const statusText = () => evaluate(`document.querySelector('#status').textContent`);
async function run(value) {
  await evaluate(`document.querySelector('#n').value = ${JSON.stringify(String(value))};
    document.querySelector('#run').click()`);
  await settle(['running', 'done', 'error']);
}
// how many pixels of a canvas differ from its background
const drawn = (id) => evaluate(`(() => {
  const c = document.getElementById('${id}');
  const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
  let k = 0;
  for (let i = 0; i < d.length; i += 4) if (d[i] !== d[0] || d[i + 1] !== d[1] || d[i + 2] !== d[2]) k++;
  return k / (c.width * c.height);
})()`);

try {
  await send('Browser.setDownloadBehavior', { behavior: 'allow', downloadPath: downloads, eventsEnabled: true }, true);
  check(`the page loads from ${page}`, await open(tab, page, "document.querySelector('#file')"));
  const errors = () => events.filter((e) => e.method === 'Runtime.exceptionThrown');

  // the file in, as a user picks it
  const { root } = await send('DOM.getDocument', {});
  const { nodeId } = await send('DOM.querySelector', { nodeId: root.nodeId, selector: '#file' });
  await send('DOM.setFileInputFiles', { nodeId, files: [path.resolve(mesh)] });
  const loaded = await settle(['loaded', 'error']);
  check('the file is read', loaded === 'loaded', await statusText());
  const inputVertices = Number(await evaluate(`document.querySelector('#input-stats').dataset.vertices`));
  check('the input is shown with its vertices', inputVertices > n, String(inputVertices));

  // n out of range: the library's message
  await run(2);
  const refused = await settle(['done', 'error']);
  const refusal = await statusText();
  check('n = 2 is refused with the range', refused === 'error' && /out of range: this mesh takes \d+ to \d+ vertices/.test(refusal), refusal);

  // cancel a run, then run again
  await run(n);
  await evaluate(`document.querySelector('#cancel').click()`);
  const cancelled = await settle(['cancelled', 'done', 'error']);
  check('Cancel stops the run', cancelled === 'cancelled', await statusText());

  const started = Date.now();
  await run(n);
  const done = await settle(['done', 'error']);
  const seconds = (Date.now() - started) / 1000;
  check('the run ends', done === 'done', await statusText());
  const outVertices = Number(await evaluate(`document.querySelector('#output-stats').dataset.vertices`));
  check(`exactly ${n} vertices out`, outVertices === n, String(outVertices));
  const longest = await evaluate('window.meshcoarsenFrames.longest');
  // a page the run blocked would have one frame as long as the run
  check(`the page stays responsive (longest frame ${longest.toFixed(0)} ms of a ${seconds.toFixed(1)} s run)`,
    seconds > 2 && longest < 1000 && longest < (1000 * seconds) / 3, String(longest));
  while (Date.now() < deadline && Number(await evaluate(`document.querySelector('#output').dataset.drawn || 0`)) !== n) await sleep(100);
  const inputShare = await drawn('input'), outputShare = await drawn('output');
  check(`both pictures are drawn (${(100 * inputShare).toFixed(0)}% and ${(100 * outputShare).toFixed(0)}% of their pixels)`,
    inputShare > 0.05 && outputShare > 0.05 && Math.abs(inputShare - outputShare) < 0.1 * inputShare,
    `${inputShare} ${outputShare}`);
  const shot = await send('Page.captureScreenshot', { format: 'png' });
  fs.writeFileSync(path.join(outDir, 'page.png'), Buffer.from(shot.data, 'base64'));

  // the download, read back by the program
  await evaluate(`document.querySelector('#download').click()`);
  let file = null;
  while (Date.now() < deadline && !file) {
    file = fs.readdirSync(downloads).find((f) => f.endsWith('.ply'));
    await sleep(100);
  }
  check('Download PLY saves a file', !!file);
  if (file) {
    while (Date.now() < deadline && !events.some((e) => e.method === 'Browser.downloadProgress' && e.params.state === 'completed')) await sleep(100);
    const info = JSON.parse(execFileSync(program, ['info', path.join(downloads, file), '--json']).toString());
    check(`the downloaded file has exactly ${n} vertices, no non-manifold edge`,
      info.vertices === n && info.nonmanifold_edges === 0 && info.nonmanifold_vertices === 0,
      JSON.stringify(info).slice(0, 400));
  }
  // the package as a module of the page, on its own thread
  const direct = await evaluate(`(async () => {
    const m = await import('/meshcoarsen.js');
    const out = [];
    for (const name of ['mesh.ply', 'mesh.ply.gz']) {
      const bytes = new Uint8Array(await (await fetch('/__mesh__/' + name)).arrayBuffer());
      const input = await m.readMesh(bytes, name);
      const result = await m.coarsen(new Float32Array(input.positions), input.indices, 500);
      out.push([input.positions.length / 3, result.positions.length / 3, result.positions.constructor.name]);
    }
    return out;
  })()`);
  check('the package as a browser module: read (and gunzipped) and coarsened to exactly 500',
    direct.length === 2 && direct.every(([v, k, type]) => v === inputVertices && k === 500 && type === 'Float32Array'),
    JSON.stringify(direct));
  // MeshcoarsenWorker from the page's own script: onProgress's false and
  // throw as on the page's thread, a run after them, a module not found
  const worker = await evaluate(`(async () => {
    const m = await import('/meshcoarsen.js');
    const w = new m.MeshcoarsenWorker();
    const bytes = new Uint8Array(await (await fetch('/__mesh__/mesh.ply')).arrayBuffer());
    const input = await w.readMesh(bytes, 'mesh.ply');
    const outcome = (p) => p.then((r) => r.positions.length / 3, (e) => (e instanceof RangeError ? 'thrown' : e.code));
    const stopped = await outcome(w.coarsen(input.positions, input.indices, 300, { onProgress: (d) => d < 0.3 }));
    const thrown = await outcome(w.coarsen(input.positions, input.indices, 300, {
      onProgress: (d) => { if (d > 0.3) throw new RangeError('stop'); } }));
    const after = await outcome(w.coarsen(input.positions, input.indices, 300));
    w.terminate();
    const missing = await outcome(new m.MeshcoarsenWorker(undefined, '/nothing.wasm').coarsen(input.positions, input.indices, 300));
    return [stopped, thrown, after, missing];
  })()`);
  check('MeshcoarsenWorker: onProgress false cancels, a throw comes out, the next run works, a missing module is MCO_ERROR_OPEN',
    JSON.stringify(worker) === JSON.stringify(['MCO_ERROR_CANCELLED', 'thrown', 300, 'MCO_ERROR_OPEN']), JSON.stringify(worker));
  check('no exception on the page', errors().length === 0, JSON.stringify(errors()).slice(0, 800));
} catch (e) {
  check('the page test ran', false, e.stack + '\n' + tab.stderr().slice(-2000));
} finally {
  await tab.close();
  server.close();
}
console.log(failures ? `${failures} failed` : 'all passed');
process.exit(failures ? 1 : 0);
