// The page: a file read and coarsened in a worker (MeshcoarsenWorker), the
// input and the output drawn side by side (view.js, dragged to turn both,
// wheeled to zoom both), and the output downloaded as binary PLY. #status's data-state says where
// it is (idle, reading, loaded, running, done, cancelled, error), and the
// captions' data-vertices and data-faces the meshes' sizes.
import { MeshcoarsenWorker } from '../meshcoarsen.js';
import { bounds, draw } from './view.js';

const $ = (id) => document.getElementById(id);
const worker = new MeshcoarsenWorker();
const state = { input: null, output: null, name: '', view: null, started: 0 };

function status(text, name) {
  $('status').textContent = text;
  $('status').dataset.state = name;
}

function caption(id, label, mesh, extra = '') {
  const vertices = mesh.positions.length / 3, faces = mesh.indices.length / 3;
  $(id).textContent = `${label}: ${vertices.toLocaleString('en')} vertices, ${faces.toLocaleString('en')} triangles${extra}`;
  $(id).dataset.vertices = vertices;
  $(id).dataset.faces = faces;
}

// drawn at the next frame, once however often asked
let drawing = false;
function redraw() {
  if (drawing) return;
  drawing = true;
  requestAnimationFrame(() => {
    drawing = false;
    if (!state.view) return;
    draw($('input'), state.input, state.view, [150, 170, 200], false);
    draw($('output'), state.output, state.view, [230, 160, 90], $('edges').checked);
    $('output').dataset.drawn = state.output ? state.output.positions.length / 3 : 0;
  });
}

function busy(running) {
  $('run').disabled = running || !state.input;
  $('cancel').disabled = !running;
  $('file').disabled = running;
  $('download').disabled = running || !state.output;
}

$('file').addEventListener('change', async () => {
  const file = $('file').files[0];
  if (!file) return;
  status(`reading ${file.name}…`, 'reading');
  state.input = state.output = null;
  busy(true);
  $('cancel').disabled = true;
  try {
    const mesh = await worker.readMesh(new Uint8Array(await file.arrayBuffer()), file.name);
    state.input = mesh;
    state.name = file.name.replace(/(\.gz)?$/i, '').replace(/\.[^.]*$/, '');
    state.view = { ...bounds(mesh.positions), yaw: 0, pitch: 0, zoom: 1 };
    caption('input-stats', 'input', mesh);
    $('output-stats').textContent = 'output';
    delete $('output-stats').dataset.vertices;
    status(`${file.name} read: pick n and coarsen`, 'loaded');
  } catch (e) {
    status(e.message, 'error');
  }
  busy(false);
  redraw();
});

$('run').addEventListener('click', async () => {
  const n = $('n').value.trim();
  status(`coarsening to ${n} vertices…`, 'running');
  busy(true);
  state.started = performance.now();
  watchFrames();
  try {
    const out = await worker.coarsen(state.input.positions, state.input.indices, n, {
      onProgress: (done, stage) => {
        $('progress').value = done;
        const seconds = (performance.now() - state.started) / 1000;
        status(`${stage} ${Math.floor(done * 100)}%, ${seconds.toFixed(1)} s`, 'running');
      },
    });
    state.output = out;
    const seconds = (performance.now() - state.started) / 1000;
    caption('output-stats', 'output', out, ` (${seconds.toFixed(2)} s)`);
    status(`done: exactly ${out.positions.length / 3} vertices`, 'done');
  } catch (e) {
    status(e.message, e.code === 'MCO_ERROR_CANCELLED' ? 'cancelled' : 'error');
  }
  frames.watching = false;
  $('progress').value = state.output ? 1 : 0;
  busy(false);
  redraw();
});

$('cancel').addEventListener('click', () => worker.cancel());
$('edges').addEventListener('change', redraw);

$('download').addEventListener('click', async () => {
  const bytes = await worker.writeMesh(state.output.positions, state.output.indices, 'ply');
  const link = document.createElement('a');
  link.href = URL.createObjectURL(new Blob([bytes], { type: 'application/octet-stream' }));
  link.download = `${state.name}_${state.output.positions.length / 3}.ply`;
  document.body.append(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(link.href), 10000);
});

// the longest time between two frames while a run goes on: the page stays
// responsive while the worker works
const frames = { watching: false, longest: 0 };
window.meshcoarsenFrames = frames;
function watchFrames() {
  frames.watching = true;
  frames.longest = 0;
  let last = performance.now();
  const tick = (now) => {
    frames.longest = Math.max(frames.longest, now - last);
    last = now;
    if (frames.watching) requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
}

// dragging turns both views, the wheel zooms both
for (const canvas of [$('input'), $('output')]) {
  canvas.addEventListener('wheel', (e) => {
    if (!state.view) return;
    e.preventDefault();
    state.view.zoom = Math.max(0.2, Math.min(50, state.view.zoom * Math.exp(-e.deltaY * 0.002)));
    redraw();
  }, { passive: false });
  let from = null;
  canvas.addEventListener('pointerdown', (e) => {
    from = { x: e.clientX, y: e.clientY };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener('pointerup', () => (from = null));
  canvas.addEventListener('pointermove', (e) => {
    if (!from || !state.view) return;
    state.view.yaw += (e.clientX - from.x) * 0.01;
    state.view.pitch = Math.max(-1.57, Math.min(1.57, state.view.pitch + (e.clientY - from.y) * 0.01));
    from = { x: e.clientX, y: e.clientY };
    redraw();
  });
}
redraw();
