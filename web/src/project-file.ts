// Project files (`.cagelab`): a zip holding `project.json` and, when the character is not a
// bundled sample, the model file itself under `model/`, so work moves between machines whole.

import { strFromU8, strToU8, unzipSync, zipSync } from 'fflate';
import { validateProject, type Project } from './project';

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

/** Read a project file; throws an Error naming what is wrong. */
export function readProjectFile(bytes: Uint8Array): ProjectFile {
  if (bytes.length > MAX_PROJECT_FILE) throw new Error('the project file is too large');
  let files: Record<string, Uint8Array>;
  try {
    files = unzipSync(bytes);
  } catch {
    throw new Error('not a CageLab project file (not a zip archive)');
  }
  const json = files['project.json'];
  if (!json) throw new Error('not a CageLab project file (no project.json inside)');
  let obj: unknown;
  try {
    obj = JSON.parse(strFromU8(json));
  } catch {
    throw new Error('project.json is not valid JSON');
  }
  if ((obj as { format?: unknown })?.format !== 'cagelab-web-project') throw new Error('project.json is not a CageLab Web project');
  const project = validateProject(obj);
  const names = Object.keys(files).filter((n) => n.startsWith('model/') && n.length > 6);
  const model = names.length ? { name: names[0].slice(6), bytes: files[names[0]] } : null;
  return { project, model };
}

function safeName(n: string): string {
  return n.replace(/[^\w.-]+/g, '_').slice(0, 120) || 'model';
}
