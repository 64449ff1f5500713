// Independent LAZ decoder for the tests and bench_laz: decodes a .laz file with laz-perf (npm,
// WebAssembly) and prints one JSON line: {"points", "pointLength", "format", "sha256", "seconds",
// "cpuSeconds"} where sha256 is of all point records in file order, seconds is the decode time alone
// (wall clock) and cpuSeconds the CPU time of the process during it (user + system; on a loaded
// machine the fairer comparison, as it leaves out the time other processes had the core).
// Usage: node laz_decode.js FILE.laz [RAW_OUT]   (RAW_OUT: also write the raw records there)
'use strict';
const fs = require('fs');
const crypto = require('crypto');
const path = require('path');
const { createLazPerf } = require(path.join(__dirname, 'node_modules', 'laz-perf'));

(async () => {
  const file = process.argv[2];
  const rawOut = process.argv[3];
  const bytes = fs.readFileSync(file);
  const lp = await createLazPerf();
  const filePtr = lp._malloc(bytes.length);
  lp.HEAPU8.set(bytes, filePtr);
  const laszip = new lp.LASZip();
  laszip.open(filePtr, bytes.length);
  const count = laszip.getCount();
  const len = laszip.getPointLength();
  const format = laszip.getPointFormat();
  const pointPtr = lp._malloc(len);
  const hash = crypto.createHash('sha256');
  const out = rawOut ? Buffer.alloc(count * len) : null;
  // Hashing per point would dominate the timing: collect blocks of records, hash outside the clock.
  const block = Buffer.alloc(Math.min(count, 65536) * len);
  let seconds = 0;
  let cpuMicros = 0;
  for (let done = 0; done < count;) {
    const n = Math.min(count - done, 65536);
    const t0 = process.hrtime.bigint();
    const c0 = process.cpuUsage();
    for (let i = 0; i < n; ++i) {
      laszip.getPoint(pointPtr);
      block.set(lp.HEAPU8.subarray(pointPtr, pointPtr + len), i * len);
    }
    const c1 = process.cpuUsage(c0);
    seconds += Number(process.hrtime.bigint() - t0) / 1e9;
    cpuMicros += c1.user + c1.system;
    hash.update(block.subarray(0, n * len));
    if (out) block.copy(out, done * len, 0, n * len);
    done += n;
  }
  if (out) fs.writeFileSync(rawOut, out);
  laszip.delete();
  lp._free(pointPtr);
  lp._free(filePtr);
  console.log(JSON.stringify({ points: count, pointLength: len, format, sha256: hash.digest('hex'), seconds, cpuSeconds: cpuMicros / 1e6 }));
})().catch((e) => {
  console.error('laz_decode.js: ' + (e && e.message ? e.message : e));
  process.exit(1);
});
