// meshcoarsen for JavaScript: a triangle mesh coarsened to exactly n vertices
// of nearly equilateral triangles (docs/method.md), in WebAssembly, from a
// browser module, a Web Worker or Node 18+. This module loads
// meshcoarsen.wasm (built by build.sh from the library and binding.c), gives
// it the few functions it imports, and turns typed arrays into meshes in its
// memory and back. MeshcoarsenWorker runs the same calls in a module worker
// (worker.js), so that a page stays responsive while it works.

const WASI_ESUCCESS = 0;
const WASI_EBADF = 8;

/** An error of the library: `code` is its result's name ("MCO_ERROR_RANGE"). */
export class MeshcoarsenError extends Error {
  constructor(message, code, details) {
    super(message);
    this.name = 'MeshcoarsenError';
    this.code = code;
    if (details) Object.assign(this, details);
  }
}

const isNode = typeof process === 'object' && !!(process.versions && process.versions.node);

// The compiled module from its URL, bytes or itself. Fetched as
// application/wasm, it is compiled as it arrives, which also lets a browser
// keep the optimised code for the next visit (Chromium's code cache).
async function compile(source) {
  if (source instanceof WebAssembly.Module) return source;
  if (source instanceof ArrayBuffer || ArrayBuffer.isView(source)) return WebAssembly.compile(source);
  const url = source instanceof URL ? source : new URL(String(source), import.meta.url);
  if (url.protocol === 'file:' && isNode) {
    const fs = await import(/* webpackIgnore: true */ /* @vite-ignore */ 'node:fs/promises');
    return WebAssembly.compile(await fs.readFile(url));
  }
  const response = await fetch(url);
  if (!response.ok) throw new Error(`cannot load ${url}: HTTP ${response.status}`);
  const type = response.headers.get('content-type') || '';
  if (typeof WebAssembly.compileStreaming === 'function' && type.split(';')[0].trim() === 'application/wasm')
    return WebAssembly.compileStreaming(response);
  return WebAssembly.compile(await response.arrayBuffer());
}

// One instance of the module: its exports, and views of its memory made
// again whenever the memory has grown.
class Instance {
  constructor() {
    this.exports = null;
    this.onProgress = null; // set for the length of a coarsening
    this.thrown = null; // what onProgress threw, to be thrown again after the call
    this.output = ''; // what the library writes on its stderr, if anything
  }

  imports() {
    const view = () => new DataView(this.exports.memory.buffer);
    return {
      env: {
        progress: (stage, done) => {
          if (!this.onProgress) return 0;
          try {
            return this.onProgress(done, this.string(stage)) === false ? 1 : 0;
          } catch (e) {
            this.thrown = e;
            return 1;
          }
        },
        emscripten_notify_memory_growth: () => {},
      },
      wasi_snapshot_preview1: {
        clock_time_get: (id, precision, out) => {
          const now = typeof performance === 'object' ? performance.now() : Date.now();
          view().setBigUint64(out, BigInt(Math.round(now * 1e6)), true);
          return WASI_ESUCCESS;
        },
        environ_sizes_get: (count, size) => {
          view().setUint32(count, 0, true);
          view().setUint32(size, 0, true);
          return WASI_ESUCCESS;
        },
        environ_get: () => WASI_ESUCCESS,
        fd_write: (fd, iovs, iovsLength, written) => {
          if (fd !== 1 && fd !== 2) return WASI_EBADF;
          let total = 0;
          for (let i = 0; i < iovsLength; ++i) {
            const base = view().getUint32(iovs + 8 * i, true);
            const length = view().getUint32(iovs + 8 * i + 4, true);
            this.output += new TextDecoder().decode(this.bytes(base, length));
            total += length;
          }
          view().setUint32(written, total, true);
          return WASI_ESUCCESS;
        },
      },
    };
  }

  async load(source) {
    const instance = await WebAssembly.instantiate(await compile(source), this.imports());
    // the module's functions give pointers, sizes and counts as signed 32-bit
    // numbers: read unsigned, a pointer past 2 GiB stays one
    const exports = { memory: instance.exports.memory };
    for (const [name, value] of Object.entries(instance.exports))
      if (typeof value === 'function') exports[name] = (...args) => value(...args) >>> 0;
    this.exports = exports;
    instance.exports._initialize();
    return this;
  }

  bytes(pointer, length) {
    return new Uint8Array(this.exports.memory.buffer, pointer, length);
  }

  string(pointer) {
    const memory = new Uint8Array(this.exports.memory.buffer);
    let end = pointer;
    while (memory[end]) ++end;
    return new TextDecoder().decode(memory.subarray(pointer, end));
  }

