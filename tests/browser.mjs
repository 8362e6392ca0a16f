// Headless Chromium for the web page's test and the browser benchmark: a
// static server of a folder (with extra routes), and Chromium driven
// through the DevTools protocol over a pipe (--remote-debugging-pipe: JSON
// messages ended by NUL, ours on its fd 3, its own on fd 4), so no package
// is needed.
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import http from 'node:http';
import path from 'node:path';

const types = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm', '.css': 'text/css' };

/** Serves `root` on 127.0.0.1 (a free port); `routes` maps a path to a
    function giving its bytes (HTML for a path ending in .html). Resolves to
    { url, close }. */
export async function serve(root, routes = {}) {
  root = path.resolve(root);
  const server = http.createServer((request, response) => {
    const where = decodeURIComponent(new URL(request.url, 'http://x').pathname);
    if (routes[where]) {
      response.writeHead(200, { 'content-type': where.endsWith('.html') ? 'text/html' : 'application/octet-stream' });
      response.end(routes[where]());
      return;
    }
    const file = path.join(root, where);
    if (!file.startsWith(root) || !fs.existsSync(file) || fs.statSync(file).isDirectory()) {
      response.writeHead(404);
      response.end();
      return;
    }
    // as a static server does: its type, and cacheable (a browser keeps
    // compiled WebAssembly with the cached response)
    response.writeHead(200, {
      'content-type': types[path.extname(file)] || 'application/octet-stream',
      'last-modified': fs.statSync(file).mtime.toUTCString(),
      'cache-control': 'max-age=3600',
    });
    fs.createReadStream(file).pipe(response);
  });
  await new Promise((resolve) => server.listen(0, '127.0.0.1', resolve));
  return { url: `http://127.0.0.1:${server.address().port}`, close: () => server.close() };
}

/** Debian's Chromium, or null. */
export function chromiumPath() {
  return ['chromium', 'chromium-browser'].map((c) => `/usr/bin/${c}`).find((c) => fs.existsSync(c)) || null;
}

/** Starts headless Chromium with a new profile in `folder` (or the
    profile folder `profile`, to start again where a browser left) and opens a tab.
    Resolves to { send(method, params), evaluate(expression), events,
    stderr(), close() }: `send` to the tab's session unless `browser` is
    true, `evaluate` awaiting promises and giving the value. */
export async function launch(folder, profile = null) {
  const chromium = chromiumPath();
  if (!chromium) throw new Error('chromium is not installed (scripts/setup.sh --test installs it)');
  profile = profile || fs.mkdtempSync(path.join(folder, 'profile-'));
  const browser = spawn(chromium, ['--headless=new', '--no-sandbox', '--disable-gpu', '--remote-debugging-pipe',
    `--user-data-dir=${profile}`, '--window-size=1200,800', 'about:blank'],
    { stdio: ['ignore', 'ignore', 'pipe', 'pipe', 'pipe'] });
  let stderr = '';
  browser.stderr.on('data', (d) => (stderr += d));
  const pending = new Map(), events = [];
  let gone = null; // why Chromium is no longer there
  const exited = new Promise((resolve) => browser.on('exit', resolve));
  const lost = (why) => {
    gone = gone || why;
    for (const { reject } of pending.values()) reject(new Error(`${gone}\n${stderr.slice(-2000)}`));
    pending.clear();
  };
  exited.then((code) => lost(`chromium exited (${code})`));
  browser.stdio[3].on('error', (e) => lost(`cannot write to chromium: ${e.message}`));
  browser.on('error', (e) => lost(`cannot start chromium: ${e.message}`));
  let nextId = 1, received = Buffer.alloc(0), session;
  browser.stdio[4].on('data', (chunk) => {
    received = Buffer.concat([received, chunk]);
    let end;
    while ((end = received.indexOf(0)) >= 0) {
      const message = JSON.parse(received.subarray(0, end).toString());
      received = received.subarray(end + 1);
      if (message.id && pending.has(message.id)) {
        const { resolve, reject } = pending.get(message.id);
        pending.delete(message.id);
        message.error ? reject(new Error(JSON.stringify(message.error))) : resolve(message.result);
      } else events.push(message);
    }
  });
  // each request answered within two minutes, or rejected
  const send = (method, params = {}, toBrowser = false) => {
    if (gone) return Promise.reject(new Error(gone));
    const id = nextId++;
    return new Promise((resolve, reject) => {
      const timer = setTimeout(() => {
        pending.delete(id);
        reject(new Error(`no answer to ${method} within 120 s`));
      }, 120000);
      const done = (f) => (value) => {
        clearTimeout(timer);
        f(value);
      };
      pending.set(id, { resolve: done(resolve), reject: done(reject) });
      browser.stdio[3].write(JSON.stringify({ id, method, params, sessionId: toBrowser ? undefined : session }) + '\0');
    });
  };
  const evaluate = async (expression) => {
    const r = await send('Runtime.evaluate', { expression, awaitPromise: true, returnByValue: true });
    if (r.exceptionDetails) throw new Error(JSON.stringify(r.exceptionDetails));
    return r.result.value;
  };
  const { targetId } = await send('Target.createTarget', { url: 'about:blank' }, true);
  ({ sessionId: session } = await send('Target.attachToTarget', { targetId, flatten: true }, true));
  await send('Page.enable');
  await send('Runtime.enable');
  return {
    profile,
    send,
    evaluate,
    events,
    stderr: () => stderr,
    close: async () => {
      gone = gone || 'closed';
      browser.kill();
      await exited;
    },
  };
}

/** Opens `url` in the tab and waits (30 s at most) until `ready`, an
    expression, is true there; resolves to whether it became so. */
export async function open(tab, url, ready = 'true') {
  await tab.send('Page.navigate', { url });
  const check = `location.href === ${JSON.stringify(url)} && document.readyState === 'complete' && !!(${ready})`;
  const by = Date.now() + 30000;
  while (Date.now() < by) {
    if (await tab.evaluate(check).catch(() => false)) return true;
    await new Promise((r) => setTimeout(r, 100));
  }
  return false;
}
