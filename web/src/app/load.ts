// Loading characters, cages and samples: each file parsed in the worker; bad input gets a
// message naming the file and the previous model or cage stays.

import { errorMessage, fileSizeProblem, formatCount, formatMs } from '../format';
import type { ModelRef } from '../project';
import type { CageState, CageStep } from './store';
import { CancelledError } from '../protocol';
import { sha256Hex } from '../storage';
import { bindCurrent, refreshCompare, warmGpuBinder } from './binding';
import { frontView } from './camera';
import { app } from './context';
import { prepareLoad, storageFailed } from './persist';
import { restPose } from './pose';
import { hideMessage, hints, progress, showMessage } from './ui';

const s = () => app.store.state;

/** Load a character. `ref` says where it came from (a local file when omitted); `frame` frames the
 * camera on it. Returns false (the previous model kept, the error shown) when it fails. */
export async function loadBytes(name: string, bytes: ArrayBuffer, ref?: ModelRef, frame = true): Promise<boolean> {
  const problem = fileSizeProblem(bytes.byteLength);
  if (problem) {
    showMessage(`${name}: ${problem}`);
    return false;
  }
  let hash: string | null = null;
  try {
    // A local ref was checked against its hash by openProject: no second digest.
    hash = ref?.kind === 'sample' ? null : ref?.kind === 'local' ? ref.hash : await sha256Hex(bytes);
  } catch {
    /* no WebCrypto (insecure context): the model is not stored, share links use the sample/URL only */
  }
  const modelRef: ModelRef = ref ?? { kind: 'local', name, size: bytes.byteLength, hash: hash ?? '0'.repeat(64) };
  hints.set(`Loading ${name}…`);
  const t0 = performance.now();
  const keep = bytes.slice(0);
  try {
    const mesh = await app.worker.run('parseMesh', { bytes, name }, { transfer: [bytes], onProgress: progress });
    forgetCages();
    const v = app.viewer;
    v?.setMesh(mesh.vertices, mesh.triangles, mesh.edges, mesh.bbox);
    v?.clearSlice();
    const loadMs = performance.now() - t0;
    s().compare.weights2 = {};
    app.store.set({
      model: { name, info: mesh.info, loadMs, bytes: keep, points: mesh.positions, ref: modelRef, hash, mesh },
      skeleton: null,
      field: false,
      weights: {},
      bound: '',
    });
    // The bind workers start (wasm compiled, positions sent, kernel warmed up) and the WebGPU
    // adapter is looked for while the user looks at the model.
    app.pool.warm(mesh.positions).catch(() => undefined);
    warmGpuBinder();
    if (frame) frontView();
    // IndexedDB clones the bytes itself.
    if (hash && app.storage.available) app.storage.putModel({ hash, name, bytes: keep }).catch(() => storageFailed());
    hideMessage();
    app.viewport?.request();
    if (mesh.info.warnings.length) showMessage(`${name} loaded with warnings: ${mesh.info.warnings.join('; ')}.`, 'warning');
    hints.set(`Loaded ${name}: ${formatCount(mesh.info.vertices)} vertices, ${formatCount(mesh.info.faces)} faces in ${formatMs(loadMs)}.`);
    if (s().cage) await bindCurrent();
    await refreshCompare();
    return true;
  } catch (e) {
    if (e instanceof CancelledError) {
      hints.set('Loading cancelled; the previous model is kept.');
      return false;
    }
    showMessage(`${name}: ${errorMessage(e)}${s().model ? ' The previous model is still loaded.' : ''}`);
    hints.idle();
    return false;
  }
}

export async function fetchSampleFile(file: string): Promise<ArrayBuffer> {
  const r = await fetch(new URL(`samples/${file}`, document.baseURI));
  if (!r.ok) throw new Error(`HTTP ${r.status}`);
  return r.arrayBuffer();
}

export function clearCage(): void {
  forgetCages();
  app.viewer?.clearCage();
  app.store.set({ cage: null, weights: {}, bound: '', selection: new Uint8Array(0) });
  restPose('left', null);
}