  // NUL-terminated UTF-8 of `text` in the module's memory; free with web_free.
  cString(text) {
    const utf8 = new TextEncoder().encode(text);
    const pointer = this.alloc(utf8.length + 1);
    const memory = this.bytes(pointer, utf8.length + 1);
    memory.set(utf8);
    memory[utf8.length] = 0;
    return pointer;
  }

  alloc(size) {
    const pointer = this.exports.web_alloc(size);
    if (!pointer) throw new MeshcoarsenError('out of memory', 'MCO_ERROR_OUT_OF_MEMORY');
    return pointer;
  }

  // A mesh of the module made from the caller's arrays.
  meshFrom(positions, indices) {
    checkMesh(positions, indices);
    const e = this.exports;
    const mesh = e.web_mesh_new(positions.length / 3, indices.length / 3);
    if (!mesh) throw new MeshcoarsenError('out of memory', 'MCO_ERROR_OUT_OF_MEMORY');
    try {
      const buffer = e.memory.buffer;
      new Float64Array(buffer, e.web_mesh_positions(mesh), positions.length).set(positions);
      new Uint32Array(buffer, e.web_mesh_indices(mesh), indices.length).set(indices);
    } catch (error) {
      e.web_mesh_free(mesh);
      throw new MeshcoarsenError(`the arrays cannot be read as numbers: ${error.message}`, 'MCO_ERROR_INVALID_ARGUMENT');
    }
    return mesh;
  }

  // Copies of a mesh's arrays, positions as Float32Array or Float64Array.
  meshArrays(mesh, PositionArray) {
    const e = this.exports;
    const buffer = e.memory.buffer;
    const vertices = e.web_mesh_vertex_count(mesh);
    const faces = e.web_mesh_face_count(mesh);
    return {
      positions: new PositionArray(new Float64Array(buffer, e.web_mesh_positions(mesh), 3 * vertices)),
      indices: new Uint32Array(buffer, e.web_mesh_indices(mesh), 3 * faces).slice(),
    };
  }

  // Throws the result's error (and frees it) unless it succeeded.
  check(result) {
    const e = this.exports;
    if (!result) throw new MeshcoarsenError('out of memory', 'MCO_ERROR_OUT_OF_MEMORY');
    if (e.web_result_code(result) === 0) return result;
    let message, code, details;
    try {
      message = this.string(e.web_result_message(result));
      code = this.string(e.web_result_name(result));
      const report = e.web_result_report(result);
      details = report ? JSON.parse(this.string(report)) : null;
    } finally {
      e.web_result_free(result);
    }
    const range = details && 'n_min' in details ? { nMin: details.n_min, nMax: details.n_max } : null;
    throw new MeshcoarsenError(message, code, range);
  }

  coarsen(positions, indices, n, options = {}) {
    const e = this.exports;
    const { onProgress, ...rest } = options;
    const list = optionList(n, rest);
    const mesh = this.meshFrom(positions, indices);
    let text;
    try {
      text = this.cString(list);
    } catch (error) {
      e.web_mesh_free(mesh);
      throw error;
    }
    this.onProgress = onProgress || null;
    this.thrown = null;
    let result;
    try {
      result = e.web_coarsen(mesh, text, onProgress ? 1 : 0);
    } finally {
      this.onProgress = null;
      e.web_free(text);
    }
    if (this.thrown) {
      e.web_result_free(result);
      const thrown = this.thrown;
      this.thrown = null;
      throw thrown;
    }
    this.check(result);
    try {
      const PositionArray = positions instanceof Float64Array ? Float64Array : Float32Array;
      const out = this.meshArrays(e.web_result_mesh(result), PositionArray);
      out.report = JSON.parse(this.string(e.web_result_report(result)));
      return out;
    } finally {
      e.web_result_free(result);
    }
  }

  readMesh(bytes, name) {
    const e = this.exports;
    const data = toBytes(bytes);
    const text = this.cString(String(name));
    let pointer = 0, result;
    try {
      pointer = this.alloc(data.length);
      this.bytes(pointer, data.length).set(data);
      result = this.check(e.web_read(pointer, data.length, text));
    } finally {
      e.web_free(pointer);
      e.web_free(text);
    }
    try {
      return this.meshArrays(e.web_result_mesh(result), Float64Array);
    } finally {
      e.web_result_free(result);
    }
  }

  writeMesh(positions, indices, format, options = {}) {
    const e = this.exports;
    const text = this.cString(String(format));
    let mesh = 0, result;
    try {
      mesh = this.meshFrom(positions, indices);
      result = this.check(e.web_write(mesh, text, options.ascii ? 1 : 0));
    } finally {
      e.web_mesh_free(mesh);
      e.web_free(text);
    }
    try {
      return this.bytes(e.web_result_bytes(result), e.web_result_size(result)).slice();
    } finally {
      e.web_result_free(result);
    }
  }
}

