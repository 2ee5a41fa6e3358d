// Where the services' latency goes, hop by hop, from a capture's source timestamps (one clock
// on one machine): ImuBatch to the NavState, the FusedPose and the StopAdvisory that reflect
// its sample (matched by their input_t_ns). Batches of one sample, as the benchmark sends.
// Also how often the SINS had to wait for the fusion's correction of the update before (it
// takes it before the next update), and its own time from the later of the two to its state.
//   node latency-hops.mjs CAPTURE.mcap CRANE
import { openCapture, xcdrCursor } from "./capture-reader.mjs";
const [path, crane] = process.argv.slice(2);
const reader = await openCapture(path);
const imu = new Map(), nav = new Map(), pose = new Map(); const adv = [];
const updates = [], corrections = new Map();  // NavStates in order; corrections by run:sequence
for await (const m of reader.readMessages({ topics: ["ImuBatch", "NavState", "NavCorrection", "FusedPose", "StopAdvisory"] })) {
  const channel = reader.channelsById.get(m.channelId);
  if (channel.metadata.get("partition") !== crane || channel.metadata.get("monorail.sample") !== "data") continue;
  const c = xcdrCursor(m.data); c.string();
  const pub = m.publishTime;
  if (channel.topic === "ImuBatch") {
    c.i64();                                    // sequence_number
    imu.set(c.i64(), pub);                      // sensor_t_ns: its (one) sample's time
  } else if (channel.topic === "NavCorrection") {
    const run = c.i64(), sequence = c.i64();    // of the NavState answered
    corrections.set(`${run}:${sequence}`, pub);
  } else if (channel.topic === "NavState" || channel.topic === "FusedPose") {
    const run = c.i64(), sequence = c.i64();
    c.i64();                                    // t_ns
    const input = c.i64();
    const map = channel.topic === "NavState" ? nav : pose;
    if (!map.has(input)) map.set(input, pub);
    if (channel.topic === "NavState") updates.push({ run, sequence, input, pub });
  } else {
    c.i64();                                    // t_ns
    adv.push([c.i64(), pub]);                   // input_t_ns
  }
}
const hops = { sins: [], fusion: [], advisor: [], total: [] };
for (const [input, pub] of adv) {
  if (!imu.has(input) || !nav.has(input) || !pose.has(input)) continue;
  const i = imu.get(input), n = nav.get(input), p = pose.get(input);
  hops.sins.push(Number(n - i) / 1e3);
  hops.fusion.push(Number(p - n) / 1e3);
  hops.advisor.push(Number(pub - p) / 1e3);
  hops.total.push(Number(pub - i) / 1e3);
}
const q = (v, p) => {
  const s = [...v].sort((a, b) => a - b);
  return s.length ? s[Math.min(s.length - 1, Math.max(0, Math.ceil(p * s.length) - 1))] : 0;
};
for (const [k, v] of Object.entries(hops)) {
  console.log(`${k.padEnd(8)} n ${v.length} p50 ${q(v, .5).toFixed(0)} us p90 ${q(v, .9).toFixed(0)} us ` +
              `p99 ${q(v, .99).toFixed(0)} us max ${q(v, 1).toFixed(0)} us`);
}
// Of the advisories over the total p99: which hop took most.
const p99 = q(hops.total, .99); const worst = { sins: 0, fusion: 0, advisor: 0 };
hops.total.forEach((t, j) => { if (t < p99) return; const m = ["sins", "fusion", "advisor"].reduce((a, b) => hops[a][j] >= hops[b][j] ? a : b); worst[m]++; });
console.log("slowest hop of the advisories at or over the p99:", JSON.stringify(worst));

// Each update after the first of a run: its batch, and the correction of the update before.
const waits = [], own = [];
let updatesSeen = 0;
for (let k = 1; k < updates.length; ++k) {
  const before = updates[k - 1], update = updates[k];
  if (before.run !== update.run || update.sequence !== before.sequence + 1n) continue;
  const batch = imu.get(update.input), correction = corrections.get(`${before.run}:${before.sequence}`);
  if (batch === undefined || correction === undefined) continue;
  ++updatesSeen;
  if (correction > batch) waits.push(Number(correction - batch) / 1e3);
  own.push(Number(update.pub - (correction > batch ? correction : batch)) / 1e3);
}
console.log(`SINS: the correction before came after the batch in ${waits.length} of ${updatesSeen} updates ` +
            `(wait p50 ${q(waits, .5).toFixed(0)} us, p99 ${q(waits, .99).toFixed(0)} us); from the later ` +
            `of the two to the NavState p50 ${q(own, .5).toFixed(0)} us, p90 ${q(own, .9).toFixed(0)} us, ` +
            `p99 ${q(own, .99).toFixed(0)} us`);
