// A result class of the core (core/wasm/src/results.rs) as plain data: what the worker posts and
// what the app keeps in its store (skeleton edits on the UI thread return the same classes).

import type { Plain } from './protocol';

/** A result class of the core as a plain object: every field
 * read once through its getter (a typed array is a reference, not a copy), nested results too,
 * `undefined` (Rust's None) as null; the wasm-side value is freed. The type is the class's. */
export function plain<T>(x: T): Plain<T> {
  const conv = (v: unknown): unknown => {
    if (v === undefined) return null;
    if (Array.isArray(v)) return v.map(conv);
    if (v === null || typeof v !== 'object' || ArrayBuffer.isView(v) || typeof (v as { free?: unknown }).free !== 'function') return v;
    const o: Record<string, unknown> = {};
    for (const [k, d] of Object.entries(Object.getOwnPropertyDescriptors(Object.getPrototypeOf(v)))) {
      if (d.get) o[k] = conv((v as Record<string, unknown>)[k]);
    }
    (v as { free(): void }).free();
    return o;
  };
  return conv(x) as Plain<T>;
}