export async function loadSample(id: string): Promise<void> {
  const sm = s().samples.find((x) => x.id === id);
  if (!sm) return;
  try {
    const bytes = await fetchSampleFile(sm.file);
    app.store.set({ pending: null });
    const fork = await prepareLoad('character', sm.file);
    // Drop the old cage first so the character binds once, when its own cage arrives (a new
    // character never keeps the previous one's cage: it stays in its project).
    if (sm.cage || fork) clearCage();
    if (!(await loadBytes(sm.file, bytes, { kind: 'sample', id: sm.id, name: sm.file }))) return;
    if (sm.cage) await loadCageBytes(sm.cage, await fetchSampleFile(sm.cage));
    if (fork) app.store.set({ forked: fork });
  } catch (e) {
    showMessage(`Could not fetch the sample ${sm.name}: ${errorMessage(e)}`);
  }
}

/** A cage replaced by a generated one (Generate, Auto cage) is a step of the app's one history
 * (app/undo.ts): Undo brings it back, in turn with the pose edits. Any other cage or character
 * load forgets those steps (a new cage's pose steps go anyway: restPose). */
function forgetCages(): void {
  s().history.drop((step) => step.key === 'cage');
}

/** Load a cage file. `undoable`: the current cage can be brought back by Undo (a generated cage). */
export async function loadCageBytes(name: string, bytes: ArrayBuffer, undoable = false): Promise<boolean> {
  const problem = fileSizeProblem(bytes.byteLength);
  if (problem) {
    showMessage(`${name}: ${problem}`);
    return false;
  }
  try {
    const model = s().model;
    const mesh = model ? { meshBytes: model.bytes.slice(0), meshName: model.name } : {};
    const parsed = await app.worker.run('parseCage', { bytes, name, ...mesh });
    // Recorded before installing: the new cage is current (and Undo may be pressed) as soon as it
    // is drawn, while its bind can take seconds.
    const prev = s().cage;
    const step: CageStep | null = undoable && prev ? { key: 'cage', cage: prev } : null;
    if (step) s().history.push(step);
    else if (!undoable) forgetCages();
    try {
      await installCage({ name, parsed });
    } catch (e) {
      // Failed before it was drawn: there is nothing to undo.
      if (step && s().cage === prev) s().history.drop((x) => x === step);
      throw e;
    }
    return true;
  } catch (e) {
    if (e instanceof CancelledError) return false;
    showMessage(`${name}: ${errorMessage(e)}${s().cage ? ' The previous cage is kept.' : ''}`);
    return false;
  }
}

/** Bring back a cage the history recorded (`verb`: Undo or Redo); no cage: the cage is cleared. */
export function restoreCage(cage: CageState | null, verb: 'Undo' | 'Redo'): void {
  if (!cage) {
    clearCage();
    return;
  }
  installCage(cage).then(
    () => hints.set(`${verb}: the cage ${cage.name} is back.`),
    (e) => showMessage(`${verb}: the cage ${cage.name} could not be restored (${errorMessage(e)}).`),
  );
}

/** Make `cage` the current rest cage: draw it, bind it (when closed), warn about its problems. */
async function installCage(cage: CageState): Promise<void> {
  const { name, parsed } = cage;
  // Keyframes hold offsets per cage vertex: they survive a cage with the same vertex count;
  // otherwise the keyed project is kept as it was and the new cage starts a new one.
  const fork = s().cage?.parsed.vertices !== parsed.vertices ? await prepareLoad('cage', name) : null;
  app.viewer?.setCage(parsed);
  app.store.set({ cage: { name, parsed }, weights: {}, bound: '', selection: new Uint8Array(parsed.vertices) });
  restPose('left', parsed.positions);
  hideMessage();
  hints.set(`Loaded the cage ${name}: ${formatCount(parsed.vertices)} vertices, ${formatCount(parsed.polygons)} faces.`);
  app.viewport?.request();
  if (parsed.closedError) {
    showMessage(`${name}: ${parsed.closedError} Coordinates need a closed, manifold cage; it can still be edited.`, 'warning');
  } else {
    if (parsed.outside) {
      showMessage(`${name}: ${formatCount(parsed.outside)} character vertices lie outside the cage; the deformation there is an extrapolation.`, 'warning');
    }
    await bindCurrent();
    await refreshCompare();
  }
  if (fork) app.store.set({ forked: fork });
}

export async function loadCageFile(file: File): Promise<void> {
  try {
    await loadCageBytes(file.name, await file.arrayBuffer());
  } catch (e) {
    showMessage(`${file.name}: could not read the file (${errorMessage(e)}).`);
  }
}
