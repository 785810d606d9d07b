// Project files (`.cagelab`): a zip holding `project.json` and, when the character is not a
// bundled sample, the model file itself under `model/`, so work moves between machines whole.

import { strFromU8, strToU8, Unzip, UnzipInflate, zipSync } from 'fflate';
import { validateProject, type Project } from './project';
import { concatBytes, feedInSteps } from './bytes';

export const PROJECT_EXT = '.cagelab';
const MAX_PROJECT_FILE = 300 << 20;

export type ProjectFile = { project: Project; model: { name: string; bytes: Uint8Array } | null };

/** Zip a project (and its model bytes, if any). */
export function writeProjectFile(p: Project, model: { name: string; bytes: Uint8Array } | null): Uint8Array {
  const files: Record<string, Uint8Array> = { 'project.json': strToU8(JSON.stringify({ format: 'cagelab-web-project', ...p })) };
  const zip: Record<string, Uint8Array | [Uint8Array, { level: 0 }]> = { ...files };
  // The model is stored, not deflated: zipping runs on the UI thread, and storing a 256 MB mesh
  // costs one CRC pass (~0.25 s) where deflating it would block for seconds.
  if (model) zip[`model/${safeName(model.name)}`] = [model.bytes, { level: 0 }];
  return zipSync(zip, { level: 6 });
}

/** Largest project.json and model entry inflated (the model limit is the mesh reader's 256 MB). */
export const MAX_JSON_ENTRY = 256 << 20;
export const MAX_MODEL_ENTRY = 256 << 20;
/** Compressed bytes fed to the unzipper per step: one step inflates to at most ~1032× this, so a
 * size limit is checked every ≤ 16 MB of output. */
const UNZIP_STEP = 16 << 10;

export type ReadLimits = { maxJson?: number; maxModel?: number };
/** What reading cost, for tests: compressed bytes fed, bytes inflated, entries skipped unread. */
export type ReadStats = { fed: number; inflated: number; skipped: string[] };

/** Read a project file; throws an Error naming what is wrong. Streams: only project.json and the
 * first model/ entry are inflated (every other entry is skipped unread), each against the size its
 * header declares and a limit, stopping as soon as either is passed — a zip bomb costs at most one
 * step past the limit. Meant to run in the worker (it is synchronous). */
export function readProjectFile(bytes: Uint8Array, limits: ReadLimits = {}, stats: ReadStats = { fed: 0, inflated: 0, skipped: [] }): ProjectFile {
  if (bytes.length > MAX_PROJECT_FILE) throw new Error('the project file is too large');
  if (!(bytes[0] === 0x50 && bytes[1] === 0x4b && bytes[2] === 0x03 && bytes[3] === 0x04)) {
    throw new Error('not a CageLab project file (not a zip archive)');
  }
  const maxJson = limits.maxJson ?? MAX_JSON_ENTRY;
  const maxModel = limits.maxModel ?? MAX_MODEL_ENTRY;
  const mb = (n: number) => `${(n / 1e6).toFixed(n < 1e6 ? 2 : 0)} MB`;
  type Entry = { parts: Uint8Array[]; size: number; done: boolean };
  const got: Record<string, Entry> = {};
  let failure: Error | null = null;
  let modelName: string | null = null;
  const uz = new Unzip((file) => {
    const isJson = file.name === 'project.json' && !got[file.name];
    const isModel = !isJson && modelName === null && file.name.startsWith('model/') && file.name.length > 6;
    if (!isJson && !isModel) {
      stats.skipped.push(file.name);
      return; // never started: its data is passed over, not inflated
    }
    const limit = isJson ? maxJson : maxModel;
    const what = isJson ? 'project.json' : `the model ${file.name.slice(6)}`;
    const declared = file.originalSize;
    if (declared !== undefined && declared > limit) {
      failure ??= new Error(`${what} would unpack to ${mb(declared)}, more than the ${mb(limit)} allowed`);
      return;
    }
    if (isModel) modelName = file.name;
    const entry: Entry = { parts: [], size: 0, done: false };
    got[file.name] = entry;
    file.ondata = (err, chunk, final) => {
      if (failure) return;
      if (err) {
        failure = new Error(`${what} is damaged inside the zip (${err.message})`);
        return;
      }
      entry.size += chunk.length;
      stats.inflated += chunk.length;
      if (entry.size > limit || (declared !== undefined && entry.size > declared)) {
        failure = new Error(
          entry.size > limit
            ? `${what} unpacks to more than the ${mb(limit)} allowed`
            : `${what} unpacks to more than the ${mb(declared!)} its zip header declares (damaged or forged)`,
        );
        file.terminate();
        return;
      }
      entry.parts.push(chunk);
      if (final) entry.done = true;
    };
    file.start();
  });
  uz.register(UnzipInflate);
  try {
    feedInSteps(bytes, UNZIP_STEP, (c, final) => uz.push(c, final), () => failure !== null, (n) => (stats.fed = n));
  } catch (e) {
    failure ??= new Error(`the project file is damaged (${(e as Error).message})`);
  }
  if (failure) throw failure;
  const json = got['project.json'];
  if (!json) throw new Error('not a CageLab project file (no project.json inside)');
  if (!json.done) throw new Error('the project file is truncated (project.json ends early)');
  let obj: unknown;
  try {
    obj = JSON.parse(strFromU8(concatBytes(json.parts, json.size)));
  } catch {
    throw new Error('project.json is not valid JSON');
  }
  if ((obj as { format?: unknown })?.format !== 'cagelab-web-project') throw new Error('project.json is not a CageLab Web project');
  const project = validateProject(obj);
  let model: ProjectFile['model'] = null;
  if (modelName !== null) {
    const m = got[modelName];
    if (!m.done) throw new Error('the project file is truncated (the model ends early)');
    model = { name: (modelName as string).slice(6), bytes: concatBytes(m.parts, m.size) };
  }
  return { project, model };
}

function safeName(n: string): string {
  return n.replace(/[^\w.-]+/g, '_').slice(0, 120) || 'model';
}
