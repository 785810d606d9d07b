// Local-first persistence in IndexedDB (through `idb`): projects, the model files they use (keyed
// by SHA-256 content hash, stored once however many projects share them), and which project was
// open last. Every call can fail (quota, private mode, a blocked upgrade): callers get the error
// and keep working in memory.

import { openDB, type IDBPDatabase } from 'idb';
import type { Project } from './project';

export type ProjectSummary = { id: string; name: string; modified: number };
export type StoredModel = { hash: string; name: string; bytes: ArrayBuffer };

const DB = 'cagelab-web';

export class Storage {
  private db: IDBPDatabase | null = null;
  /** The last failure as a user-facing message, or null while storage works. */
  failure: string | null = null;

  /** Open the database; false (with `failure` set) when IndexedDB is unavailable. */
  async open(): Promise<boolean> {
    try {
      if (typeof indexedDB === 'undefined' || !indexedDB) throw new Error('IndexedDB is not available in this browser');
      this.db = await openDB(DB, 1, {
        upgrade(db) {
          db.createObjectStore('projects', { keyPath: 'id' });
          db.createObjectStore('models', { keyPath: 'hash' });
          db.createObjectStore('meta');
        },
        blocked: () => undefined,
      });
      this.failure = null;
      return true;
    } catch (e) {
      this.fail(e);
      return false;
    }
  }

  get available(): boolean {
    return this.db !== null;
  }

  private fail(e: unknown): void {
    const name = (e as { name?: string })?.name ?? '';
    const msg = e instanceof Error ? e.message : String(e);
    this.failure =
      name === 'QuotaExceededError'
        ? 'the browser storage is full (quota exceeded)'
        : `browser storage is unavailable (${msg || name || 'unknown error'}; private browsing?)`;
  }

  private async run<T>(f: (db: IDBPDatabase) => Promise<T>): Promise<T> {
    if (!this.db) throw new Error(this.failure ?? 'storage is not open');
    try {
      const r = await f(this.db);
      this.failure = null;
      return r;
    } catch (e) {
      this.fail(e);
      throw new Error(this.failure!);
    }
  }

  saveProject(p: Project): Promise<void> {
    return this.run(async (db) => {
      const tx = db.transaction(['projects', 'meta'], 'readwrite');
      await Promise.all([tx.objectStore('projects').put(p), tx.objectStore('meta').put(p.id, 'current'), tx.done]);
    });
  }

  loadProject(id: string): Promise<unknown> {
    return this.run((db) => db.get('projects', id));
  }

  deleteProject(id: string): Promise<void> {
    return this.run(async (db) => {
      await db.delete('projects', id);
      await this.collectModels(db);
    });
  }

  async listProjects(): Promise<ProjectSummary[]> {
    return this.run(async (db) => {
      const all = (await db.getAll('projects')) as Project[];
      return all
        .map((p) => ({ id: String(p.id), name: String(p.name ?? 'Untitled'), modified: Number(p.modified) || 0 }))
        .sort((a, b) => b.modified - a.modified);
    });
  }

  currentId(): Promise<string | null> {
    return this.run(async (db) => ((await db.get('meta', 'current')) as string | undefined) ?? null);
  }

  putModel(m: StoredModel): Promise<void> {
    return this.run(async (db) => {
      if (!(await db.getKey('models', m.hash))) await db.put('models', m);
    });
  }

  getModel(hash: string): Promise<StoredModel | null> {
    return this.run(async (db) => ((await db.get('models', hash)) as StoredModel | undefined) ?? null);
  }

  /** Drop model files no project refers to any more. */
  private async collectModels(db: IDBPDatabase): Promise<void> {
    const used = new Set<string>();
    for (const p of (await db.getAll('projects')) as Project[]) if (p.modelHash) used.add(p.modelHash);
    for (const k of await db.getAllKeys('models')) if (!used.has(String(k))) await db.delete('models', k);
  }
}

/** SHA-256 of `bytes` as 64 hex digits. */
export async function sha256Hex(bytes: ArrayBuffer): Promise<string> {
  const d = await crypto.subtle.digest('SHA-256', bytes);
  return Array.from(new Uint8Array(d), (b) => b.toString(16).padStart(2, '0')).join('');
}
