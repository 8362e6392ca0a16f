// The npm package (web/) from Node, as installed from its tarball into a
// project: run from that project's folder (it imports 'meshcoarsen').
// Checks the version, exactly n and the program's own bytes on several
// meshes and options, positions' types, shares, options by the program's
// names and by camelCase, errors as MeshcoarsenError with the library's
// messages (range, unknown option, a malformed file with its place, an
// index out of range, bad arrays), progress (only forward, to 1; false
// cancels; a throw comes out), the module working on after each failure
// without its memory growing, gzip, and every format written and read back.
//
//   node web_test.mjs MESHES_DIR PROGRAM OUT_DIR
import { coarsen, readMesh, writeMesh, version, init, MeshcoarsenError } from 'meshcoarsen';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';

const [meshes, program, outDir] = process.argv.slice(2);
let failures = 0;
function check(what, ok, detail = '') {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}${ok || !detail ? '' : ': ' + detail}`);
  if (!ok) failures++;
}
async function error(promise) {
  try {
    await promise;
    return null;
  } catch (e) {
    return e;
  }
}
const file = (name) => path.join(meshes, name);
const load = async (name) => readMesh(fs.readFileSync(file(name)), name);
const equal = (a, b) => a.length === b.length && a.every((v, i) => v === b[i]);

const pkg = JSON.parse(fs.readFileSync('node_modules/meshcoarsen/package.json'));
const programVersion = execFileSync(program, ['--version']).toString().trim();
check('version() is the library\'s and the package\'s', (await version()) === pkg.version && programVersion.includes(pkg.version),
  `${await version()} ${pkg.version} ${programVersion}`);

// the program's bytes: same input, options, one thread
const cases = [
  ['bunny.ply', 2000, {}, []],
  ['fandisk.ply', 800, { sharp: 30 }, ['--sharp', '30']],
  ['spider_dirty.ply', 600, {}, []],
  ['elephant_holes.ply', 300, { init: 'grow', seed: 7, minHandle: 2 }, ['--init', 'grow', '--seed', '7', '--min-handle', '2']],
  ['igea.ply', '2%', { adapt: 2, place: 'qem' }, ['--adapt', '2', '--place', 'qem']],
];
for (const [name, n, options, args] of cases) {
  const mesh = await load(name);
  const out = await coarsen(mesh.positions, mesh.indices, n, options);
  const expected = path.join(outDir, `native_${name}`);
  execFileSync(program, ['coarsen', file(name), expected, '-n', String(n), '--threads', '1', ...args]);
  const native = await readMesh(fs.readFileSync(expected), expected);
  const count = out.positions.length / 3;
  check(`${name} to ${n}: ${count} vertices, the report's, the program's`, count === native.positions.length / 3 &&
    out.report.output.vertices === count && (typeof n === 'number' ? count === n : true), `${count}`);
  const bytes = await writeMesh(out.positions, out.indices, 'ply');
  check(`${name} to ${n}: the program's bytes`, Buffer.compare(Buffer.from(bytes), fs.readFileSync(expected)) === 0);
}

// types and shapes of what comes back
const bunny = await load('bunny.ply');
check('readMesh gives Float64Array positions and Uint32Array indices',
  bunny.positions instanceof Float64Array && bunny.indices instanceof Uint32Array && bunny.positions.length === 3 * 35947);
const f32 = await coarsen(new Float32Array(bunny.positions), bunny.indices, 500);
const f64 = await coarsen(bunny.positions, Array.from(bunny.indices), 500);
check('Float32Array in, Float32Array out; Float64Array in, Float64Array out',
  f32.positions instanceof Float32Array && f64.positions instanceof Float64Array && f64.indices instanceof Uint32Array);
check('a plain array of indices works as Uint32Array', f64.indices.length === 3 * f64.report.output.faces);

// errors
// the bytes of the module's heap in use (its memory itself never shrinks)
const heap = async () => (await init()).exports.web_heap_used();
const heapAtStart = await heap();
const range = await error(coarsen(bunny.positions, bunny.indices, 2));
check('n out of range: MeshcoarsenError MCO_ERROR_RANGE with the range', range instanceof MeshcoarsenError &&
  range.code === 'MCO_ERROR_RANGE' && range.nMin === 3 && range.nMax > 35947 &&
  /^n=2 is out of range: this mesh takes 3 to \d+ vertices$/.test(range.message), range && range.message);
