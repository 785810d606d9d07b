// node cage_wasm_time.mjs <cage_wasm_time.wasm> <mesh.obj>… — times `base(4)` and `base(6)` per mesh in V8
// (skeleton, bending suggestion and field precomputed by `setup()`); best of 5 runs.
import { readFileSync } from "node:fs";
import { basename } from "node:path";
const [wasmPath, ...meshes] = process.argv.slice(2);
const { instance } = await WebAssembly.instantiate(readFileSync(wasmPath), {});
const x = instance.exports;
// FIELD=1: also the field (best of 3) and *Auto cage* end to end (best of 2; C_v < 0 = INVALID),
// each as wall/CPU ms.
const more = process.env.FIELD === "1";
console.log("model          faces    BN  C_v4  C_f4  base4 ms  base6 ms" + (more ? "  field ms  unknowns  auto ms  auto C_v" : ""));
for (const m of meshes) {
  const bytes = readFileSync(m);
  const p = x.alloc(bytes.length);
  new Uint8Array(x.memory.buffer, p, bytes.length).set(bytes);
  const faces = x.load(p, bytes.length);
  const bn = x.setup();
  const best = (sides) => {
    let t = Infinity, v = 0;
    for (let k = 0; k < 5; k++) {
      const t0 = performance.now();
      v = x.base(sides);
      t = Math.min(t, performance.now() - t0);
    }
    return [t, v];
  };
  const [t6] = best(6);
  const [t4, v4] = best(4);
  const f4 = x.faces();
  let extra = "";
  if (more) {
    // wall and process CPU (user + system: a fairer figure on a loaded machine), best of `runs`
    const time = (fn, runs) => {
      let t = Infinity, c = Infinity, v = 0;
      for (let k = 0; k < runs; k++) {
        const c0 = process.cpuUsage(), t0 = performance.now();
        v = fn();
        t = Math.min(t, performance.now() - t0);
        const d = process.cpuUsage(c0);
        c = Math.min(c, (d.user + d.system) / 1000);
      }
      return [`${t.toFixed(0)}/${c.toFixed(0)}`, v];
    };
    const [tf, u] = time(x.field, 3);
    const [ta, cv] = time(x.auto, 2);
    extra = ` ${tf.padStart(9)} ${String(u).padStart(9)} ${ta.padStart(8)} ${String(cv).padStart(9)}`;
  }
  console.log(`${basename(m, ".obj").padEnd(13)} ${String(faces).padStart(6)} ${String(bn).padStart(5)} ${String(v4).padStart(5)} ${String(f4).padStart(5)} ${t4.toFixed(1).padStart(9)} ${t6.toFixed(1).padStart(9)}${extra}`);
}
