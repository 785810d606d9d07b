// Shared by the Node bind harnesses (wasm_bench.mjs, wasm_parallel.mjs): the beast and its cage
// from the data folder, and a wasm_bench.wasm instance with those arrays copied into its memory.
import { readFileSync } from "node:fs";

/** Vertices (flat xyz) and fan-triangulated faces (flat, 0-based) of an OBJ file. */
export const readObj = (p) => {
  const v = [], f = [];
  for (const l of readFileSync(p, "utf8").split("\n")) {
    const t = l.trim().split(/\s+/);
    if (t[0] === "v") v.push(+t[1], +t[2], +t[3]);
    else if (t[0] === "f") for (let k = 2; k + 1 < t.length; k++) f.push(+t[1].split("/")[0] - 1, +t[k].split("/")[0] - 1, +t[k + 1].split("/")[0] - 1);
  }
  return { v, f };
};

/** The wasm exports and the beast's rows a..b (default all) and cage in its memory; `bind(kind, n)`
 *  binds the first n of those rows (kind 0 mvc_reference, 1 mvc, 2 green, 3 qmvc in beast_cage_poly) and returns the checksum. */
export async function beastInWasm(wasmPath, data, a = 0, b = Infinity) {
  const mesh = readObj(`${data}/meshes/beast.obj`);
  const cage = readObj(`${data}/cages/beast_cage.obj`);
  const { instance } = await WebAssembly.instantiate(readFileSync(wasmPath), {});
  const e = instance.exports;
  const put = (arr, Ctor) => {
    const ptr = e.alloc(arr.length * Ctor.BYTES_PER_ELEMENT);
    new Ctor(e.memory.buffer, ptr, arr.length).set(arr);
    return ptr;
  };
  const rows = mesh.v.slice(3 * a, 3 * Math.min(b, mesh.v.length / 3));
  const np = rows.length / 3, nv = cage.v.length / 3, nt = cage.f.length / 3;
  const pp = put(rows, Float64Array), cp = put(cage.v, Float64Array), tp = put(cage.f, Uint32Array);
  // The quad cage for QMVC (polygons as they are in the file).
  const poly = readFileSync(`${data}/cages/beast_cage_poly.obj`, "utf8").split("\n").map((l) => l.trim().split(/\s+/));
  const qv = poly.filter((t) => t[0] === "v").flatMap((t) => [+t[1], +t[2], +t[3]]);
  const faces = poly.filter((t) => t[0] === "f").map((t) => t.slice(1).map((x) => +x.split("/")[0] - 1));
  const qp = put(qv, Float64Array), qi = put(faces.flat(), Uint32Array), qs = put(faces.map((f) => f.length), Uint32Array);
  const bindQmvc = (n) => e.bind_qmvc(pp, n, qp, qv.length / 3, qi, qs, faces.length);
  return { e, np, nv, nt, points: mesh.v.length / 3, bind: (kind, n) => (kind === 3 ? bindQmvc(n) : e.bind(kind, pp, n, cp, nv, tp, nt)) };
}
