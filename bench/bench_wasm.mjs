// One run of the WebAssembly module from Node for bench/bench_web.sh: reads
// MESH, coarsens it to N (the first call of a fresh process, as a user's
// first run is), writes OUT as binary PLY; with --again, then coarsens once
// more in the same process (the module compiled and warmed up). Prints one
// JSON line of the seconds of each step.
//
//   node bench/bench_wasm.mjs PACKAGE_DIR MESH N OUT [--again]
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';

const [pkg, mesh, n, out, again] = process.argv.slice(2);
const { init, readMesh, coarsen, writeMesh } = await import(pathToFileURL(path.join(pkg, 'meshcoarsen.js')));
const seconds = (from) => (performance.now() - from) / 1000;
let t = performance.now();
await init();
const load = seconds(t);
t = performance.now();
const input = await readMesh(fs.readFileSync(mesh), mesh);
const read = seconds(t);
t = performance.now();
const result = await coarsen(input.positions, input.indices, n);
const first = seconds(t);
t = performance.now();
fs.writeFileSync(out, await writeMesh(result.positions, result.indices, 'ply'));
const write = seconds(t);
let warm = null;
if (again === '--again') {
  t = performance.now();
  await coarsen(input.positions, input.indices, n);
  warm = seconds(t);
}
const memory = (await init()).exports.memory.buffer.byteLength;
console.log(JSON.stringify({ load, read, coarsen: first, write, warm, memory }));
