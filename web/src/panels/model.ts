// The Model panel: facts about the loaded character (counts, bbox, topology, load time, warnings).

import type { App } from '../app/context';
import { $ } from '../app/ui';
import { formatCount, formatMs, formatVec, yesNo } from '../format';

export function mount(app: App): void {
  app.store.subscribe(['model'], (s) => {
    const m = s.model;
    if (!m) return;
    const i = m.info;
    const size = i.bboxMax.map((x, k) => x - i.bboxMin[k]);
    const facts: [string, string][] = [
      ['info-name', m.name],
      ['info-vertices', formatCount(i.vertices)],
      ['info-faces', formatCount(i.faces)],
      ['info-bbox', formatVec(size)],
      ['info-closed', yesNo(i.closed)],
      ['info-manifold', yesNo(i.manifold)],
      ['info-oriented', yesNo(i.oriented)],
      ['info-components', String(i.components)],
      ['info-genus', i.genus === null ? 'n/a' : String(i.genus)],
      ['info-time', formatMs(m.loadMs)],
    ];
    for (const [id, text] of facts) $(id).textContent = text;
    $('info-bbox').title = `min ${formatVec(i.bboxMin)}\nmax ${formatVec(i.bboxMax)}`;
    $('info-warnings').replaceChildren(
      ...i.warnings.map((w) => {
        const li = document.createElement('li');
        li.textContent = w;
        return li;
      }),
    );
  });
}
