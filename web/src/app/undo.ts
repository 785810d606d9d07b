// The app's one undo history (store.history): pose edits of either view, cage replacements
// (Generate, Auto cage) and skeleton edits are undone and redone in the reverse order they
// happened, whichever tool is on. A step holds the state before it; undo keeps the state now for
// redo (stepNow).

import { app } from './context';
import { restoreCage } from './load';
import { applyPoseStep } from './pose';
import { applySkeletonStep } from './skeleton';
import { stepNow, type Step } from './store';

const s = () => app.store.state;

function apply(step: Step, verb: 'Undo' | 'Redo'): void {
  if (step.key === 'cage') restoreCage(step.cage, verb);
  else if (step.key === 'skeleton') applySkeletonStep(step);
  else applyPoseStep(step);
}

/** Undo the last step; the step put back, null when there is none. */
export function undo(): Step | null {
  const step = s().history.undo((prev) => stepNow(s(), prev));
  if (step) apply(step, 'Undo');
  return step;
}

export function redo(): Step | null {
  const step = s().history.redo((next) => stepNow(s(), next));
  if (step) apply(step, 'Redo');
  return step;
}

/** Test hooks (named for what the specs undo). */
export const undoHooks = { undoPose: () => !!undo(), redoPose: () => !!redo() };
