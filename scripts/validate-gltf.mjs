// Validate a .glb / .gltf with the Khronos glTF validator (npm gltf-validator).
// Usage: node scripts/validate-gltf.mjs FILE.glb
// Prints the summary (errors / warnings / infos / hints and each message); exits 1 when numErrors > 0,
// 2 when the file cannot be read or the validator cannot parse it at all.
import { readFileSync } from 'node:fs';
import { basename } from 'node:path';
import validator from 'gltf-validator';

const file = process.argv[2];
if (!file) {
  console.error('usage: node scripts/validate-gltf.mjs FILE.glb');
  process.exit(2);
}
let bytes;
try {
  bytes = new Uint8Array(readFileSync(file));
} catch (e) {
  console.error(`${file}: ${e.message}`);
  process.exit(2);
}
try {
  const report = await validator.validateBytes(bytes, {
    uri: basename(file),
    maxIssues: 200,
    externalResourceFunction: () => Promise.reject(new Error('external resources are not supported')),
  });
  const s = report.issues;
  console.log(
    `${basename(file)}: ${s.numErrors} errors, ${s.numWarnings} warnings, ${s.numInfos} infos, ${s.numHints} hints` +
      ` (glTF validator ${report.validatorVersion})`,
  );
  const severity = ['error', 'warning', 'info', 'hint'];
  for (const m of s.messages) {
    console.log(`  ${severity[m.severity] ?? m.severity} ${m.code}${m.pointer ? ' at ' + m.pointer : ''}: ${m.message}`);
  }
  process.exit(s.numErrors > 0 ? 1 : 0);
} catch (e) {
  console.error(`${file}: the validator could not read it: ${e}`);
  process.exit(2);
}
