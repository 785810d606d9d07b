// The worker's result types come from Rust (core/wasm/src/results.rs → wasm-bindgen → web/pkg →
// web/src/protocol.ts). This fails when they drift apart: a struct or field in Rust that the
// generated declarations do not have (web/pkg built from older sources), or a result type the
// protocol declares by hand instead of taking it from the core.
import { describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';

const root = join(__dirname, '..', '..');
const read = (p: string) => readFileSync(join(root, p), 'utf8');

/** `pub struct` name → JS field names (a field's `js_name`, else its Rust name). */
function rustStructs(src: string): Map<string, string[]> {
  const out = new Map<string, string[]>();
  for (const m of src.matchAll(/pub struct (\w+) \{([\s\S]*?)\n\}/g)) {
    const fields: string[] = [];
    let jsName: string | null = null;
    for (const line of m[2].split('\n')) {
      const a = line.match(/js_name = (\w+)/);
      if (a) jsName = a[1];
      const f = line.match(/^\s*pub (\w+):/);
      if (f) {
        fields.push(jsName ?? f[1]);
        jsName = null;
      }
    }
    out.set(m[1], fields.sort());
  }
  return out;
}

/** `export class` name → its field names, from the generated declarations. */
function declaredClasses(dts: string): Map<string, string[]> {
  const out = new Map<string, string[]>();
  for (const m of dts.matchAll(/export class (\w+) \{([\s\S]*?)\n\}/g)) {
    const fields = [...m[2].matchAll(/^\s*(?:readonly )?(\w+)\??: /gm)].map((f) => f[1]);
    out.set(m[1], fields.sort());
  }
  return out;
}

describe('worker result types', () => {
  const rust = rustStructs(read('core/wasm/src/results.rs'));
  it('every Rust result struct is in the generated declarations with the same fields', () => {
    const dts = declaredClasses(read('web/pkg/cagelab_web.d.ts'));
    expect(rust.size).toBeGreaterThanOrEqual(10);
    for (const [name, fields] of rust) {
      expect(dts.get(name), `web/pkg has no class ${name}: rebuild the wasm (bash scripts/build-wasm.sh)`).toBeDefined();
      expect(dts.get(name), `fields of ${name}`).toEqual(fields);
    }
  });
  it('the protocol takes each of them from the core instead of declaring its own', () => {
    const protocol = read('web/src/protocol.ts');
    for (const name of rust.keys()) {
      if (name === 'FrameFile') continue; // zipped in the worker: the op returns the zip
      expect(protocol, `protocol.ts uses core.${name}`).toContain(`core.${name}`);
    }
    // The hand-written shapes these replaced (one had already lost a field: sectionIsBending).
    for (const field of ['bboxMin: number[]', 'closedError: string | null', 'triVertices: Float32Array', 'fieldMs: number']) {
      expect(protocol).not.toContain(field);
    }
  });
});
