// gltf_validate.js — runs the Khronos glTF-Validator (npm package gltf-validator) on one .glb / .gltf file and
// prints one line "errors=N warnings=N infos=N hints=N" followed by each error and warning (code, pointer, message).
// Exit status: 0 when the report was made (whatever it says), 2 when the validator could not run.
// Used by tests/cli/gltf_validator_test.cpp (NODE_PATH must reach the package: `npm root -g`).
'use strict';
const fs = require('fs');
const path = require('path');
let validator;
try {
  validator = require('gltf-validator');
} catch (e) {
  console.error('gltf-validator is not installed (npm install -g gltf-validator)');
  process.exit(2);
}
const file = process.argv[2];
const data = new Uint8Array(fs.readFileSync(file));
validator
    .validateBytes(data, {
      uri: path.basename(file),
      maxIssues: 100,
      externalResourceFunction: (uri) => Promise.reject(new Error('external resource ' + uri)),
    })
    .then((report) => {
      const n = report.issues;
      console.log(`errors=${n.numErrors} warnings=${n.numWarnings} infos=${n.numInfos} hints=${n.numHints}`);
      for (const m of n.messages)
        if (m.severity <= 1) console.log(`${m.severity === 0 ? 'error' : 'warning'} ${m.code} ${m.pointer || ''} ${m.message}`);
    })
    .catch((e) => {
      console.error('validator failed: ' + e);
      process.exit(2);
    });
