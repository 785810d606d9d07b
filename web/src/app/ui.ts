// The few DOM helpers every module shares: element lookup, the message box, the status hint, the
// busy bar and downloads. They touch only the page frame (message, status bar, busy box), never a panel.

export const $ = <T extends HTMLElement = HTMLElement>(id: string) => document.getElementById(id) as T;

export type MessageKind = 'error' | 'warning' | 'info';

export function showMessage(text: string, kind: MessageKind = 'error'): void {
  const box = $('message');
  box.dataset.kind = kind;
  $('message-text').textContent = text;
  box.hidden = false;
}

export function hideMessage(): void {
  $('message').hidden = true;
}

/** The status-bar hint. `idle` shows the active tool's hint (set by the viewport), or what to do first. */
export const hints = {
  idleText: (): string => 'Drop a mesh here, or pick a sample.',
  set(text: string): void {
    $('status-hint').textContent = text;
  },
  idle(): void {
    $('status-hint').textContent = hints.idleText();
  },
};

/** Show a task's progress in the busy bar (fraction 0..1). */
export function progress(f: number): void {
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
export const stem = (name: string) => name.replace(/\.[^.]*$/, '');