function checkMesh(positions, indices) {
  const arrayLike = (a) =>
    a !== null && typeof a === 'object' && Number.isSafeInteger(a.length) && a.length >= 0 &&
    !(a instanceof DataView) && !(typeof BigInt64Array === 'function' && (a instanceof BigInt64Array || a instanceof BigUint64Array));
  if (!arrayLike(positions) || positions.length % 3)
    throw new MeshcoarsenError('positions must be an array of x, y, z triples', 'MCO_ERROR_INVALID_ARGUMENT');
  if (!arrayLike(indices) || indices.length % 3)
    throw new MeshcoarsenError('indices must be an array of triangles, 3 per face', 'MCO_ERROR_INVALID_ARGUMENT');
  if (positions.length / 3 > 0xfffffffe || indices.length / 3 > 0xfffffffe)
    throw new MeshcoarsenError('more than 2^32 - 2 vertices or faces', 'MCO_ERROR_TOO_LARGE');
}

function toBytes(bytes) {
  if (bytes instanceof Uint8Array) return bytes;
  if (bytes instanceof ArrayBuffer) return new Uint8Array(bytes);
  if (ArrayBuffer.isView(bytes)) return new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  throw new MeshcoarsenError('the file is not bytes (Uint8Array or ArrayBuffer)', 'MCO_ERROR_INVALID_ARGUMENT');
}

// The options as the binding takes them: "name\0value\0", names as the
// program spells them ("minHandle" and "min_handle" are "min-handle").
function optionList(n, options) {
  if (n === undefined || n === null)
    throw new MeshcoarsenError('n is required: a vertex count, or a share such as "5%"', 'MCO_ERROR_INVALID_ARGUMENT');
  let list = `n\0${n}\0`;
  for (const [key, value] of Object.entries(options)) {
    if (value === undefined) continue;
    const name = key.replace(/[A-Z]/g, (c) => '-' + c.toLowerCase()).replace(/_/g, '-');
    if (/\0/.test(name) || /\0/.test(String(value)) || !name)
      throw new MeshcoarsenError(`option '${key}' is not a name and value`, 'MCO_ERROR_INVALID_ARGUMENT');
    list += `${name}\0${value === true ? '' : value}\0`;
  }
  return list + '\0';
}

let loading = null, loadedFrom = null;

/** Loads the module (once); `source` is its URL, bytes or compiled
    WebAssembly.Module, by default meshcoarsen.wasm beside this file. Every
    function below awaits it. */
export function init(source) {
  if (!loading) {
    loadedFrom = source || loadedFrom || new URL('./meshcoarsen.wasm', import.meta.url);
    const started = new Instance().load(loadedFrom);
    loading = started;
    started.catch(() => {
      if (loading === started) loading = null;
    });
  }
  return loading;
}

// A call of the module's. Should the module trap (a bug), its instance is
// dropped, and the next call makes a new one from the same source.
async function guarded(call) {
  const started = init();
  const instance = await started;
  try {
    return call(instance);
  } catch (e) {
    if (!(e instanceof WebAssembly.RuntimeError)) throw e;
    if (loading === started) loading = null;
    throw new MeshcoarsenError(`the module stopped (${e.message}): a bug, please report it`, 'MCO_ERROR_INTERNAL');
  }
}

/** The library's version ("0.1.0"). */
export async function version() {
  const instance = await init();
  return instance.string(instance.exports.web_version());
}

/** Coarsens a triangle mesh to exactly n vertices. */
export async function coarsen(positions, indices, n, options) {
  return guarded((instance) => instance.coarsen(positions, indices, n, options));
}

/** Reads a mesh from a file's bytes: PLY, OBJ, OFF or STL, told by `name`'s extension.
    A gzip stream (".gz") is decompressed first where the platform can
    (DecompressionStream, Node's zlib). */
export async function readMesh(bytes, name) {
  let data = toBytes(bytes);
  if (/\.gz$/i.test(name)) {
    data = await gunzip(data, name);
    name = name.replace(/\.gz$/i, '');
  }
  return guarded((instance) => instance.readMesh(data, name));
}

/** A mesh as the bytes of a file: format "ply" (binary, or ascii with
    { ascii: true }), "obj", "off" or "stl". */
export async function writeMesh(positions, indices, format, options) {
  return guarded((instance) => instance.writeMesh(positions, indices, format, options));
}

