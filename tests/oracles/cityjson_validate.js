// Validates JSON files against a JSON schema exactly as
//   ajv validate --spec=draft7 --strict=false -c ajv-formats -s SCHEMA -d FILE
// does, but compiles each schema once per machine instead of once per call: the first call runs
// `ajv compile` with the same options, which writes ajv's standalone validation code, and keeps it
// in node_modules/.cache/fenestra-ajv/ under the SHA-256 of the schema and the ajv-cli version.
// Compiling the 300 kB CityJSON 2.0 schema costs ~3.5 s of CPU; loading the compiled code ~0.5 s.
// Usage: node cityjson_validate.js SCHEMA FILE...
// Prints "FILE valid" or "FILE invalid" and ajv's errors; exit 0 if every file is valid, 1 if one is
// not, 2 if the schema does not compile or a file cannot be read.
"use strict";
const crypto = require("crypto");
const fs = require("fs");
const path = require("path");
const { execFileSync } = require("child_process");

const modules = path.join(__dirname, "node_modules");
const [schemaFile, ...files] = process.argv.slice(2);
if (!schemaFile || files.length === 0) {
  console.error("usage: node cityjson_validate.js SCHEMA FILE...");
  process.exit(2);
}

function compiledValidator(schema) {
  const cli = path.join(modules, "ajv-cli");
  const version = JSON.parse(fs.readFileSync(path.join(cli, "package.json"), "utf8")).version;
  let text;
  try {
    text = fs.readFileSync(schema);
  } catch (e) {
    console.error(`schema ${schema}: ${e.message}`);
    process.exit(2);
  }
  const key = crypto.createHash("sha256").update(version).update("\0").update(text).digest("hex");
  const dir = path.join(modules, ".cache", "fenestra-ajv");
  const cached = path.join(dir, key + ".js");
  if (!fs.existsSync(cached)) {
    fs.mkdirSync(dir, { recursive: true });
    // Several tests may compile at once: each writes its own file, the rename is atomic.
    const tmp = path.join(dir, `${key}.${process.pid}.tmp.js`);
    try {
      execFileSync(process.execPath, [path.join(cli, "dist", "index.js"), "compile", "--spec=draft7", "--strict=false",
        "-c", path.join(modules, "ajv-formats"), "-s", schema, "-o", tmp], { stdio: ["ignore", "ignore", "pipe"] });
    } catch (e) {
      console.error(`schema ${schema} does not compile: ${e.stderr ? e.stderr.toString() : e.message}`);
      process.exit(2);
    }
    fs.renameSync(tmp, cached);
  }
  const mod = require(cached);
  return mod.default || mod;
}

const validate = compiledValidator(schemaFile);
let allValid = true;
for (const file of files) {
  let data;
  try {
    data = JSON.parse(fs.readFileSync(file, "utf8"));
  } catch (e) {
    console.error(`${file}: cannot read or parse: ${e.message}`);
    process.exit(2);
  }
  if (validate(data)) {
    console.log(`${file} valid`);
  } else {
    allValid = false;
    console.log(`${file} invalid`);
    console.log(JSON.stringify(validate.errors, null, 2));
  }
}
process.exit(allValid ? 0 : 1);
