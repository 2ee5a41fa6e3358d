// Judges what monorail-imu published from a serial KVH 1750 (monorail-probe imu-batches)
// against what monorail-kvh-emulator sent (its log) and the IMU file it played. Exits 1 with
// the reason on the first failure; prints the figures it measured.
import { readFileSync } from "node:fs";

const args = Object.fromEntries(
  process.argv.slice(2).reduce((pairs, word, i, all) => {
    if (word.startsWith("--")) pairs.push([word.slice(2), all[i + 1]]);
    return pairs;
  }, []),
);
const rows = (path) =>
  readFileSync(path, "utf8").trim().split("\n").slice(1).map((line) => line.split(","));
const every = (name) => (args[name] === undefined ? 0 : Number(args[name]));

const file = rows(args.imu).map((r) => r.slice(1, 7).map((v) => Math.fround(Number(v))));
const sent = rows(args.sent).map((r) => ({
  k: Number(r[0]),
  sampled_ns: BigInt(r[1]),
  written_ns: BigInt(r[2]),
}));
const published = rows(args.published).map((r) => ({
  flags: Number(r[1]),
  t_ns: BigInt(r[2]),
  values: r.slice(3, 9).map(Number),
  taken_ns: BigInt(r[9]),
}));
const periodNs = 1e9 / Number(args.rate);
const corrupted = (k) => every("corrupt-every") > 0 && (k + 1) % every("corrupt-every") === 0;
const GAP = 2, FAULT = 1;
let failures = 0;
const fail = (what) => { console.error(`check-serial-imu: ${what}`); failures += 1; };

// Which frame each published sample is: the first at or after the last one whose numbers are
// the file's, rounded to the frame's floats (printed with 9 digits, a float's round trip).
const same = (a, b) => a.every((v, i) => Math.abs(v - b[i]) <= Math.abs(b[i]) * 1e-7);
let k = 0;
for (const sample of published) {
  while (k < file.length && !same(sample.values, file[k])) k += 1;
  if (k === file.length) { fail(`a published sample matches no frame: ${sample.values}`); break; }
  sample.k = k;
  k += 1;
}
const publishedFrames = new Set(published.map((s) => s.k));
if (publishedFrames.size !== published.length) fail("a frame was published twice");

// Every intact frame sent after the reader opened is published; but the last frame in the line
// when the cable was pulled is lost with it, and after the cable went back in, the reader's
// back-off (at most 2 s) may miss the first.
const reopenedAt = every("reopen-at");
const closedS = Number(args["closed-s"] ?? 0);
const missedAfterReplug = (k) => reopenedAt > 0 && k >= reopenedAt &&
  (k - reopenedAt) * periodNs < (closedS + 2.2) * 1e9;
const firstPublished = published.length ? published[0].k : 0;
let missing = 0;
for (const { k } of sent) {
  if (k < firstPublished || corrupted(k) || publishedFrames.has(k) || missedAfterReplug(k)) continue;
  missing += 1;
  if (missing <= 5) fail(`intact frame ${k} was sent but not published`);
}

// Flags: a gap before every sample whose predecessor frame was not published, a sensor fault
// exactly on the frame that failed its test.
for (let i = 1; i < published.length; i += 1) {
  const gapBefore = published[i].k !== published[i - 1].k + 1;
  if (gapBefore !== ((published[i].flags & GAP) !== 0)) {
    fail(`frame ${published[i].k}: gap flag ${published[i].flags & GAP}, gap ${gapBefore}`);
  }
  const faulty = published[i].k === every("fault-at") && args["fault-at"] !== undefined;
  if (faulty !== ((published[i].flags & FAULT) !== 0)) fail(`frame ${published[i].k}: fault flag`);
}

// Stamps: uniform between consecutive frames (the fitted period within 200 ppm of nominal,
// slewed by at most 500 ppm), and following the device's sample instants, where the raw
// arrival times carry the line's and the scheduler's jitter.
let worstStep = 0;
for (let i = 1; i < published.length; i += 1) {
  const frames = published[i].k - published[i - 1].k;
  const step = Number(published[i].t_ns - published[i - 1].t_ns) / (frames * periodNs) - 1;
  if (frames < Number(args.rate) / 10) worstStep = Math.max(worstStep, Math.abs(step));
}
if (worstStep > 701e-6) fail(`a stamp's step is ${(worstStep * 1e6).toFixed(0)} ppm off`);
// The jitter is judged after each stream's first 5 s, when the fit has settled.
const sentOf = new Map(sent.map((s) => [s.k, s]));
const stampErrors = [], arrivalErrors = [], latencies = [];
let streamStart = published.length ? published[0].k : 0;
for (let i = 0; i < published.length; i += 1) {
  const s = published[i];
  if (i > 0 && s.k - published[i - 1].k > Number(args.rate)) streamStart = s.k;
  const frame = sentOf.get(s.k);
  if (frame === undefined) continue;
  latencies.push(Number(s.taken_ns - frame.written_ns) / 1e6);
  if ((s.k - streamStart) * periodNs <= 5e9) continue;
  stampErrors.push(Number(s.t_ns - frame.sampled_ns) / 1e3);
  arrivalErrors.push(Number(frame.written_ns - frame.sampled_ns) / 1e3);
}
const quantile = (values, q) => {
  const sorted = [...values].sort((a, b) => a - b);
  return sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))];
};
const mean = (v) => v.reduce((a, b) => a + b, 0) / v.length;
const spread = (v) => Math.sqrt(mean(v.map((x) => (x - mean(v)) ** 2)));
if (stampErrors.length < 100) fail(`too few settled stamps: ${stampErrors.length}`);
if (failures > 0) process.exit(1);
console.log(
  `frames sent ${sent.length}, published ${published.length}; ` +
    `stamp minus sample instant: mean ${mean(stampErrors).toFixed(1)} us, ` +
    `spread ${spread(stampErrors).toFixed(1)} us (the frames' writes: ` +
    `spread ${spread(arrivalErrors).toFixed(1)} us, p99 ${quantile(arrivalErrors, 0.99).toFixed(1)} us); ` +
    `write to taken on DDS: p50 ${quantile(latencies, 0.5).toFixed(3)} ms, ` +
    `p99 ${quantile(latencies, 0.99).toFixed(3)} ms, spread ${(spread(latencies) * 1e3).toFixed(1)} us`,
);