const unknown = await error(coarsen(bunny.positions, bunny.indices, 100, { colour: 'red' }));
check('an unknown option names itself', unknown && unknown.code === 'MCO_ERROR_INVALID_ARGUMENT' &&
  /unknown option 'colour'/.test(unknown.message), unknown && unknown.message);
const badValue = await error(coarsen(bunny.positions, bunny.indices, 100, { relax: 101 }));
check('a value out of an option\'s range says what it takes', badValue && /^relax takes a whole number .* not '101'$/.test(badValue.message),
  badValue && badValue.message);
const badIndex = await error(coarsen(new Float64Array(9), new Uint32Array([0, 1, 7]), 3));
check('an index out of range: the face and the vertex', badIndex instanceof MeshcoarsenError &&
  badIndex.code === 'MCO_ERROR_INVALID_ARGUMENT' &&
  badIndex.message === 'coarsen: face 0 refers to vertex 7, but the vertices are 0 to 2', String(badIndex));
const nan = new Float64Array(bunny.positions);
nan[3 * 100 + 1] = NaN;
const badNumber = await error(coarsen(nan, bunny.indices, 1000));
check('a coordinate not finite: the vertex and the column', badNumber && badNumber.code === 'MCO_ERROR_INVALID_ARGUMENT' &&
  badNumber.message === 'coarsen: vertex 100 has a coordinate that is not finite (nan in column 1)', String(badNumber));
const bigints = await error(coarsen(bunny.positions, new BigInt64Array(bunny.indices.length), 1000));
check('BigInt arrays are refused', bigints && bigints.code === 'MCO_ERROR_INVALID_ARGUMENT', String(bigints));
const symbols = await error(coarsen([0, 0, 0, 1, 0, 0, Symbol('x'), 1, 0], [0, 1, 2], 3));
check('an array of what is not numbers is refused', symbols && symbols.code === 'MCO_ERROR_INVALID_ARGUMENT', String(symbols));
const arrayLike = await coarsen({ length: 9, 0: 0, 1: 0, 2: 0, 3: 1, 4: 0, 5: 0, 6: 0, 7: 1, 8: 0 }, [0, 1, 2], 3);
check('array-likes are taken', arrayLike.positions.length === 9);
const badArray = await error(coarsen(new Float64Array(10), new Uint32Array(3), 3));
check('positions not in triples are refused', badArray && badArray.code === 'MCO_ERROR_INVALID_ARGUMENT');
const noN = await error(coarsen(bunny.positions, bunny.indices));
check('n is required', noN && /n is required/.test(noN.message));
const ply = fs.readFileSync(file('bunny.ply'));
const truncated = await error(readMesh(ply.subarray(0, ply.length - 100), 'cut.ply'));
check('a truncated PLY: MCO_ERROR_PARSE naming the file and the place', truncated && truncated.code === 'MCO_ERROR_PARSE' &&
  /^cut\.ply: /.test(truncated.message), truncated && truncated.message);
const badObj = await error(readMesh(new TextEncoder().encode('v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n'), 'bad.obj'));
check('an OBJ face past its vertices: the line', badObj && /^bad\.obj:4: /.test(badObj.message), badObj && badObj.message);
const noFormat = await error(readMesh(ply, 'bunny.xyz'));
check('an unknown extension: MCO_ERROR_UNKNOWN_FORMAT', noFormat && noFormat.code === 'MCO_ERROR_UNKNOWN_FORMAT');

// progress
let shares = [], stages = new Set();
const withProgress = await coarsen(bunny.positions, bunny.indices, 1000, {
  onProgress: (done, stage) => {
    shares.push(done);
    stages.add(stage);
  },
});
check(`progress only moves forward, to 1 (${shares.length} calls, stages ${[...stages].join(' ')})`,
  shares.length > 10 && shares.every((v, i) => v >= 0 && v <= 1 && (i === 0 || v >= shares[i - 1])) &&
  shares[shares.length - 1] === 1 && stages.has('init'));
const before = await heap();
const cancelled = await error(coarsen(bunny.positions, bunny.indices, 1000, { onProgress: (done) => done < 0.5 }));
check('onProgress returning false cancels: MCO_ERROR_CANCELLED', cancelled && cancelled.code === 'MCO_ERROR_CANCELLED',
  String(cancelled));
