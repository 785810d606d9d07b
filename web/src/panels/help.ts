// The keyboard-and-mouse help overlay (`?`; Esc or a click outside closes it), generated from the
// action table (app/actions.ts), so it lists exactly the keys the app answers to.

import { helpSections, POINTER } from '../app/actions';
import type { App } from '../app/context';
import type { AppActions } from '../app/tools';

function el<K extends keyof HTMLElementTagNameMap>(tag: K, text?: string, className?: string): HTMLElementTagNameMap[K] {
  const e = document.createElement(tag);
  if (text !== undefined) e.textContent = text;
  if (className) e.className = className;
  return e;
}

/** The overlay's content: one table per tool, keys first, then pointer gestures. */
export function renderHelp(actions: AppActions): HTMLElement {
  const box = el('div', undefined, 'help-box');
  box.setAttribute('role', 'dialog');
  box.setAttribute('aria-label', 'Keyboard and mouse');
  const head = el('div', undefined, 'help-head');
  const close = el('button', '×', 'help-close');
  close.id = 'help-close';
  close.setAttribute('aria-label', 'Close the help');
  close.addEventListener('click', () => actions.run('help-close'));
  head.append(el('h2', 'Keyboard and mouse'), close);
  box.append(head);
  const cols = el('div', undefined, 'help-sections');
  for (const sec of helpSections(actions.list, POINTER)) {
    const section = el('section');
    section.dataset.tool = sec.tool;
    section.append(el('h3', sec.tool));
    const table = el('table');
    for (const k of sec.keys) {
      const tr = el('tr');
      const keys = el('th');
      k.keys.forEach((label, i) => {
        if (i) keys.append(' or ');
        keys.append(el('kbd', label));
      });
      tr.append(keys, el('td', k.label));
      tr.dataset.keys = k.keys.join(' ');
      table.append(tr);
    }
    for (const [gesture, what] of sec.pointer) {
      const tr = el('tr', undefined, 'pointer');
      tr.append(el('th', gesture), el('td', what));
      table.append(tr);
    }
    section.append(table);
    cols.append(section);
  }
  box.append(cols);
  return box;
}

export function mount(app: App, actions: AppActions): void {
  const overlay = el('div', undefined, 'help-overlay');
  overlay.id = 'help';
  overlay.hidden = true;
  overlay.append(renderHelp(actions));
  overlay.addEventListener('click', (e) => {
    if (e.target === overlay) actions.run('help-close');
  });
  document.body.append(overlay);
  app.store.subscribe(['help'], (s) => {
    overlay.hidden = !s.help;
    if (s.help) overlay.querySelector<HTMLButtonElement>('#help-close')?.focus();
  });
}
