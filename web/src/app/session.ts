// The session: opening projects (stored, from a project file, from a share link), restoring the
// last one at start-up, files dropped while a project waits for its model, and new projects.

import { errorMessage, fileSizeProblem, formatCount } from '../format';
import { newProject, validateProject, type ModelRef, type Project, type SkeletonData, type ViewState } from '../project';
import { CancelledError, type ParsedSkeleton } from '../protocol';
import { checkFragment, ShareLinkError } from '../share';
import { askToFetch, checkModelUrl, fetchCapped } from '../remote-model';
import { sha256Hex } from '../storage';
import { mirrorEdits } from './binding';
import { frameModel, keepInView, setCameraText } from './camera';
import { app } from './context';
import { clearCage, fetchSampleFile, loadBytes, loadCageBytes } from './load';
import { prepareLoad, saveNow, storageFailed } from './persist';
import { setPose } from './pose';
import { setSelection } from './selection';
import { showSkeleton } from './skeleton';
import { mergeDisplay, selectionFrom } from './store';
import { host } from './tools';
import { currentMessage, hideMessage, hints, showMessage } from './ui';

const s = () => app.store.state;
/** Share fragments this tab made itself (a reload must not import them as new projects). */
export const OWN_LINK_KEY = 'cagelab-own-link';

async function modelBytesFor(p: Project): Promise<ArrayBuffer | null> {
  const m = p.model;
  if (!m) return null;
  if (m.kind === 'sample') {
    const sm = s().samples.find((x) => x.id === m.id);
    if (!sm) throw new Error(`the sample “${m.id}” is not bundled with this version`);
    return fetchSampleFile(sm.file);
  }
  const hash = m.kind === 'local' ? m.hash : p.modelHash;
  if (hash && app.storage.available) {
    try {
      const stored = await app.storage.getModel(hash);
      if (stored) return stored.bytes;
    } catch {
      storageFailed();
    }
  }
  if (m.kind === 'url') {
    // Never fetched by itself: the user sees the host and confirms first.
    const u = checkModelUrl(m.url);
    if (!(await askToFetch(u, `“${p.name}”`))) throw new Error(`the download from ${u.host} was declined`);
    return fetchCapped(u);
  }
  return null;
}

/** A project's skeleton measured on its model in the worker (throws when it does not fit it). */
async function parseProjectSkeleton(k: SkeletonData, meshBytes: ArrayBuffer, meshName: string): Promise<ParsedSkeleton> {
  const parsed = await app.worker.run('skeletonFromArrays', {
    nodes: Float64Array.from(k.nodes),
    edges: Uint32Array.from(k.edges),
    radii: Float64Array.from(k.radii),
    meshBytes: meshBytes.slice(0),
    meshName,
  });
  // The user's bending nodes, not a fresh suggestion.
  parsed.bending = Float64Array.from(k.bending);
  parsed.bendingParams = Float64Array.from(k.bendingParams);
  return parsed;
}

/** Show project `p` (validated) as the current project. The model comes from `bytes`, the sample
 * list, the stored models, or its URL; a local model that is not stored makes it pending: the
 * user is asked to drop that file. Returns false when it could not be opened (current work kept). */
export async function openProject(p: Project, bytes?: ArrayBuffer | null): Promise<boolean> {
  const viewer = app.viewer;
  if (!viewer) return false;
  let modelBytes: ArrayBuffer | null = bytes ?? null;
  try {
    if (!modelBytes) modelBytes = await modelBytesFor(p);
  } catch (e) {
    showMessage(`Cannot open “${p.name}”: ${errorMessage(e)}. The current work is kept.`);
    return false;
  }
  if (p.model && !modelBytes) {
    const m = p.model as Extract<ModelRef, { kind: 'local' }>;
    app.store.set({ pending: p });
    showMessage(`“${p.name}” uses the local file ${m.name} (${formatCount(m.size)} bytes). Drop that file here (or use Open…) to continue.`, 'info');
    return false;
  }
  if (modelBytes && p.model?.kind === 'local' && (await sha256Hex(modelBytes)) !== p.model.hash) {
    showMessage(`That file is not the one “${p.name}” was made with (${p.model.name}, ${formatCount(p.model.size)} bytes): the content differs (SHA-256 mismatch). Drop ${p.model.name}, or pick a sample to leave it.`);
    return false;
  }
  // The skeleton is measured on the model before anything is replaced: one that does not fit it
  // (a node far outside the character) leaves the current work as it is.
  let skeleton: ParsedSkeleton | null = null;
  if (p.skeleton && modelBytes && p.model) {
    try {
      skeleton = await parseProjectSkeleton(p.skeleton, modelBytes, p.model.name);
    } catch (e) {
      if (!(e instanceof CancelledError)) showMessage(`Cannot open “${p.name}”: its skeleton does not fit the model. ${errorMessage(e)} The current work is kept.`);
      return false;
    }
  }
  await saveNow();
  app.store.set({ restoring: true });
  app.anim?.pause();
  try {
    clearCage();
    const project = { ...s().project, id: p.id, name: p.name, created: p.created, modified: p.modified, anim: p.anim };
    const display = mergeDisplay(s().display, p.view?.display);
    app.store.set({ pending: null, skeleton: null, project, coords: p.coords, display });
    if (modelBytes && p.model) {
      if (!(await loadBytes(p.model.name, modelBytes, p.model, !p.camera))) return false;
    }
    if (p.cage) {
      const c = p.cage;
      const cage = { positions: Float64Array.from(c.rest), sizes: Uint32Array.from(c.sizes), indices: Uint32Array.from(c.indices) };
      const text = await app.worker.run('cageText', { cage, format: 'obj' });
      if (await loadCageBytes(c.name, new TextEncoder().encode(text).buffer as ArrayBuffer)) {
        setPose('left', Float64Array.from(c.pose));
        mirrorEdits();
        app.store.set({ edits: s().edits + 1 });
      }
    }
    if (p.skeleton && skeleton && s().model) showSkeleton(p.skeleton.name, skeleton);
    if (p.camera) {
      try {
        setCameraText(p.camera);
      } catch {
        frameModel();
      }
    }
    restoreView(p.view);
    app.store.touch('project');
    app.viewport?.request();
    hints.set(`Opened “${p.name}”${p.anim.keys.length ? ` with ${p.anim.keys.length} keyframes` : ''}.`);
  } finally {
    app.store.set({ restoring: false });
  }
  await saveNow();
  return true;
}

