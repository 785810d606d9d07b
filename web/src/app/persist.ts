// Persistence: the project as plain data (snapshot), saved in IndexedDB 300 ms after each change
// and when the tab is hidden; storage failures said once, in words; keyed projects forked before
// a new character or cage would overwrite their keys.

import { newProject, type Project, type SkeletonData } from '../project';
import { app } from './context';
import type { AppState, Display, Key } from './store';
import { $, hints, showMessage, stem } from './ui';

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
export function snapshot(): Project & { display: Display } {
  const v = app.viewer;
  const st = s();
  const c = st.cage;
  const cage =
    c && v
      ? { name: c.name, rest: Array.from(c.parsed.positions), sizes: Array.from(c.parsed.sizes), indices: Array.from(c.parsed.indices), pose: Array.from(v.cagePositions()) }
      : null;
  return {
    ...st.project,
    modified: Date.now(),
    model: st.model?.ref ?? null,
    modelHash: st.model?.hash ?? null,
    cage,
    coords: st.coords,
    camera: v && st.model ? v.cameraText() : null,
    skeleton: skeletonData(),
    display: { ...st.display },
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
const SAVED: Key[] = ['model', 'cage', 'coords', 'skeleton', 'project', 'display', 'edits'];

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

/** Before a new character or cage replaces a keyed project, keep that project and start another. */
export async function forkIfKeyed(name: string): Promise<void> {
  const st = s();
  if (!st.project.anim.keys.length) {
    if (st.project.name === 'Untitled') {
      st.project.name = stem(name);
      app.store.touch('project');
    }
    return;
  }
  await saveNow();
  const old = st.project.name;
  app.store.set({ project: newProject(stem(name)) });
  hints.set(`Started a new project; “${old}” and its keyframes are kept in the project list.`);
}
