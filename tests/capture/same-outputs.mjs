// Compares the navigation's outputs of one crane in two sets of captures, message by message,
// as bytes: what services fed a replay of a capture's inputs published, against what the
// services published when it was recorded. Advisories of standing still for want of poses
// (STOP_NO_POSE, phase 9) come from the advisor's wall clock and are left out.
//   node same-outputs.mjs CRANE A.mcap[,A2.mcap...] B.mcap[,B2.mcap...]
import { openCapture, xcdrCursor } from "./capture-reader.mjs";

const [crane, a, b] = process.argv.slice(2);
const topics = ["NavState", "NavCorrection", "FusedPose", "RailFix", "StopAdvisory"];

async function outputs(paths) {
  const byTopic = Object.fromEntries(topics.map((t) => [t, []]));
  for (const path of paths.split(",")) {
    const reader = await openCapture(path);
    for await (const m of reader.readMessages({ topics })) {
      const channel = reader.channelsById.get(m.channelId);
      if (channel.metadata.get("partition") !== crane) continue;
      if (channel.topic === "StopAdvisory" && phaseOf(m.data) === 9) continue;
      byTopic[channel.topic].push(Buffer.from(m.data).toString("hex"));
    }
  }
  return byTopic;
}

/// StopAdvisory's phase: the enum after crane_id, t_ns, input_t_ns and target_id, in XCDR1
/// little endian (monorail-record keeps what Cyclone sent), aligned from the body's start.
function phaseOf(data) {
  const c = xcdrCursor(data);
  c.string();  // crane_id
  c.i64();     // t_ns
  c.i64();     // input_t_ns
  c.string();  // target_id
  return c.u32();
}

const x = await outputs(a), y = await outputs(b);
let same = true;
for (const topic of topics) {
  let equal = 0;
  while (equal < Math.min(x[topic].length, y[topic].length) && x[topic][equal] === y[topic][equal]) ++equal;
  const ok = equal === x[topic].length && equal === y[topic].length && equal > 0;
  same = same && ok;
  console.log(`${topic}: ${x[topic].length} and ${y[topic].length} messages, the first ${equal} identical${ok ? "" : "  DIFFERENT"}`);
}
process.exit(same ? 0 : 1);