async function gunzip(data, name) {
  try {
    if (typeof DecompressionStream === 'function') {
      const stream = new Blob([data]).stream().pipeThrough(new DecompressionStream('gzip'));
      return new Uint8Array(await new Response(stream).arrayBuffer());
    }
    if (isNode) {
      const zlib = await import(/* webpackIgnore: true */ /* @vite-ignore */ 'node:zlib');
      return new Uint8Array(zlib.gunzipSync(data));
    }
  } catch (e) {
    throw new MeshcoarsenError(`${name}: gzip stream is invalid: ${e.message}`, 'MCO_ERROR_PARSE');
  }
  throw new MeshcoarsenError(`${name}: cannot decompress gzip here`, 'MCO_ERROR_PARSE');
}

/** The same calls in a module worker (worker.js), one at a time, in order.
    cancel() stops the one running (its promise rejects with
    MCO_ERROR_CANCELLED) by ending the worker; the next call starts another.
    The module is compiled once, here, and given to each worker (which then
    shares its compiled code): `wasm` is its URL, bytes or module, by default
    meshcoarsen.wasm beside this file. */
export class MeshcoarsenWorker {
  constructor(url, wasm) {
    this.url = url || new URL('./worker.js', import.meta.url);
    this.compiled = null;
    this.wasm = wasm || new URL('./meshcoarsen.wasm', import.meta.url);
    this.worker = null;
    this.calls = new Map();
    this.next = 1;
  }

  start() {
    if (this.worker) return this.worker;
    this.worker = new Worker(this.url, { type: 'module' });
    this.moduleSent = false;
    this.worker.onmessage = ({ data }) => {
      const call = this.calls.get(data.id);
      if (!call) return;
      if (data.progress !== undefined) {
        if (!call.onProgress) return;
        // as in a call on this thread: false cancels, a throw cancels and comes out
        let verdict;
        try {
          verdict = call.onProgress(data.progress, data.stage);
        } catch (e) {
          this.stop(data.id, e);
          return;
        }
        if (verdict === false) this.stop(data.id, new MeshcoarsenError('cancelled', 'MCO_ERROR_CANCELLED'));
        return;
      }
      this.calls.delete(data.id);
      if (data.error) call.reject(new MeshcoarsenError(data.error.message, data.error.code, data.error.details));
      else call.resolve(data.result);
    };
    this.worker.onerror = (event) => {
      event.preventDefault();
      this.fail(new MeshcoarsenError(`the worker failed: ${event.message}`, 'MCO_ERROR_INTERNAL'));
    };
    return this.worker;
  }

  // The compiled module, compiled once (again after a failure).
  module() {
    if (!this.compiled) {
      const compiling = compile(this.wasm);
      this.compiled = compiling;
      compiling.catch(() => {
        if (this.compiled === compiling) this.compiled = null;
      });
    }
    return this.compiled;
  }

  call(op, args, onProgress) {
    const worker = this.start();
    const compiled = this.module();
    const id = this.next++;
    return new Promise((resolve, reject) => {
      this.calls.set(id, { resolve, reject, onProgress });
      const failed = (error) => {
        this.calls.delete(id);
        reject(error);
      };
      // every call waits for the module, in the order of the calls
      this.ready = (this.ready || Promise.resolve()).then(() => compiled).then(
        (module) => {
          if (this.worker !== worker || !this.calls.has(id)) return; // cancelled meanwhile
          if (!this.moduleSent) worker.postMessage({ module });
          this.moduleSent = true;
          try {
            worker.postMessage({ id, op, args, progress: !!onProgress });
          } catch (e) {
            failed(new MeshcoarsenError(`cannot give the arguments to the worker: ${e.message}`, 'MCO_ERROR_INVALID_ARGUMENT'));
          }
        },
        (e) => failed(new MeshcoarsenError(`cannot load the module: ${e.message}`, 'MCO_ERROR_OPEN')),
      );
    });
  }

  coarsen(positions, indices, n, options = {}) {
    const { onProgress, ...rest } = options;
    return this.call('coarsen', [positions, indices, n, rest], onProgress);
  }

  readMesh(bytes, name) {
    return this.call('readMesh', [bytes, name]);
  }

  writeMesh(positions, indices, format, options) {
    return this.call('writeMesh', [positions, indices, format, options]);
  }

  // Ends the worker: the call `id` rejects with `error`, the others with
  // `others` (cancelled unless given).
  stop(id, error, others = new MeshcoarsenError('cancelled', 'MCO_ERROR_CANCELLED')) {
    if (this.worker) this.worker.terminate();
    this.worker = null;
    for (const [key, call] of this.calls) call.reject(key === id ? error : others);
    this.calls.clear();
  }

  fail(error) {
    this.stop(null, error, error);
  }

  cancel() {
    this.fail(new MeshcoarsenError('cancelled', 'MCO_ERROR_CANCELLED'));
  }

  terminate() {
    this.cancel();
  }
}
