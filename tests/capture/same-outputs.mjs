// Compares the navigation's outputs of one crane in two sets of captures, message by message,
// as bytes: what services fed a replay of a capture's inputs published, against what the
// services published when it was recorded. Advisories of standing still for want of poses
// (STOP_NO_POSE, phase 9) come from the advisor's wall clock and are left out.
//   node same-outputs.mjs CRANE A.mcap[,A2.mcap...] B.mcap[,B2.mcap...]
import { readFile } from "node:fs/promises";
import { McapIndexedReader } from "@mcap/core";
import { decompress } from "fzstd";

const [crane, a, b] = process.argv.slice(2);
const topics = ["NavState", "NavCorrection", "FusedPose", "RailFix", "StopAdvisory"];
const decompressHandlers = { zstd: (buffer, size) => decompress(buffer, new Uint8Array(Number(size))) };

async function outputs(paths) {
  const byTopic = Object.fromEntries(topics.map((t) => [t, []]));
  for (const path of paths.split(",")) {
    const bytes = new Uint8Array(await readFile(path));
    const reader = await McapIndexedReader.Initialize({
      readable: { size: async () => BigInt(bytes.length), read: async (o, l) => bytes.subarray(Number(o), Number(o + l)) },
      decompressHandlers,
    });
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
  const view = new DataView(data.buffer, data.byteOffset + 4, data.byteLength - 4);
  let at = 0;
  const string = () => { at = (at + 3) & ~3; const n = view.getUint32(at, true); at += 4 + n; };
  string();                       // crane_id
  at = (at + 7) & ~7; at += 16;   // t_ns, input_t_ns
  string();                       // target_id
  at = (at + 3) & ~3;
  return view.getUint32(at, true);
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