/** The selection and the active tool as they were (the Skeleton tool without a skeleton: Camera). */
function restoreView(view: ViewState | undefined): void {
  const c = s().cage;
  if (c) {
    setSelection('left', selectionFrom(c.parsed.vertices, view?.selection ?? []));
    mirrorEdits();
    app.store.set({ edits: s().edits + 1 });
  }
  const tool = view?.tool ?? 'camera';
  host.setMode(tool === 'skeleton' && !s().skeleton ? 'camera' : tool);
}

/** Take the link fragment out of the address bar (the link was opened, or refused with a message). */
function dropFragment(): void {
  history.replaceState(null, '', location.pathname + location.search);
}

/** Import a share link fragment as a new project. Errors leave the current work alone. */
export async function openShareLink(fragment: string): Promise<boolean> {
  let p: Project;
  try {
    // Inflated and checked in the worker: a hostile link must not block this thread. What needs no
    // inflating is checked here first (a link longer than any the app makes never reaches the worker).
    const r = await app.worker.run('decodeShare', { fragment: checkFragment(fragment) });
    if (!r.project) throw new ShareLinkError(r.error ?? 'unreadable');
    p = r.project;
  } catch (e) {
    showMessage(e instanceof ShareLinkError ? `This share link cannot be opened: ${e.message} Your current work is unchanged.` : `Share link: ${errorMessage(e)} Your current work is unchanged.`);
    dropFragment();
    return false;
  }
  p.name = p.name.startsWith('Shared: ') ? p.name : `Shared: ${p.name}`;
  const ok = await openProject(p);
  if (ok || s().pending) dropFragment();
  if (ok && app.viewer) {
    // The sender's camera, on a screen maybe narrower than theirs: the character stays whole.
    keepInView();
  }
  return ok;
}

/** A dropped or picked character file (or the file a pending project waits for). */
export async function openFile(file: File): Promise<void> {
  const problem = fileSizeProblem(file.size);
  if (problem) {
    showMessage(`${file.name}: ${problem}${s().model ? ' The previous model is still loaded.' : ''}`);
    return;
  }
  try {
    const bytes = await file.arrayBuffer();
    const pending = s().pending;
    if (pending) {
      hideMessage();
      // openProject checks the hash and keeps the project pending on a mismatch.
      await openProject(pending, bytes);
      return;
    }
    const fork = await prepareLoad('character', file.name);
    if (fork) clearCage();
    if ((await loadBytes(file.name, bytes)) && fork) app.store.set({ forked: fork });
  } catch (e) {
    showMessage(`${file.name}: could not read the file (${errorMessage(e)}).`);
  }
}

/** An empty project (the current one stays in the list). */
export async function startNewProject(): Promise<void> {
  await saveNow();
  app.anim?.pause();
  clearCage();
  const v = app.viewer;
  v?.clearSlice();
  v?.clearMesh();
  app.store.set({ project: newProject(), pending: null, skeleton: null, model: null, field: false });
  app.viewport?.request();
  hints.set('New project: drop a mesh or pick a sample.');
  void saveNow();
}

/** Open the browser's storage (IndexedDB); a failure is said once, in the Project panel and a message. */
export async function openStorage(): Promise<void> {
  await app.storage.open();
  if (!app.storage.available) storageFailed();
}

/** Start-up: open storage, then a share link in the URL, else the last project. */
export async function restoreSession(): Promise<void> {
  const storage = app.storage;
  await openStorage();
  const h = location.hash.slice(1);
  const own = h && h === sessionStorage.getItem(OWN_LINK_KEY);
  let lastId: string | null = null;
  try {
    lastId = storage.available ? await storage.currentId() : null;
  } catch {
    storageFailed();
  }
  // A refused link's message, shown again once the last project is back (its load clears messages).
  let refused: ReturnType<typeof currentMessage> = null;
  if (h && !own) {
    if (await openShareLink(h)) return;
    if (s().pending) return;
    refused = currentMessage();
  }
  if (lastId) {
    try {
      const raw = await storage.loadProject(lastId);
      if (raw) await openProject(validateProject(raw));
    } catch (e) {
      showMessage(`The last project could not be restored: ${errorMessage(e)}`, 'warning');
    }
  }
  if (refused) showMessage(refused.text, refused.kind);
  app.store.touch('project');
}
