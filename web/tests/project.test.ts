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
