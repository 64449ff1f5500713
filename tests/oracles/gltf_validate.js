// Khronos glTF-Validator on one .glb/.gltf file: prints one JSON line
// {"errors": N, "warnings": N, "infos": N, "messages": [...], "info": {...}} and exits 0 when the
// file has no errors, 1 when it has, 2 when it cannot be read. Used by tests/io/test_city_model*.cpp.
const fs = require('fs');
'use strict';
const path = require('path');
const validator = require(path.join(__dirname, 'node_modules', 'gltf-validator'));
const file = process.argv[2];
let bytes;
try {
  bytes = new Uint8Array(fs.readFileSync(file));
} catch (e) {
  console.log(JSON.stringify({ error: String(e) }));
  process.exit(2);
}
validator.validateBytes(bytes, { uri: file, maxIssues: 50 }).then((report) => {
  const i = report.issues;
  console.log(JSON.stringify({
    errors: i.numErrors, warnings: i.numWarnings, infos: i.numInfos,
    messages: i.messages.map((m) => `${m.severity} ${m.code} ${m.pointer || ''}: ${m.message}`),
    info: report.info,
  }));
  process.exit(i.numErrors > 0 ? 1 : 0);
}, (e) => {
  console.log(JSON.stringify({ error: String(e) }));
  process.exit(2);
});
