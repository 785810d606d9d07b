// The few DOM helpers every module shares: element lookup, the message box, the status hint, the
// busy bar and downloads. They touch only the page frame (message, status bar, busy box), never a panel.

export const $ = <T extends HTMLElement = HTMLElement>(id: string) => document.getElementById(id) as T;

export type MessageKind = 'error' | 'warning' | 'info';

/** Show a message; `action` adds a button (e.g. a way back) that closes the message and runs it. */
export function showMessage(text: string, kind: MessageKind = 'error', action?: { label: string; run: () => void }): void {
  const box = $('message');
  box.dataset.kind = kind;
  $('message-text').textContent = text;
  const b = $<HTMLButtonElement>('message-action');
  b.hidden = !action;
  b.textContent = action?.label ?? '';
  b.onclick = action
    ? () => {
        hideMessage();
        action.run();
      }
    : null;
  box.hidden = false;
}

/** The message shown now, or null. */
export function currentMessage(): { text: string; kind: MessageKind } | null {
  const box = $('message');
  return box.hidden ? null : { text: $('message-text').textContent ?? '', kind: (box.dataset.kind as MessageKind) ?? 'error' };
}

export function hideMessage(): void {
  $('message').hidden = true;
}

/** How long a hint stays before the pointer entering the canvas may replace it (ms): a report such
 *  as "Binding cancelled." must stay readable when the busy overlay over the canvas goes. */
const HINT_HOLD_MS = 4000;
let hintSetAt = -Infinity;

/** The status-bar hint. `idle` shows the active tool's hint (set by the viewport), or what to do
 *  first; `enter` shows the tool's hint when the pointer enters the canvas, unless a hint was set
 *  in the last HINT_HOLD_MS. */
export const hints = {
  idleText: (): string => 'Drop a mesh here, or pick a sample.',
  set(text: string): void {
    hintSetAt = performance.now();
    $('status-hint').textContent = text;
  },
  enter(text: string): void {
    if (performance.now() - hintSetAt >= HINT_HOLD_MS) hints.set(text);
  },
  idle(): void {
    $('status-hint').textContent = hints.idleText();
  },
};

/** Time of the last progress bar write (ms). */
let progressWritten = -Infinity;

/** Show a task's progress in the busy bar (fraction 0..1), at most every 100 ms but the end: each
 *  write is a repaint, and without a GPU (software compositing) a frame costs the bind's workers
 *  CPU time on a 2-core machine. */
export function progress(f: number): void {
  const now = performance.now();
  if (f < 1 && now - progressWritten < 100) return;
  progressWritten = now;
  $<HTMLProgressElement>('busy-progress').setAttribute('value', String(f));
}

export function download(blob: Blob, name: string): void {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 10_000);
}

export function downloadText(text: string, name: string): void {
  download(new Blob([text], { type: 'text/plain' }), name);
}

/** Click `button` to open `input`'s file picker; `f` gets the chosen file (the input is reset). */
export function filePicker(button: string, input: string, f: (file: File) => void): void {
  const el = $<HTMLInputElement>(input);
  $(button).addEventListener('click', () => el.click());
  el.addEventListener('change', () => {
    const file = el.files?.[0];
    el.value = '';
    if (file) f(file);
  });
}

/** A file name without its extension. */
export { fileStem as stem } from '../project';
