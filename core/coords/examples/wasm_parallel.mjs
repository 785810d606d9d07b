// The pool's ceiling on this machine without a browser: the wasm_bench kernel (see wasm_bench.rs)
// binding the beast in 1 Node thread (all rows) and in 2 threads at once (half each), wall and CPU
// time, 3 rounds. If 2 threads at once take as long as 1 thread alone, the two cores do not run
// this code in parallel (shared by other jobs, or sibling hyperthreads on the host).
//   node core/coords/examples/wasm_parallel.mjs WASM DATA_DIR [kind: 1 mvc, 2 green]
import { Worker, isMainThread, parentPort, workerData } from "node:worker_threads";
import { beastInWasm } from "./beast_wasm.mjs";
import { loadavg } from "node:os";

if (isMainThread) {
  const [wasm, data, kind = "1"] = process.argv.slice(2);
  const run = (parts) =>
    Promise.all(
      Array.from({ length: parts }, (_, part) => {
        const w = new Worker(new URL(import.meta.url), { workerData: { wasm, data, kind: +kind, part, parts } });
        return new Promise((res) => w.once("message", (m) => (w.terminate(), res(m))));
      }),
    );
  const f = (ts) => ts.map((t) => `${t.ms.toFixed(0)} ms (CPU ${t.cpu.toFixed(0)})`).join(" / ");
  for (let k = 0; k < 3; k++) {
    const one = await run(1);
    const two = await run(2);
    console.log(`load ${loadavg()[0].toFixed(2)}: ${kind === "1" ? "MVC" : "Green"} 1 thread ${f(one)}; 2 threads at once, half each ${f(two)}`);
  }
} else {
  const { wasm, data, kind, part, parts } = workerData;
  const { points } = await beastInWasm(wasm, data);
  const [a, b] = [Math.floor((part * points) / parts), Math.floor(((part + 1) * points) / parts)];
  const { bind: bindKind } = await beastInWasm(wasm, data, a, b);
  const bind = (n) => bindKind(kind, n);
  bind(Math.min(500, b - a)); // warm-up: the engine's optimising tier
  const t0 = performance.now(), c0 = process.cpuUsage();
  bind(b - a);
  const c = process.cpuUsage(c0);
  parentPort.postMessage({ ms: performance.now() - t0, cpu: (c.user + c.system) / 1000 });
}
