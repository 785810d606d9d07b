// Small pure helpers for the UI (unit-tested in web/tests).

/** Largest mesh file accepted; matches cagelab_mesh::io::MAX_FILE_BYTES. */
export const MAX_FILE_BYTES = 256 * 1024 * 1024;

/** A user-facing message when a file of `bytes` is too large or empty, else null. */
export function fileSizeProblem(bytes: number): string | null {
  if (bytes === 0) return 'The mesh is empty: the file has no content.';
  if (bytes > MAX_FILE_BYTES) {
    return `The file is too large (${Math.round(bytes / 1e6)} MB; the limit is ${Math.round(MAX_FILE_BYTES / 1e6)} MB).`;
  }
  return null;
}

/** 12345 -> "12,345". */
export function formatCount(n: number): string {
  return Math.round(n).toLocaleString('en-US');
}

/** Three numbers with a precision suited to their magnitude. */
export function formatVec(v: ArrayLike<number>): string {
  return Array.from(v).map((x) => formatNumber(x)).join(' × ');
}

export function formatNumber(x: number): string {
  if (!Number.isFinite(x)) return String(x);
  const a = Math.abs(x);
  if (a !== 0 && (a < 1e-3 || a >= 1e5)) return x.toExponential(3);
  return Number(x.toPrecision(4)).toString();
}

export function formatMs(ms: number): string {
  return ms < 10 ? `${ms.toFixed(1)} ms` : `${Math.round(ms)} ms`;
}

export function yesNo(b: boolean): string {
  return b ? 'yes' : 'no';
}

/** Turn anything thrown into a one-line message for the user. */
export function errorMessage(e: unknown): string {
  if (e instanceof Error) return e.message || e.name;
  if (typeof e === 'string') return e;
  try {
    return JSON.stringify(e);
  } catch {
    return String(e);
  }
}

/** What a traced integral line did, in words (`status` as the worker names it: Reached, Stuck,
 * LeftVolume; `path` #P×3). */
export function traceSummary(status: string, path: ArrayLike<number>): string {
  const n = Math.floor(path.length / 3);
  let length = 0;
  for (let i = 3; i + 2 < path.length; i += 3) {
    length += Math.hypot(path[i] - path[i - 3], path[i + 1] - path[i - 2], path[i + 2] - path[i - 1]);
  }
  const pts = `${formatCount(n)} point${n === 1 ? '' : 's'}`;
  switch (status) {
    case 'Reached':
      return `Reached the skin: a line of ${pts}, ${formatNumber(length)} long.`;
    case 'Stuck':
      return `Stopped after ${pts}: the field has no slope there (a saddle, e.g. near a branching node).`;
    case 'LeftVolume':
      return n <= 1
        ? 'That point is outside the character: click the coloured slice inside it to trace a line to the skin.'
        : `The line left the character without crossing the skin (through a hole?) after ${pts}.`;
    default:
      return `${status}: ${pts}.`;
  }
}
