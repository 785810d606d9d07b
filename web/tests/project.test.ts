import { describe, expect, it } from 'vitest';
import { addKey, duration, newProject, retimeKey, validateProject } from '../src/project';

describe('project', () => {
  it('keys stay sorted; same time replaces; retime refuses collisions', () => {
    const p = newProject();
    expect(addKey(p.anim, 2, [2])).toBe(0);
    expect(addKey(p.anim, 0, [0])).toBe(0);
    expect(addKey(p.anim, 1, [1])).toBe(1);
    expect(p.anim.keys.map((k) => k.time)).toEqual([0, 1, 2]);
    expect(addKey(p.anim, 1, [11])).toBe(1);
    expect(p.anim.keys[1].offsets).toEqual([11]);
    expect(duration(p.anim)).toBe(2);
    expect(retimeKey(p.anim, 0, 2)).toBe(false);
    expect(retimeKey(p.anim, 0, 3)).toBe(true);
    expect(p.anim.keys.map((k) => k.time)).toEqual([1, 2, 3]);
    expect(retimeKey(p.anim, 0, NaN)).toBe(false);
  });

  it('validation keeps good projects and names what is wrong in bad ones', () => {
    const p = newProject('a');
    p.cage = { name: 'c', rest: [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1], sizes: [3, 3, 3, 3], indices: [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3], pose: [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 2] };
    p.anim.keys.push({ time: 0, offsets: p.cage.rest.map(() => 0.5) });
    const json = JSON.parse(JSON.stringify(p));
    expect(validateProject(json)).toEqual(p);
    const bad = (f: (o: any) => void) => {
      const o = JSON.parse(JSON.stringify(p));
      f(o);
      return () => validateProject(o);
    };
    expect(bad((o) => (o.cage.rest[1] = null))).toThrow(/finite/);
    expect(bad((o) => (o.cage.indices[0] = 7))).toThrow(/out of range/);
    expect(bad((o) => o.cage.indices.pop())).toThrow(/polygon sizes need/);
    expect(bad((o) => (o.anim.keys[0].offsets = [1, 2]))).toThrow(/expected 12/);
    expect(bad((o) => o.anim.keys.push({ time: 0, offsets: o.cage.rest }))).toThrow(/increase/);
    expect(bad((o) => (o.model = { kind: 'url', url: 'javascript:alert(1)', name: 'x' }))).toThrow(/http/);
    expect(bad((o) => (o.model = { kind: 'local', name: 'x', size: 3, hash: 'zz' }))).toThrow(/hash/);
    expect(bad((o) => (o.version = 2))).toThrow(/version/);
  });
});

import { readProjectFile, writeProjectFile } from '../src/project-file';
import { zipSync, strToU8 } from 'fflate';

describe('project file', () => {
  it('round-trips the project and the model bytes', () => {
    const p = newProject('walk cycle');
    p.model = { kind: 'local', name: 'my mesh.obj', size: 5, hash: 'cd'.repeat(32) };
    p.modelHash = 'cd'.repeat(32);
    p.camera = 'cagelab-camera 1 0 0 0 1 0 0 45 1';
    const bytes = new Uint8Array([1, 2, 3, 4, 5]);
    const f = readProjectFile(writeProjectFile(p, { name: 'my mesh.obj', bytes }));
    expect(f.project).toEqual(p);
    expect(f.model!.name).toBe('my_mesh.obj');
    expect(Array.from(f.model!.bytes)).toEqual([1, 2, 3, 4, 5]);
  });
  it('refuses other files with a reason', () => {
    expect(() => readProjectFile(new Uint8Array([1, 2, 3]))).toThrow(/not a zip/);
    expect(() => readProjectFile(zipSync({ 'a.txt': strToU8('x') }))).toThrow(/no project.json/);
    expect(() => readProjectFile(zipSync({ 'project.json': strToU8('{') }))).toThrow(/JSON/);
    expect(() => readProjectFile(zipSync({ 'project.json': strToU8('{"version":1}') }))).toThrow(/not a CageLab Web project/);
  });
});

import { fileStem, projectForLoad } from '../src/project';

describe('project for a load (one name; nothing lost silently)', () => {
  const t = (name: string, keys: number, hasCage: boolean, modelName: string | null) => ({ name, keys, hasCage, modelName });
  it('a project without keys or cage continues; its automatic name follows the character', () => {
    expect(projectForLoad(t('Untitled', 0, false, null), 'character', 'fertility.off')).toEqual({ action: 'keep', name: 'fertility' });
    expect(projectForLoad(t('fertility', 0, false, 'fertility.off'), 'character', 'gargoyle.obj')).toEqual({ action: 'keep', name: 'gargoyle' });
    // Renamed by the user: the name stays.
    expect(projectForLoad(t('My dragon', 0, false, 'fertility.off'), 'character', 'gargoyle.obj')).toEqual({ action: 'keep', name: 'My dragon' });
  });
  it('a new character starts a new project when the old one has a cage or keys (they stay in it)', () => {
    expect(projectForLoad(t('beast', 0, true, 'beast.obj'), 'character', 'armadillo.obj')).toEqual({ action: 'fork', name: 'armadillo' });
    expect(projectForLoad(t('My beast', 2, false, 'beast.obj'), 'character', 'armadillo.obj')).toEqual({ action: 'fork', name: 'armadillo' });
    // A cage loaded before any character is the new character's cage.
    expect(projectForLoad(t('Untitled', 0, true, null), 'character', 'beast.obj')).toEqual({ action: 'keep', name: 'beast' });
  });
  it('a cage (of another vertex count) forks only a keyed project', () => {
    expect(projectForLoad(t('beast', 3, true, 'beast.obj'), 'cage', 'other_cage.obj')).toEqual({ action: 'fork', name: 'beast · other_cage' });
    expect(projectForLoad(t('beast', 0, true, 'beast.obj'), 'cage', 'other_cage.obj')).toEqual({ action: 'keep', name: 'beast' });
  });
  it('file stems', () => {
    expect(fileStem('a.b.obj')).toBe('a.b');
    expect(fileStem('.obj')).toBe('.obj');
    expect(fileStem('noext')).toBe('noext');
  });
});

import { validateView } from '../src/project';

describe('view state (tool, selection, display) of a stored project', () => {
  it('round-trips through validateProject with the cage', () => {
    const p = newProject('x');
    p.cage = { name: 'c', rest: [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1], sizes: [3, 3, 3, 3], indices: [0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3], pose: [0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1] };
    p.view = { tool: 'deform', selection: [1, 3], display: { shading: 'flat', 'show-cage': false } };
    expect(validateProject(JSON.parse(JSON.stringify(p))).view).toEqual(p.view);
  });
  it('drops what it does not understand instead of refusing the project', () => {
    expect(validateView({ tool: 'hack', selection: [5, 1, 1, -1, 2.5, 'x', 99], display: { ok: 'a', 'bad key!': 'b', long: 'x'.repeat(40), n: 3 } }, 10)).toEqual({
      tool: 'camera',
      selection: [1, 5],
      display: { ok: 'a' },
    });
    expect(validateView(null, 10)).toBeUndefined();
    expect(validateView('deform', 10)).toBeUndefined();
    // Older projects stored only the display settings, at the top level.
    expect(validateProject({ ...JSON.parse(JSON.stringify(newProject())), display: { wireframe: true } }).view).toEqual({ tool: 'camera', selection: [], display: { wireframe: true } });
  });
});
