// Persistence: the project as plain data (snapshot), saved in IndexedDB 300 ms after each change
// and when the tab is hidden; storage failures said once, in words; keyed projects forked before
// a new character or cage would overwrite their keys.

import { cameraText } from '../../pkg/cagelab_web.js';
import { newProject, projectForLoad, type Project, type SkeletonData } from '../project';
import { app } from './context';
import { selectedIndices, type AppState, type Fork, type Key } from './store';
import { $, showMessage } from './ui';

const s = () => app.store.state;

function skeletonData(): SkeletonData | null {
  const k = s().skeleton;
  if (!k) return null;
  const p = k.parsed;
  return {
    name: k.name,
    nodes: Array.from(p.nodes),
    edges: Array.from(p.edges),
    radii: Array.from(p.radii ?? []),
    bending: Array.from(p.bending ?? []),
    bendingParams: Array.from(p.bendingParams ?? []),
  };
}

/** The whole project as plain data, from the app state (the pose and camera from the viewer). */
export function snapshot(): Project {
  const v = app.viewer;
  const st = s();
  const c = st.cage;
  const cage =
    c && v
      ? { name: c.name, rest: Array.from(c.parsed.positions), sizes: Array.from(c.parsed.sizes), indices: Array.from(c.parsed.indices), pose: Array.from(st.pose) }
      : null;
  return {
    ...st.project,
    modified: Date.now(),
    model: st.model?.ref ?? null,
    modelHash: st.model?.hash ?? null,
    cage,
    coords: st.coords,
    camera: st.model ? cameraText(st.camera) : null,
    skeleton: skeletonData(),
    view: {
      tool: st.mode,
      selection: c ? selectedIndices(st.selection) : [],
      display: { ...st.display },
    },
  };
}

let saveTimer: ReturnType<typeof setTimeout> | undefined;

/** Something the user made changed: save soon (debounced; also on tab hide). */
export function projectChanged(): void {
  if (s().restoring) return;
  clearTimeout(saveTimer);
  saveTimer = setTimeout(() => void saveNow(), 300);
}

/** The parts of the state a project holds: a change to any of them saves the project. */
const SAVED: Key[] = ['model', 'cage', 'coords', 'skeleton', 'project', 'display', 'edits', 'mode', 'camera'];

/** Save after every change of a saved part of the state. */
export function autosave(): void {
  app.store.subscribe(SAVED, () => projectChanged());
}

let storageWarned = false;
export function storageFailed(): void {
  const st = $('storage-status');
  const failure = app.storage.failure;
  st.dataset.failed = 'true';
  st.textContent = `Not saved: ${failure ?? 'browser storage is unavailable'}. Your work stays in this tab; use Download project to keep it.`;
  $('btn-project-download').classList.add('attention');
  if (!storageWarned) {
    storageWarned = true;
    showMessage(`Your work cannot be saved in this browser (${failure ?? 'storage unavailable'}). It is kept in this tab: use “Download project” in the Project panel to keep a copy.`, 'warning');
  }
}

export function projectLabel(p: { name: string; modified: number }, open: boolean): string {
  return `${p.name}${open ? ' (open)' : ''} · ${new Date(p.modified).toLocaleString()}`;
}

export async function saveNow(): Promise<boolean> {
  clearTimeout(saveTimer);
  const st: AppState = s();
  if (st.restoring) return false;
  // An empty project is not worth a row in the list.
  if (!st.model && !st.cage && !st.project.anim.keys.length) return true;
  if (!app.storage.available) {
    storageFailed();
    return false;
  }
  const p = snapshot();
  try {
    await app.storage.saveProject(p);
    st.project.modified = p.modified;
    const el = $('storage-status');
    el.dataset.failed = 'false';
    el.textContent = `Saved in this browser at ${new Date(p.modified).toLocaleTimeString()}.`;
    $('btn-project-download').classList.remove('attention');
    storageWarned = false;
    app.store.set({ savedAt: p.modified });
    return true;
  } catch {
    storageFailed();
    return false;
  }
}

/** Before a character or a cage named `file` is loaded: a project that would lose its keyframes
 * (or, for a new character, its cage) is saved as it is and a new project starts; otherwise the
 * project goes on, its automatic name following the character (see `projectForLoad`). Returns the
 * kept project when it forked; the caller clears the old cage for a new character and, once the
 * load is done, sets `forked` (the Project panel says so, with a way back). */
export async function prepareLoad(what: 'character' | 'cage', file: string): Promise<Fork | null> {
  const st = s();
  if (st.restoring) return null;
  const p = st.project;
  const r = projectForLoad({ name: p.name, keys: p.anim.keys.length, hasCage: !!st.cage, modelName: st.model?.name ?? null }, what, file);
  if (r.action === 'keep') {
    if (r.name !== p.name) {
      p.name = r.name;
      app.store.touch('project');
    }
    return null;
  }
  const saved = (await saveNow()) && app.storage.available;
  const old: Fork = { id: saved ? p.id : '', name: p.name, keys: p.anim.keys.length, cage: !!st.cage };
  app.store.set({ project: newProject(r.name) });
  return old;
}
