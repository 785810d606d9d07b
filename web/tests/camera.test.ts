// The app's camera is a plain value in the store, moved by the core's pure functions (web/pkg,
// core/render/src/camera_move.rs). Loads the built wasm module in Node: the value round-trips
// between the store and the core, and the moves keep what they must.
import { beforeAll, describe, expect, it } from 'vitest';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { cameraFromText, cameraMove, cameraText, defaultCamera, initSync, type CameraValue } from '../pkg/cagelab_web.js';
import { defaultCameraValue, initialState, Store } from '../src/app/store';

beforeAll(() => {
  initSync({ module: readFileSync(join(__dirname, '..', 'pkg', 'cagelab_web_bg.wasm')) });
});

const eye = (c: CameraValue) => {
  const b = [Math.cos(c.pitch) * Math.sin(c.yaw), Math.sin(c.pitch), Math.cos(c.pitch) * Math.cos(c.yaw)];
  return c.target.map((t, i) => t + b[i] * c.distance);
};
const dist = (a: number[], b: number[]) => Math.hypot(...a.map((x, i) => x - b[i]));
const box = { lo: [-1, -2, -0.5] as [number, number, number], hi: [1, 2, 0.5] as [number, number, number] };

describe('camera in the store', () => {
  it("starts as the core's default camera", () => {
    const d = defaultCamera();
    const s = defaultCameraValue();
    expect(s.target).toEqual([...d.target]);
    for (const k of ['distance', 'yaw', 'pitch', 'fovY', 'sceneRadius'] as const) expect(s[k]).toBeCloseTo(d[k], 6);
  });

  it('moves return new values and leave the stored one alone', () => {
    const store = new Store(initialState());
    const seen: CameraValue[] = [];
    store.subscribe(['camera'], (st) => seen.push(st.camera));
    const before = store.state.camera;
    const framed = cameraMove(before, { kind: 'frontView', ...box }, 800, 600);
    store.set({ camera: framed });
    const orbited = cameraMove(store.state.camera, { kind: 'orbit', dx: 120, dy: -40 }, 800, 600);
    store.set({ camera: orbited });
    expect(before).toEqual(defaultCameraValue());
    expect(seen).toEqual([framed, orbited]);
    // Framing centres the box; orbiting keeps the target and the eye's distance to it.
    framed.target.forEach((t, i) => expect(t).toBeCloseTo((box.lo[i] + box.hi[i]) / 2, 5));
    expect(orbited.target).toEqual(framed.target);
    expect(dist(eye(orbited), orbited.target)).toBeCloseTo(dist(eye(framed), framed.target), 4);
    expect(orbited.yaw).not.toBeCloseTo(framed.yaw, 3);
  });

  it('zooming in moves closer, out moves back; keepInView never moves closer', () => {
    const c = cameraMove(defaultCamera(), { kind: 'frame', ...box }, 800, 600);
    const zin = cameraMove(c, { kind: 'zoom', steps: 2, x: 400, y: 300 }, 800, 600);
    const zout = cameraMove(c, { kind: 'zoom', steps: -2, x: 400, y: 300 }, 800, 600);
    expect(zin.distance).toBeLessThan(c.distance);
    expect(zout.distance).toBeGreaterThan(c.distance);
    expect(cameraMove(zin, { kind: 'keepInView', ...box }, 300, 600).distance).toBeGreaterThanOrEqual(zin.distance);
  });

  it('text round trip (projects, share links) and a clear error for non-cameras', () => {
    const c = cameraMove(cameraMove(defaultCamera(), { kind: 'frame', ...box }, 800, 600), { kind: 'orbit', dx: 30, dy: 20 }, 800, 600);
    const back = cameraFromText(cameraText(c));
    expect(dist(eye(back), eye(c))).toBeLessThan(1e-4);
    expect(() => cameraFromText('hello')).toThrow(/not a CageLab camera/);
  });
});
