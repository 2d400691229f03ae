// The page's static files (www/) on a free local port, for the scripts
// that drive the page in headless Chromium (bench-page.mjs,
// screenshot-design.mjs). Usage:
//   const { url, close } = await serveWww();
import http from 'node:http';
import { readFile } from 'node:fs/promises';
import { extname, join, dirname } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..', 'www');
const types = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.wasm': 'application/wasm', '.png': 'image/png' };

/** Serve www/ on 127.0.0.1 at a free port: its base URL (ending in `/`) and a `close()`. */
export async function serveWww() {
  const server = http.createServer(async (req, res) => {
    const url = new URL(req.url, 'http://x').pathname;
    const path = url === '/' ? 'index.html' : url.slice(1);
    try {
      const body = await readFile(join(root, path));
      res.writeHead(200, { 'content-type': types[extname(path)] ?? 'application/octet-stream' });
      res.end(body);
    } catch {
      res.writeHead(404).end();
    }
  });
  await new Promise((r) => server.listen(0, '127.0.0.1', r));
  return { url: `http://127.0.0.1:${server.address().port}/`, close: () => server.close() };
}
