// The busy overlay (its label, progress bar and Cancel): shown while a task the user waits for is
// running or queued in the geometry worker, or a bind runs. A background task (the Cage generation
// panel's section preview) has its own status line and no overlay; a task queued behind one keeps
// the overlay up from the moment it is asked for, so Cancel is there the whole time.

import { OP_LABELS } from '../protocol';

/** Background ops and how a waiting task names them. */
const BACKGROUND: Record<string, string> = { cageSections: 'the section preview' };

export const isBackground = (op?: string): boolean => op !== undefined && op in BACKGROUND;

/**
 * Whether the overlay shows. ops: the worker's running op then its queued ones, in order;
 * poolBusy: a bind is running.
 */
export function busyShown(ops: readonly string[], poolBusy: boolean): boolean {
  return poolBusy || ops.some((op) => !isBackground(op));
}

/**
 * The overlay's label when `op` starts, or is queued behind `running` (a background op): null
 * for a background op, which leaves the overlay alone.
 */
export function busyLabel(op: string | undefined, running?: string): string | null {
  if (isBackground(op)) return null;
  const label = OP_LABELS[(op ?? '') as keyof typeof OP_LABELS] ?? 'Working…';
  return running && isBackground(running) ? `${label.replace(/…$/, '')}: waiting for ${BACKGROUND[running]}…` : label;
}
