// What a newcomer should do next (issue 17: drop → pick or generate a cage → bind → pose → key).
// Pure: the panel feeds it the facts and shows the line; unit-tested.

export type Progress = {
  model: boolean;
  cage: boolean;
  /** The active coordinates have weights for the current rest cage. */
  bound: boolean;
  /** The cage is posed away from its rest shape. */
  posed: boolean;
  keys: number;
};

/** The next step in words, or null once the user has an animation (two keys or more). */
export function nextStep(p: Progress): string | null {
  if (!p.model) return 'Next: drop a mesh on the view (or Open…), or pick a sample.';
  if (!p.cage) return 'Next: load a cage (Cage panel), or make one: Cage generation → Generate or Auto cage.';
  if (!p.bound) return 'Next: bind the cage — pick coordinates in the Cage panel (Mean Value is quick).';
  if (!p.posed && p.keys === 0) return 'Next: pose — press D (Deform), select handles (S) and drag them.';
  if (p.keys === 0) return 'Next: press I to key this pose (Animator panel).';
  if (p.keys === 1) return 'Next: pose again and press I at another time (Key at), then Space to play.';
  return null;
}
