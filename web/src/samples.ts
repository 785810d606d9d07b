// Bundled sample models (public/samples/index.json).

export type Sample = { id: string; name: string; file: string; credit: string; license: string; faces?: number; cage?: string };

/** Validate the sample index: a list of entries with string fields and a file name without path tricks. */
export function parseSampleIndex(json: unknown): Sample[] {
  if (!Array.isArray(json)) throw new Error('sample index is not a list');
  return json.map((s, i) => {
    const e = s as Record<string, unknown>;
    for (const k of ['id', 'name', 'file', 'credit', 'license']) {
      if (typeof e[k] !== 'string' || !(e[k] as string).length) throw new Error(`sample ${i + 1}: missing ${k}`);
    }
    if (!/^[\w.-]+$/.test(e.file as string)) throw new Error(`sample ${i + 1}: bad file name`);
    if (e.cage !== undefined && (typeof e.cage !== 'string' || !/^[\w.-]+$/.test(e.cage))) {
      throw new Error(`sample ${i + 1}: bad cage file name`);
    }
    return e as unknown as Sample;
  });
}

export async function loadSampleIndex(base: string): Promise<Sample[]> {
  const r = await fetch(new URL('samples/index.json', base));
  if (!r.ok) throw new Error(`could not load the sample list (${r.status})`);
  return parseSampleIndex(await r.json());
}
