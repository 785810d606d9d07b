// Byte helpers shared by the capped readers (share links, project files, downloads).

/** The `parts` (`size` bytes in all) as one array; a single part is returned as it is. */
export function concatBytes(parts: Uint8Array[], size: number): Uint8Array {
  if (parts.length === 1 && parts[0].length === size) return parts[0];
  const out = new Uint8Array(size);
  let o = 0;
  for (const p of parts) {
    out.set(p, o);
    o += p.length;
  }
  return out;
}

/** Push `data` to a streaming decoder `step` bytes at a time (the last push is final), stopping
 * early once `stop()` says so; `fed(n)` hears how many bytes were pushed so far. Small steps let
 * a size limit be checked between them, so a bomb is cut off instead of inflated whole. */
export function feedInSteps(
  data: Uint8Array,
  step: number,
  push: (chunk: Uint8Array, final: boolean) => void,
  stop: () => boolean,
  fed: (n: number) => void = () => {},
): void {
  for (let o = 0; o < data.length && !stop(); o += step) {
    const end = Math.min(o + step, data.length);
    fed(end);
    push(data.subarray(o, end), end === data.length);
  }
}
