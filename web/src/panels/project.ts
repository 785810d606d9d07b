// The Project panel: name, the stored projects (open, new, duplicate, delete), project files,
// share links; saving when the tab is hidden.

import type { App } from '../app/context';
import { projectLabel, saveNow, snapshot, storageFailed } from '../app/persist';
import { OWN_LINK_KEY, openProject, openShareLink, startNewProject } from '../app/session';
import { $, currentMessage, download, filePicker, hints, showMessage } from '../app/ui';
import { errorMessage, formatCount } from '../format';
import { newProject, validateProject } from '../project';
import { PROJECT_EXT, writeProjectFile } from '../project-file';
import { encodeShare } from '../share';

export function mount(app: App): void {
  const { store, storage } = app;
  const s = store.state;
  const nameInput = $<HTMLInputElement>('project-name');
  const list = $<HTMLSelectElement>('project-list');

  async function refreshList(): Promise<void> {
    if (!storage.available) {
      list.replaceChildren();
      list.disabled = true;
      return;
    }
    try {
      const rows = await storage.listProjects();
      list.disabled = false;
      list.replaceChildren(
        ...rows.map((p) => {
          const o = document.createElement('option');
          o.value = p.id;
          // The open project's row shows its live name (the stored one may be a save behind).
          o.textContent = p.id === s.project.id ? projectLabel({ ...p, name: s.project.name }, true) : projectLabel(p, false);
          return o;
        }),
      );
      list.value = s.project.id;
    } catch {
      storageFailed();
    }
  }

  nameInput.addEventListener('change', () => {
    s.project.name = nameInput.value.trim().slice(0, 200) || 'Untitled';
    nameInput.value = s.project.name;
    void saveNow();
  });
  async function openStored(id: string): Promise<void> {
    try {
      const raw = await storage.loadProject(id);
      if (!raw) throw new Error('it is no longer stored');
      await openProject(validateProject(raw));
    } catch (e) {
      showMessage(`Cannot open the project: ${errorMessage(e)}`);
    }
  }
  $('btn-project-open').addEventListener('click', () => {
    const id = list.value;
    if (id && id !== s.project.id) void openStored(id);
  });
  // A load started a new project: say so, with a way back. A message the load showed (a warning)
  // stays, above this one.
  store.subscribe(['forked'], () => {
    const f = s.forked;
    if (!f) return;
    const kept = [f.keys ? `${f.keys} keyframe${f.keys === 1 ? '' : 's'}` : '', f.cage ? 'its cage' : ''].filter(Boolean).join(' and ');
    const where = f.id ? ' in the project list.' : ', but it could not be saved.';
    const text = `This started a new project, “${s.project.name}”: “${f.name}”${kept ? ` keeps ${kept}` : ''}${where}`;
    const shown = currentMessage();
    showMessage(shown ? `${shown.text}\n${text}` : text, shown?.kind ?? 'info', f.id ? { label: `Back to “${f.name}”`, run: () => void openStored(f.id) } : undefined);
    hints.set(`New project “${s.project.name}”; “${f.name}” is kept.`);
  });
  $('btn-project-new').addEventListener('click', () => void startNewProject());
  $('btn-project-dup').addEventListener('click', async () => {
    await saveNow();
    const old = s.project.name;
    store.set({ project: { ...snapshot(), id: newProject().id, name: `${old} copy`, created: Date.now(), anim: structuredClone(s.project.anim) } });
    await saveNow();
    hints.set(`Duplicated “${old}”; you are now working in the copy.`);
  });
  $('btn-project-delete').addEventListener('click', async () => {
    const id = list.value;
    if (!id) return;
    const name = list.selectedOptions[0]?.textContent ?? id;
    if (!confirm(`Delete the project ${name}? This cannot be undone.`)) return;
    try {
      await storage.deleteProject(id);
      // Keep showing the work, as a new unsaved-until-changed project.
      if (id === s.project.id) s.project = { ...s.project, id: newProject().id };
      await refreshList();
      hints.set('Project deleted.');
    } catch {
      storageFailed();
    }
  });
  $('btn-project-download').addEventListener('click', () => {
    const p = snapshot();
    const m = s.model;
    const bytes = writeProjectFile(p, m && m.ref.kind !== 'sample' ? { name: m.name, bytes: new Uint8Array(m.bytes) } : null);
    download(new Blob([bytes as BlobPart], { type: 'application/zip' }), `${p.name.replace(/[^\w.-]+/g, '_') || 'project'}${PROJECT_EXT}`);
    hints.set(`Project file saved (${(bytes.length / 1e6).toFixed(2)} MB).`);
  });
  filePicker('btn-project-load', 'project-input', async (f) => {
    try {
      // Unzipped in the worker, entry by entry against their size limits.
      const buf = await f.arrayBuffer();
      const { project, model } = await app.worker.run('readProjectFile', { bytes: buf }, { transfer: [buf] });
      // Opened files become new projects: they never overwrite a stored one.
      project.id = newProject().id;
      await openProject(project, model ? (model.bytes.slice().buffer as ArrayBuffer) : null);
    } catch (e) {
      showMessage(`${f.name}: ${errorMessage(e)} The current work is kept.`);
    }
  });
  $('btn-share').addEventListener('click', async () => {
    const p = snapshot();
    if (p.model?.kind === 'local' && !s.model?.hash) {
      showMessage('This browser cannot hash files here (no WebCrypto), so a link to a local file cannot be made.');
      return;
    }
    let frag: string;
    try {
      frag = encodeShare(p);
    } catch (e) {
      showMessage(errorMessage(e));
      return;
    }
    const url = `${location.origin}${location.pathname}${location.search}#${frag}`;
    sessionStorage.setItem(OWN_LINK_KEY, frag);
    history.replaceState(null, '', `#${frag}`);
    const box = $<HTMLInputElement>('share-link');
    box.value = url;
    $('share-info').textContent = `${(url.length / 1024).toFixed(1)} KB`;
    try {
      await navigator.clipboard.writeText(url);
      hints.set(`Link copied (${formatCount(url.length)} characters).${p.model?.kind === 'local' ? ' The recipient will be asked for the same model file.' : ''}`);
    } catch {
      box.select();
      hints.set('The link is in the box: copy it from there.');
    }
  });
  window.addEventListener('hashchange', () => {
    const h = location.hash.slice(1);
    if (h && h !== sessionStorage.getItem(OWN_LINK_KEY)) void openShareLink(h);
  });
  document.addEventListener('visibilitychange', () => {
    if (document.visibilityState === 'hidden') void saveNow();
  });
  window.addEventListener('pagehide', () => void saveNow());

  // A new or reopened project: its name and the list. After a save: this project's row in place
  // (autosave runs every few hundred ms while editing), the whole list only when the row is new.
  let shown = '';
  store.subscribe(['project'], () => {
    const key = `${s.project.id} ${s.project.name} ${storage.available}`;
    if (key === shown) return;
    shown = key;
    nameInput.value = s.project.name;
    void refreshList();
  });
  store.subscribe(['savedAt'], () => {
    const row = Array.from(list.options).find((o) => o.value === s.project.id);
    if (row) row.textContent = projectLabel({ name: s.project.name, modified: s.savedAt }, true);
    else void refreshList();
  });
}
