// Import circles between files (issue 13's measure): TypeScript relative imports under web/src, and
// Rust module references between the files of each crate under core/ (`use crate::a::…`,
// `crate::a::` paths, `super::b`, `self::b` — a `mod` declaration alone is not a reference; with
// --strict also a declared child named bare as `child::x`).
// Prints every strongly connected group of more than one file; exit code 1 when there is one.
// Usage: node scripts/import-cycles.mjs [--strict]
import { readdirSync, readFileSync, statSync, existsSync } from 'node:fs';
import { dirname, join, relative, resolve } from 'node:path';

const strict = process.argv.includes('--strict');
const root = resolve(dirname(new URL(import.meta.url).pathname), '..');

function files(dir, ext) {
  const out = [];
  for (const e of readdirSync(dir)) {
    const p = join(dir, e);
    if (statSync(p).isDirectory()) out.push(...files(p, ext));
    else if (p.endsWith(ext)) out.push(p);
  }
  return out;
}

/** Strongly connected components with more than one node (Tarjan). */
function circles(graph) {
  let index = 0;
  const idx = new Map(), low = new Map(), on = new Set(), stack = [], out = [];
  const visit = (v) => {
    idx.set(v, index);
    low.set(v, index++);
    stack.push(v);
    on.add(v);
    for (const w of graph.get(v) ?? []) {
      if (!idx.has(w)) {
        visit(w);
        low.set(v, Math.min(low.get(v), low.get(w)));
      } else if (on.has(w)) low.set(v, Math.min(low.get(v), idx.get(w)));
    }
    if (low.get(v) === idx.get(v)) {
      const c = [];
      let w;
      do {
        w = stack.pop();
        on.delete(w);
        c.push(w);
      } while (w !== v);
      if (c.length > 1) out.push(c);
    }
  };
  for (const v of graph.keys()) if (!idx.has(v)) visit(v);
  return out;
}

function tsGraph() {
  const src = join(root, 'web', 'src');
  const g = new Map();
  for (const f of files(src, '.ts')) {
    const deps = new Set();
    const text = readFileSync(f, 'utf8');
    // `import type` is erased at build time but is still a dependency a reader follows: counted.
    for (const m of text.matchAll(/(?:import|export)[^'";]*?from\s+['"](\.[^'"]+)['"]|import\(\s*['"](\.[^'"]+)['"]\s*\)/g)) {
      const spec = m[1] ?? m[2];
      const base = resolve(dirname(f), spec);
      const hit = [base, `${base}.ts`, join(base, 'index.ts')].find((p) => existsSync(p) && statSync(p).isFile() && p.endsWith('.ts'));
      if (hit && hit.startsWith(src)) deps.add(relative(root, hit));
    }
    g.set(relative(root, f), deps);
  }
  return g;
}

/** The file of module path `segs` (from the crate's src), or null. */
function modFile(srcDir, segs) {
  for (let k = segs.length; k > 0; k--) {
    const p = join(srcDir, ...segs.slice(0, k));
    for (const c of [`${p}.rs`, join(p, 'mod.rs')]) if (existsSync(c)) return c;
  }
  return null;
}

function rustGraphs() {
  const out = [];
  for (const crate of readdirSync(join(root, 'core'))) {
    const srcDir = join(root, 'core', crate, 'src');
    if (!existsSync(srcDir)) continue;
    const g = new Map();
    for (const f of files(srcDir, '.rs')) {
      const rel = relative(srcDir, f).replace(/\.rs$/, '').split('/');
      // The module path of this file (lib.rs / main.rs: the root; x/mod.rs: x).
      const here = rel.at(-1) === 'mod' ? rel.slice(0, -1) : rel[0] === 'lib' || rel[0] === 'main' ? [] : rel;
      const text = readFileSync(f, 'utf8').replace(/\/\/.*$/gm, '');
      const deps = new Set();
      const add = (segs) => {
        const t = modFile(srcDir, segs);
        if (t && t !== f) deps.add(relative(root, t));
      };
      // crate::a::b… (also inside `use crate::{a, b::c}` groups: the first segment of each)
      for (const m of text.matchAll(/crate::\{([^}]*)\}/g)) for (const part of m[1].split(',')) add(part.trim().split('::').filter(Boolean));
      for (const m of text.matchAll(/crate::((?:[a-z_][a-z0-9_]*)(?:::[a-z_][a-z0-9_]*)*)/g)) add(m[1].split('::'));
      // super::x / self::x relative to this module (a file module's parent is its directory's module)
      for (const m of text.matchAll(/\b(super|self)::((?:super::)*)((?:[A-Za-z_][A-Za-z0-9_]*)(?:::[a-z_][a-z0-9_]*)*)/g)) {
        const ups = (m[1] === 'super' ? 1 : 0) + m[2].split('super::').length - 1;
        const base = here.slice(0, Math.max(0, here.length - ups));
        add([...base, ...m[3].split('::')]);
      }
      // --strict: a child module named bare (`mod x;` here, then `x::Item`) is a reference too, so
      // a parent and a child that name each other's items count as a circle.
      if (strict) for (const m of text.matchAll(/^\s*(?:pub(?:\([^)]*\))?\s+)?mod\s+([a-z_][a-z0-9_]*)\s*;/gm)) {
        if (new RegExp(`(?<![:\\w])${m[1]}::`).test(text)) add([...here, m[1]]);
      }
      g.set(relative(root, f), deps);
    }
    out.push([crate, g]);
  }
  return out;
}

let found = 0;
const report = (name, g) => {
  const c = circles(g);
  found += c.length;
  console.log(`${name}: ${c.length} import circle${c.length === 1 ? '' : 's'}`);
  for (const x of c) console.log(`  ${x.sort().join(' <-> ')}`);
};
report('web/src', tsGraph());
for (const [crate, g] of rustGraphs()) report(`core/${crate}`, g);
process.exit(found ? 1 : 0);