const thrown = await error(coarsen(bunny.positions, bunny.indices, 1000, {
  onProgress: (done) => {
    if (done > 0.3) throw new RangeError('stop here');
  },
}));
check('what onProgress throws comes out', thrown instanceof RangeError && thrown.message === 'stop here', String(thrown));
const failures_ = [
  () => coarsen(bunny.positions, bunny.indices, 1000, { onProgress: () => false }),
  () => coarsen(bunny.positions, bunny.indices, 1000, { onProgress: () => { throw new Error('x'); } }),
  () => coarsen(bunny.positions, bunny.indices, 2),
  () => coarsen(bunny.positions, bunny.indices, 100, { relax: 101 }),
  () => coarsen(nan, bunny.indices, 1000),
  () => coarsen(bunny.positions, new BigInt64Array(bunny.indices.length), 1000),
  () => coarsen(new Float64Array(9), new Uint32Array([0, 1, 7]), 3),
  () => readMesh(ply.subarray(0, 5000), 'cut.ply'),
  () => readMesh(ply, 'bunny.xyz'),
  () => writeMesh(bunny.positions, new BigInt64Array(bunny.indices.length), 'ply'),
  () => writeMesh(bunny.positions, bunny.indices, 'gltf'),
];
for (let i = 0; i < 2; ++i) for (const f of failures_) await error(f());
const again = await coarsen(bunny.positions, bunny.indices, 1000);
const after = await heap();
check(`after ${2 * failures_.length} failures of every kind the module works on, the same, its heap as before (${before} bytes in use)`,
  equal(again.indices, withProgress.indices) && equal(again.positions, withProgress.positions) && after === before,
  `${before} -> ${after}`);

// gzip and every format
const gz = await readMesh(zlib.gzipSync(ply), 'bunny.ply.gz');
check('a .gz file is read', equal(gz.positions, bunny.positions) && equal(gz.indices, bunny.indices));
for (const format of ['ply', 'obj', 'off', 'stl']) {
  const bytes = await writeMesh(f64.positions, f64.indices, format);
  const back = await readMesh(bytes, `x.${format}`);
  // STL has a vertex per corner, in float
  const positionsBack = format === 'stl'
    ? back.positions.length === 3 * f64.indices.length &&
      back.positions.every((v, i) => v === Math.fround(f64.positions[3 * f64.indices[Math.floor(i / 3)] + (i % 3)]))
    : equal(back.positions, f64.positions);
  check(`${format}: written and read back the same (${bytes.length} bytes)`,
    back.indices.length === f64.indices.length && positionsBack);
}
const ascii = new TextDecoder().decode((await writeMesh(f64.positions, f64.indices, 'ply', { ascii: true })).subarray(0, 40));
check('ascii PLY', ascii.startsWith('ply\nformat ascii 1.0'), ascii);
const badFormat = await error(writeMesh(f64.positions, f64.indices, 'gltf'));
check('an unknown output format is refused by its name', badFormat && badFormat.code === 'MCO_ERROR_UNKNOWN_FORMAT' &&
  badFormat.message === "unknown format 'gltf' (ply, obj, off or stl)", String(badFormat));

// pointers past 2 GiB of the module's memory (it may grow to 4 GiB)
const e = (await init()).exports;
const fillers = [0, 1, 2].map(() => e.web_alloc(800 * 1024 * 1024)); // one block is at most 2 GiB
check('2.4 GB taken in the module', fillers.every((f) => f > 0), String(fillers));
if (fillers.every((f) => f > 0)) {
  try {
    const far = await coarsen(f64.positions, f64.indices, 100);
    const bytes = await writeMesh(far.positions, far.indices, 'ply');
    const back = await readMesh(bytes, 'far.ply');
    check('with the heap past 2 GiB, coarsen, writeMesh and readMesh work', far.positions.length === 300 &&
      equal(back.positions, far.positions) && (await heap()) > 2 ** 31);
  } catch (e) {
    check('with the heap past 2 GiB, coarsen, writeMesh and readMesh work', false, String(e));
  }
  for (const f of fillers) e.web_free(f);
}
check('every call freed what it took', (await heap()) === heapAtStart || (await heap()) <= before, `${heapAtStart} ${await heap()}`);

console.log(failures ? `${failures} failed` : 'all passed');
process.exit(failures ? 1 : 0);
