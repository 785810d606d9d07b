// Node harness for wasm_bench.wasm: node wasm_bench.mjs WASM DATA_DIR [green_points]
import { beastInWasm } from "./beast_wasm.mjs";
const [wasmPath, data, greenN] = process.argv.slice(2);
const { e, np, nv, nt, bind } = await beastInWasm(wasmPath, data);
// Best wall time and best CPU time (process.cpuUsage: less sensitive to a shared machine).
const time = (kind, n, runs) => {
  let best = Infinity, cpu = Infinity, sum = 0;
  for (let r = 0; r < runs; r++) {
    const t0 = performance.now(), c0 = process.cpuUsage();
    sum = bind(kind, n);
    const c = process.cpuUsage(c0);
    best = Math.min(best, performance.now() - t0);
    cpu = Math.min(cpu, (c.user + c.system) / 1000);
  }
  return [best, sum, cpu];
};
console.log(`beast ${np} points, cage ${nv} vertices / ${nt} triangles (wasm, node ${process.version})`);
const runs = +(process.env.RUNS ?? 3);
if (!process.env.NO_REFERENCE) {
  const [tr, sr] = time(0, np, 2);
  console.log(`bind MVC reference: ${tr.toFixed(0)} ms (checksum ${sr.toFixed(6)})`);
}
const [to, so, co] = time(1, np, runs);
console.log(`bind MVC optimised: ${to.toFixed(0)} ms wall, ${co.toFixed(0)} ms CPU (checksum ${so.toFixed(6)})`);
const gn = Math.min(np, +(greenN ?? np));
const [tg, , cg] = time(2, gn, runs);
console.log(`bind Green (${gn} points): ${tg.toFixed(0)} ms wall, ${cg.toFixed(0)} ms CPU${gn < np ? ` (≈ ${(tg * np / gn).toFixed(0)} ms for all)` : ""}`);
if (process.env.COLUMNS) {
  for (const [k, what] of [[4, "MVC"], [5, "Green"]]) {
    const [t, , c] = time(k, np, runs);
    console.log(`bind ${what} as the app's workers do (f32 columns): ${t.toFixed(0)} ms wall, ${c.toFixed(0)} ms CPU`);
  }
}
if (process.env.QMVC) {
  const [tq, sq, cq] = time(3, np, runs);
  console.log(`bind QMVC (beast_cage_poly): ${tq.toFixed(0)} ms wall, ${cq.toFixed(0)} ms CPU (checksum ${sq.toFixed(6)})`);
}
e.deform_frames(100000, 200, 0, 0); // setup
for (const [mode, what] of [[0, "full product"], [1, "delta, 10 handles moved"]]) {
  const frames = 20, t0 = performance.now();
  e.deform_frames(100000, 200, frames, mode);
  console.log(`deform 100k × 200 f32, ${what}: ${((performance.now() - t0) / frames).toFixed(2)} ms/frame`);
}
