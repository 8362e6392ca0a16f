// The package's TypeScript declarations, as a project uses them: compiled
// with tsc --strict --noEmit by tests/web_test.sh (a wrong type fails it).
import { coarsen, readMesh, writeMesh, version, MeshcoarsenError, MeshcoarsenWorker } from 'meshcoarsen';

async function main(bytes: Uint8Array): Promise<number> {
  const mesh = await readMesh(bytes, 'bunny.ply');
  const p64: Float64Array = mesh.positions;
  const out = await coarsen(p64, mesh.indices, 2000, { seed: 1n, minHandle: 2, init: 'grow' });
  const same: Float64Array = out.positions;
  const f32 = await coarsen(new Float32Array(p64), mesh.indices, '5%', {
    onProgress: (done: number, stage: string) => done < 1 && stage !== '',
  });
  const single: Float32Array = f32.positions;
  const file: Uint8Array = await writeMesh(single, f32.indices, 'obj');
  const v: string = await version();
  try {
    await coarsen(p64, mesh.indices, 2);
  } catch (e) {
    if (e instanceof MeshcoarsenError && e.code === 'MCO_ERROR_RANGE') return (e.nMin ?? 0) + (e.nMax ?? 0);
  }
  const worker = new MeshcoarsenWorker();
  const viaWorker = await worker.coarsen(p64, mesh.indices, 100);
  worker.cancel();
  return same.length + file.length + v.length + viaWorker.report.output.vertices;
}
export { main };
