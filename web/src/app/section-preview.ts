// Section preview of the Cage generation panel (issue 11): the section polygons the current
// settings would give (thesis §4.1.3), drawn through the character before the user commits with
// Generate, and redrawn live while a bending node is dragged in the Skeleton tool.
//
// The sections are cut in the worker (op cageSections, the field cached there, so a change of
// Sides, seeds or a bending node costs tens of ms); the UI thread only gathers the inputs and
// draws lines. Requests are debounced and coalesced: at most one runs, and when it returns only
// the newest settings are sent (the stale ones never leave the page); a result older than the
// newest request is dropped. Stale work is not cancelled by terminating the worker: that would
// lose the cached field, and the next preview would wait seconds for it again.

import type { CageGenArgs, ResultOf } from '../protocol';
import { CancelledError } from '../protocol';
import { errorMessage, formatMs } from '../format';

export type PreviewHost = {
  /** The inputs for the current settings and skeleton (mid-drag included), or null: nothing to show. */
  args(): CageGenArgs | null;
  run(args: CageGenArgs): Promise<ResultOf<'cageSections'>>;
  draw(r: ResultOf<'cageSections'> | null): void;
  status(text: string, bad?: boolean): void;
};

export class SectionPreview {
  private timer: ReturnType<typeof setTimeout> | null = null;
  /** Bumped by every request; a result is drawn only when no newer request was made. */
  private gen = 0;
  private running = false;
  private again = false;
  /** Requests sent to the worker and results drawn (for tests). */
  sent = 0;
  drawn = 0;
  /** Longest time (ms) one request spent on the UI thread: gathering its inputs, drawing its answer. */
  uiMs = 0;
  /** The drawn sections (#S·n×3), null when none. */
  last: Float64Array | null = null;

  constructor(
    private host: PreviewHost,
    private delayMs = 120,
  ) {}

  /** Ask for a preview of the current settings after the debounce delay. */
  schedule(delayMs = this.delayMs): void {
    this.gen++;
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = setTimeout(() => {
      this.timer = null;
      void this.fire();
    }, delayMs);
  }

  /** Hide the preview and forget pending requests. */
  clear(): void {
    this.gen++;
    if (this.timer !== null) clearTimeout(this.timer);
    this.timer = null;
    this.again = false;
    this.last = null;
    this.host.draw(null);
    this.host.status('—');
  }

  private async fire(): Promise<void> {
    if (this.running) {
      this.again = true;
      return;
    }
    const t0 = performance.now();
    const args = this.host.args();
    const gather = performance.now() - t0;
    if (!args) {
      this.host.draw(null);
      return;
    }
    const gen = this.gen;
    this.running = true;
    this.sent++;
    this.host.status('cutting sections…');
    try {
      const r = await this.host.run(args);
      if (gen === this.gen) {
        const t1 = performance.now();
        this.host.draw(r);
        this.uiMs = Math.max(this.uiMs, gather + performance.now() - t1);
        this.drawn++;
        this.last = r.sections;
        const n = r.sectionIsBending.length;
        const field = r.fieldMs > 0 ? `, field ${formatMs(r.fieldMs)}` : '';
        this.host.status(`${n} sections (${r.sides}-gons) in ${formatMs(r.ms)}${field}${r.warnings.length ? ` · ${r.warnings.length} warnings` : ''}`);
      }
    } catch (e) {
      if (gen === this.gen && !(e instanceof CancelledError)) {
        this.last = null;
        this.host.draw(null);
        this.host.status(errorMessage(e), true);
      }
    } finally {
      this.running = false;
      if (this.again) {
        this.again = false;
        void this.fire();
      }
    }
  }
}
