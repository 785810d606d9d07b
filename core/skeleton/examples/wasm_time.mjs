// node wasm_time.mjs <wasm_time.wasm> <mesh.obj>… — times `skeleton(96)` per mesh in V8.
import { readFileSync } from "node:fs";
import { basename } from "node:path";
const [wasmPath, ...meshes] = process.argv.slice(2);
const { instance } = await WebAssembly.instantiate(readFileSync(wasmPath), {});
const x = instance.exports;
console.log("model          faces   wasm ms  nodes leaves");
for (const m of meshes) {
  const bytes = readFileSync(m);
  const p = x.alloc(bytes.length);
  new Uint8Array(x.memory.buffer, p, bytes.length).set(bytes);
  const faces = x.load(p, bytes.length);
  const t0 = performance.now();
  const nodes = x.skeleton(96);
  const ms = performance.now() - t0;
  console.log(`${basename(m, ".obj").padEnd(13)} ${String(faces).padStart(6)} ${ms.toFixed(1).padStart(9)} ${String(nodes).padStart(6)} ${String(x.leaves()).padStart(6)}`);
}
