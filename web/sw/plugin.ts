// Vite plugin (build only): writes sw.js into the output folder, listing every built file (app shell,
// worker, wasm module, samples) and a version hashed from their contents (web/sw/sw.js uses both).
import { createHash } from 'node:crypto';
import { readdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { join, relative, resolve, sep } from 'node:path';
import type { Plugin } from 'vite';

export type BuiltFile = { path: string; bytes: Uint8Array };

/** Files the service worker does not cache: itself, source maps, dot files. */
const skip = (path: string) => path === 'sw.js' || path.endsWith('.map') || path.split('/').some((p) => p.startsWith('.'));

/** The service worker source for the built files `files` (paths relative to the site root, '/'
 * separated): `VERSION` (16 hex digits of a SHA-256 over every path and content, in path order) and
 * `FILES` (the cached paths, sorted) followed by the worker's code `template`. */
export function serviceWorkerSource(files: BuiltFile[], template: string): { source: string; version: string; files: string[] } {
  const kept = files.filter((f) => !skip(f.path)).sort((a, b) => (a.path < b.path ? -1 : a.path > b.path ? 1 : 0));
  const h = createHash('sha256');
  for (const f of kept) {
    h.update(f.path);
    h.update('\0');
    h.update(String(f.bytes.length));
    h.update('\0');
    h.update(f.bytes);
  }
  const version = h.digest('hex').slice(0, 16);
  const paths = kept.map((f) => f.path);
  const source = `const VERSION = ${JSON.stringify(version)};\nconst FILES = ${JSON.stringify(paths)};\n${template}`;
  return { source, version, files: paths };
}

function walk(dir: string, root = dir): BuiltFile[] {
  return readdirSync(dir).flatMap((name) => {
    const full = join(dir, name);
    if (statSync(full).isDirectory()) return walk(full, root);
    return [{ path: relative(root, full).split(sep).join('/'), bytes: readFileSync(full) }];
  });
}

export function serviceWorker(): Plugin {
  let outDir = '';
  let templatePath = '';
  return {
    name: 'cagelab-service-worker',
    apply: 'build',
    configResolved(config) {
      outDir = resolve(config.root, config.build.outDir);
      templatePath = resolve(config.root, 'sw/sw.js');
    },
    // After every file (public/ included) is written.
    closeBundle() {
      const template = readFileSync(templatePath, 'utf8');
      const { source } = serviceWorkerSource(walk(outDir), template);
      writeFileSync(join(outDir, 'sw.js'), source);
    },
  };
}
