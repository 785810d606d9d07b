// node wasm_time.mjs <wasm_time.wasm> <mesh.obj>… — times `skeleton(96)` per mesh in V8 (best of
// RUNS, default 3), `skeleton_voxel_only(96)` (the pipeline before issue 12) and
// `skeleton_no_refine(96)` (before the finer grids on thin parts) for comparison.
import { readFileSync } from "node:fs";
import { basename } from "node:path";
const [wasmPath, ...meshes] = process.argv.slice(2);
const { instance } = await WebAssembly.instantiate(readFileSync(wasmPath), {});
const x = instance.exports;
const runs = Number(process.env.RUNS ?? 3);
const best = (f) => {
  let ms = Infinity;
  let nodes = 0;
  for (let k = 0; k < runs; k++) {
    const t0 = performance.now();
    nodes = f(96);
    ms = Math.min(ms, performance.now() - t0);
  }
  return [ms, nodes, x.leaves()];
};
console.log("model          faces  voxel-only ms leaves  no-refine ms leaves   wasm ms  nodes leaves");
for (const m of meshes) {
  const bytes = readFileSync(m);
  const p = x.alloc(bytes.length);
  new Uint8Array(x.memory.buffer, p, bytes.length).set(bytes);
  const faces = x.load(p, bytes.length);
  const [ms0, , l0] = best(x.skeleton_voxel_only);
  const [ms1, , l1] = best(x.skeleton_no_refine);
  const [ms, nodes, l] = best(x.skeleton);
  console.log(`${basename(m, ".obj").padEnd(13)} ${String(faces).padStart(6)} ${ms0.toFixed(1).padStart(13)} ${String(l0).padStart(6)} ${ms1.toFixed(1).padStart(12)} ${String(l1).padStart(6)} ${ms.toFixed(1).padStart(9)} ${String(nodes).padStart(6)} ${String(l).padStart(6)}`);
}
