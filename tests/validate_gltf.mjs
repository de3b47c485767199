// Runs the Khronos glTF validator (npm gltf-validator) on a .gltf and its external files.
// Usage: node validate_gltf.mjs MODULE_DIR FILE.gltf   (MODULE_DIR: where gltf-validator is installed)
// Exits 0 when the report has no errors; prints the counts and every message that is not info.
import { createRequire } from 'module';
import fs from 'fs';
import path from 'path';

const [moduleDir, file] = process.argv.slice(2);
const require = createRequire(path.join(path.resolve(moduleDir), 'package.json'));
const validator = require('gltf-validator');
const dir = path.dirname(file);
const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
  uri: path.basename(file),
  maxIssues: 200,
  externalResourceFunction: (uri) => new Promise((resolve, reject) => {
    const p = path.resolve(dir, decodeURIComponent(uri));
    if (!p.startsWith(path.resolve(dir) + path.sep)) return reject(new Error(`${uri} leaves the scene's directory`));
    fs.readFile(p, (err, data) => (err ? reject(err) : resolve(new Uint8Array(data))));
  }),
});
const issues = report.issues;
for (const m of issues.messages) if (m.severity < 2) console.log(`${m.severity === 0 ? 'error' : 'warning'} ${m.code} at ${m.pointer}: ${m.message}`);
console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ${issues.numInfos} infos, ${issues.numHints} hints`);
process.exit(issues.numErrors === 0 ? 0 : 1);
