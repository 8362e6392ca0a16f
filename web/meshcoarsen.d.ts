// Types of meshcoarsen.js: a triangle mesh coarsened to exactly n vertices
// of nearly equilateral triangles, in WebAssembly.

/** Positions: x, y, z of each vertex. */
export type Positions = Float32Array | Float64Array | ArrayLike<number>;
/** Indices: the three vertices of each triangle, counter-clockwise. */
export type Indices = Uint32Array | Uint16Array | Int32Array | ArrayLike<number>;

/** Options of the coarsening: the program's options (meshcoarsen coarsen
    --help), camelCase or snake_case. */
export interface CoarsenOptions {
  /** the seed of init "grow"'s seeds (0 to 2^64 - 1) */
  seed?: number | bigint | string;
  /** how the clusters start: hierarchical face clustering or grown regions */
  init?: 'hfc' | 'grow';
  /** where each cluster's vertex goes */
  place?: 'surface' | 'qem' | 'vertex';
  /** rounds of relaxation of the vertices (0 none to 100, default 1) */
  relax?: number;
  /** rounds of valence flips and tangential relaxation (0 to 100, default 3) */
  optimize?: number;
  /** handles thinner than this many cluster diameters around are cut (0 keeps every handle) */
  minHandle?: number;
  /** cluster sizes follow the curvature, neighbours' sizes in a ratio of about this (1 to 10) */
  adapt?: number;
  /** edges whose faces meet at more than this many degrees are sharp (0 none to 180, default 40) */
  sharp?: number;
  /** faces are split until none has more than 1/S of its component's area per cluster */
  facesPerCluster?: number;
  /** how n is shared over the input's parts */
  budget?: 'shape' | 'area';
  /** also weld vertices closer than this share of the bounding-box diagonal */
  weldTolerance?: number;
  /** called with the share of the run done, in [0, 1], only forward, and the
      stage's name; returning false cancels the run (MCO_ERROR_CANCELLED);
      what it throws cancels the run and is thrown again */
  onProgress?: (done: number, stage: string) => boolean | void;
}

/** The report of a run: the program's `coarsen --json` object (docs/json.md). */
export interface CoarsenReport {
  output: { vertices: number; faces: number; [key: string]: unknown };
  [key: string]: unknown;
}

export interface Mesh<P = Float64Array> {
  positions: P;
  indices: Uint32Array;
}

export interface CoarsenResult<P> extends Mesh<P> {
  report: CoarsenReport;
}

/** An error of the library, with its message ("n=2 is out of range: this mesh
    takes 4 to 69812 vertices"). */
export class MeshcoarsenError extends Error {
  /** the library's result name: "MCO_ERROR_RANGE", "MCO_ERROR_PARSE", "MCO_ERROR_CANCELLED", ... */
  code: string;
  /** for MCO_ERROR_RANGE: the counts this mesh takes */
  nMin?: number;
  nMax?: number;
}

/** Loads the module once (every call awaits it): by default meshcoarsen.wasm
    beside meshcoarsen.js, else the URL or bytes given. */
export function init(source?: string | URL | ArrayBuffer | ArrayBufferView | WebAssembly.Module): Promise<unknown>;

/** The library's version, "0.1.0". */
export function version(): Promise<string>;

/** Coarsens a triangle mesh to exactly n vertices (a count, or a share of the
    cleaned input's vertices such as "5%"). Positions come back as Float64Array
    when given so, else as Float32Array. */
export function coarsen(
  positions: Float64Array,
  indices: Indices,
  n: number | string,
  options?: CoarsenOptions,
): Promise<CoarsenResult<Float64Array>>;
export function coarsen(
  positions: Positions,
  indices: Indices,
  n: number | string,
  options?: CoarsenOptions,
): Promise<CoarsenResult<Float32Array>>;

/** Reads a mesh from a file's bytes: PLY, OBJ, OFF or STL, told by the
    name's extension (".gz" decompressed first). Polygons become fans. */
export function readMesh(bytes: ArrayBuffer | ArrayBufferView, name: string): Promise<Mesh>;

/** A mesh as a file's bytes: "ply" (binary little-endian, or ascii), "obj",
    "off" or "stl" (binary). */
export function writeMesh(
  positions: Positions,
  indices: Indices,
  format: 'ply' | 'obj' | 'off' | 'stl',
  options?: { ascii?: boolean },
): Promise<Uint8Array>;

/** The same calls in a module worker, one at a time, off the page's thread.
    The module is compiled once, on the page, and given to each worker. */
export class MeshcoarsenWorker {
  /** `url`: worker.js, by default the one beside meshcoarsen.js; `wasm`: the
      module's URL, bytes or compiled module, by default meshcoarsen.wasm
      beside meshcoarsen.js */
  constructor(url?: string | URL, wasm?: string | URL | ArrayBuffer | ArrayBufferView | WebAssembly.Module);
  coarsen(
    positions: Float64Array,
    indices: Indices,
    n: number | string,
    options?: CoarsenOptions,
  ): Promise<CoarsenResult<Float64Array>>;
  coarsen(
    positions: Positions,
    indices: Indices,
    n: number | string,
    options?: CoarsenOptions,
  ): Promise<CoarsenResult<Float32Array>>;
  readMesh(bytes: ArrayBuffer | ArrayBufferView, name: string): Promise<Mesh>;
  writeMesh(
    positions: Positions,
    indices: Indices,
    format: 'ply' | 'obj' | 'off' | 'stl',
    options?: { ascii?: boolean },
  ): Promise<Uint8Array>;
  /** Stops the call running (its promise and those waiting reject with
      MCO_ERROR_CANCELLED); the next call starts a new worker. */
  cancel(): void;
  /** Ends the worker (as cancel). */
  terminate(): void;
}
