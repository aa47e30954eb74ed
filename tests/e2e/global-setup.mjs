// Builds the static site and serves it with `vite preview` on a free port for the browser tests.
import { execFileSync, spawn } from 'node:child_process';
import { createServer } from 'node:net';

function freePort() {
  return new Promise((resolve) => {
    const s = createServer();
    s.listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
}

async function waitFor(url, ms) {
  const end = Date.now() + ms;
  while (Date.now() < end) {
    try {
      const r = await fetch(url);
      if (r.ok) return;
    } catch {}
    await new Promise((r) => setTimeout(r, 200));
  }
  throw new Error(`preview server did not answer at ${url}`);
}

export default async function setup({ provide }) {
  // RIGLESS_E2E_URL tests a page that is already served (e.g. `npm start`) instead of building one.
  if (process.env.RIGLESS_E2E_URL) {
    await waitFor(process.env.RIGLESS_E2E_URL, 30_000);
    provide('baseUrl', process.env.RIGLESS_E2E_URL);
    return;
  }
  execFileSync('npx', ['vite', 'build', '--logLevel', 'warn'], { stdio: 'inherit' });
  const port = await freePort();
  const server = spawn('npx', ['vite', 'preview', '--port', String(port), '--strictPort'], {
    stdio: 'ignore',
    detached: true,
  });
  const url = `http://127.0.0.1:${port}/`;
  await waitFor(url, 30_000);
  provide('baseUrl', url);
  return () => {
    try {
      process.kill(-server.pid);
    } catch {}
  };
}
