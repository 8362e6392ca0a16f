// The module worker of MeshcoarsenWorker (meshcoarsen.js): each message
// {id, op, args, progress} runs one of the module's calls here, off the
// page's thread, and answers {id, result} with the arrays transferred, or
// {id, error}; with `progress`, {id, progress, stage} messages come first.
// The first message, {module}, is the compiled module to instantiate.
import { coarsen, readMesh, writeMesh, init, MeshcoarsenError } from './meshcoarsen.js';

const calls = { coarsen, readMesh, writeMesh };

// Calls run one after another, in the order they came.
let queue = Promise.resolve();
let unloaded = null; // why the module given could not be instantiated

self.onmessage = ({ data }) => {
  if ('module' in data) queue = queue.then(() => init(data.module)).then(() => {}, (e) => (unloaded = e));
  else queue = queue.then(() => run(data));
};

async function run({ id, op, args, progress }) {
  try {
    if (unloaded) throw new MeshcoarsenError(`cannot load the module: ${unloaded.message}`, 'MCO_ERROR_OPEN');
    if (!calls[op]) throw new Error(`no call '${op}'`);
    if (op === 'coarsen' && progress) {
      args[3] = { ...args[3], onProgress: (done, stage) => self.postMessage({ id, progress: done, stage }) };
    }
    const result = await calls[op](...args);
    const transfer = [];
    for (const value of result instanceof Uint8Array ? [result] : Object.values(result))
      if (ArrayBuffer.isView(value)) transfer.push(value.buffer);
    self.postMessage({ id, result }, transfer);
  } catch (e) {
    const details = e.nMin !== undefined ? { nMin: e.nMin, nMax: e.nMax } : undefined;
    self.postMessage({ id, error: { message: e.message, code: e.code || 'MCO_ERROR_INTERNAL', details } });
  }
}
