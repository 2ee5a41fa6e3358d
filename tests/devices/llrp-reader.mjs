// A fixed UHF reader for the tests, played by llrpjs (an LLRP implementation the project did
// not write): it listens on loopback, announces each connection, answers the client's setup,
// checks with llrpjs's own decoder that the client's ROSpec asks for what the navigation needs,
// and then reports the reads of a simulated run's rfid.csv at their times: the read at file
// time t at CLOCK_MONOTONIC start + (t - t0), stamped with the reader's UTC clock, which runs
// --clock-offset-s ahead of the host's. One report per read, as a reader reports each tag read.
// Faults: --malformed-at T sends, at file time T, a report whose one TagReportData has no EPC;
// --drop-at T reboots the reader at file time T: the connection closed, nothing listening for
// 2 s (the client reconnects; reads until it has set up again are lost, as they would be).
// With --flood RATE --seconds S instead of --rfid, it reports RATE reads a second of five tags
// for S seconds once the client has set up, each stamped when sent: the LLRP service's
// throughput and latency (tests/devices/llrp-bench).
// Usage: node llrp-reader.mjs --port P --rfid rfid.csv --start-at NS --t0 S
//        [--clock-offset-s X] [--malformed-at T] [--drop-at T] [--log FILE]
//        node llrp-reader.mjs --port P --flood RATE --seconds S
import { readFileSync, writeFileSync } from "node:fs";
import llrpjs from "llrpjs";

const { LLRPCore, LLRPServer } = llrpjs;
const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].slice(2)] = process.argv[i + 1];
const startAt = BigInt(args["start-at"] ?? 0);
const t0 = Number(args.t0 ?? 0);
const clockOffsetUs = BigInt(Math.round(Number(args["clock-offset-s"] ?? 0) * 1e6));
const reads = (args.rfid ? readFileSync(args.rfid, "utf8").trim().split("\n").slice(1) : [])
  .map((line) => line.split(","))
  .map(([t, , epc, antenna, rssi]) => ({ t: Number(t), epc, antenna: Number(antenna), rssi: Number(rssi) }));

const monotonicNs = () => process.hrtime.bigint();  // CLOCK_MONOTONIC on Linux
// The reader's UTC clock: the host's at the start, to the microsecond, plus the offset, running
// on at the host's monotonic rate.
const baseNs = monotonicNs();
const baseUtcUs = BigInt(Math.round((performance.timeOrigin + performance.now()) * 1000));
const utcUsAt = (monotonic) => baseUtcUs + clockOffsetUs + (monotonic - baseNs) / 1000n;
const dueNs = (t) => startAt + BigInt(Math.round((t - t0) * 1e9));

let reader;
let running = false;
let connections = 0;
const sent = [];
const problems = [];
const success = (type) => reader.send(new LLRPCore[type]({
  data: { LLRPStatus: { StatusCode: "M_Success", ErrorDescription: "" } },
}));

// The keepalives the client asked for, and its answers.
let keepalives;
let keepalivesSent = 0;
let keepalivesAnswered = 0;

/// A reader listening on the port, with its answers to the client's setup.
function listen() {
  const server = new LLRPServer({ host: "127.0.0.1", port: Number(args.port) });
  server.on("connection", () => {
    connections += 1;
    reader.send(new LLRPCore.READER_EVENT_NOTIFICATION({
      data: { ReaderEventNotificationData: {
        UTCTimestamp: { Microseconds: utcUsAt(monotonicNs()) },
        ConnectionAttemptEvent: { Status: "Success" },
      } },
    }));
  });
  server.on("disconnect", () => {
    running = false;
    clearInterval(keepalives);
  });
  server.on("error", (error) => console.error(`llrp-reader: socket: ${error.message}`));
  server.on("DELETE_ROSPEC", () => success("DELETE_ROSPEC_RESPONSE"));
  server.on("SET_READER_CONFIG", (message) => {
    const spec = message.toLLRPData().data.KeepaliveSpec;
    if (spec?.KeepaliveTriggerType !== "Periodic") problems.push("no periodic KeepaliveSpec asked for");
    clearInterval(keepalives);
    keepalives = setInterval(() => {
      keepalivesSent += 1;
      reader.send(new LLRPCore.KEEPALIVE({ id: 1000 + keepalivesSent })).catch(() => {});
    }, Number(spec?.PeriodicTriggerValue ?? 5000));
    success("SET_READER_CONFIG_RESPONSE");
  });
  server.on("KEEPALIVE_ACK", () => { keepalivesAnswered += 1; });
  server.on("ENABLE_ROSPEC", () => success("ENABLE_ROSPEC_RESPONSE"));
  server.on("START_ROSPEC", () => { success("START_ROSPEC_RESPONSE"); running = true; });
  server.on("ADD_ROSPEC", (message) => {
    checkRoSpec(message.toLLRPData().data.ROSpec);
    success("ADD_ROSPEC_RESPONSE");
  });
  server.listen();
  return server;
}

/// What the navigation needs of the inventory: it starts at once, reports every tag read, with
/// its antenna, peak RSSI and first-seen time.
function checkRoSpec(spec) {
  const expect = (what, value, wanted) => {
    if (value !== wanted) problems.push(`ROSpec ${what}: ${value}, expected ${wanted}`);
  };
  expect("start trigger", spec.ROBoundarySpec.ROSpecStartTrigger.ROSpecStartTriggerType, "Immediate");
  expect("report trigger", spec.ROReportSpec.ROReportTrigger, "Upon_N_Tags_Or_End_Of_ROSpec");
  expect("report N", spec.ROReportSpec.N, 1);
  const selector = spec.ROReportSpec.TagReportContentSelector;
  for (const flag of ["EnableAntennaID", "EnablePeakRSSI", "EnableFirstSeenTimestamp"]) {
    expect(flag, Boolean(selector[flag]), true);
  }
  expect("protocol", spec.AISpec.InventoryParameterSpec.ProtocolID, "EPCGlobalClass1Gen2");
}

const report = (read) => new LLRPCore.RO_ACCESS_REPORT({ data: { TagReportData: {
  EPC_96: { EPC: read.epc },
  AntennaID: { AntennaID: read.antenna },
  PeakRSSI: { PeakRSSI: Math.round(read.rssi) },  // LLRP's PeakRSSI: whole dBm
  FirstSeenTimestampUTC: { Microseconds: utcUsAt(dueNs(read.t)) },
  LastSeenTimestampUTC: { Microseconds: utcUsAt(dueNs(read.t)) },
  TagSeenCount: { TagCount: 1 },
} } });

// RO_ACCESS_REPORT (61), one TagReportData (240) holding only an AntennaID (TV 1).
const malformedReport = Buffer.from([0x04, 61, 0, 0, 0, 17, 0, 0, 0, 99, 0, 240, 0, 7, 0x81, 0, 1]);

const sleepUntil = async (ns) => {
  for (;;) {
    const left = ns - monotonicNs();
    if (left <= 0n) return;
    await new Promise((resolve) => setTimeout(resolve, Math.max(0, Number(left / 1000000n) - 1)));
    if (ns - monotonicNs() < 1000000n) while (monotonicNs() < ns);  // the last ms spun
  }
};

async function play() {
  const events = reads.map((read) => ({ t: read.t, read }));
  if (args["malformed-at"]) events.push({ t: Number(args["malformed-at"]), malformed: true });
  if (args["drop-at"]) events.push({ t: Number(args["drop-at"]), drop: true });
  events.sort((a, b) => a.t - b.t);
  for (const event of events) {
    await sleepUntil(dueNs(event.t));
    if (event.drop) {
      await reader.close();
      await new Promise((resolve) => setTimeout(resolve, 2000));
      reader = listen();
      continue;
    }
    if (!running) continue;  // no client set up: the read goes unreported
    if (event.malformed) {
      reader._tcp.write(malformedReport);
      continue;
    }
    await reader.send(report(event.read));
    sent.push(`${event.read.t},${event.read.epc}`);
  }
  await new Promise((resolve) => setTimeout(resolve, 1000));
  if (args.log) writeFileSync(args.log, `t,epc\n${sent.join("\n")}\n`);
  console.log(`llrp-reader: ${sent.length} of ${reads.length} reads reported, ${connections} ` +
    `connections, ${keepalivesAnswered} of ${keepalivesSent} keepalives answered`);
  if (keepalivesSent === 0 || keepalivesAnswered < keepalivesSent - 1) {
    problems.push("keepalives not answered");
  }
  for (const problem of problems) console.error(`llrp-reader: ${problem}`);
  await reader.close();
  process.exit(problems.length > 0 ? 1 : 0);
}

/// RATE reports a second, each of one read stamped as it is sent, for S seconds.
async function flood() {
  while (!running) await new Promise((resolve) => setTimeout(resolve, 10));
  const rate = Number(args.flood);
  const start = monotonicNs();
  const count = Math.round(rate * Number(args.seconds));
  for (let i = 0; i < count && running; i += 1) {
    await sleepUntil(start + BigInt(Math.round((i * 1e9) / rate)));
    const now = utcUsAt(monotonicNs());
    await reader.send(new LLRPCore.RO_ACCESS_REPORT({ data: { TagReportData: {
      EPC_96: { EPC: `E2801160600000000000000${1 + (i % 5)}` },
      AntennaID: { AntennaID: 1 },
      PeakRSSI: { PeakRSSI: -50 },
      FirstSeenTimestampUTC: { Microseconds: now },
      LastSeenTimestampUTC: { Microseconds: now },
      TagSeenCount: { TagCount: 1 },
    } } }));
    sent.push(i);
  }
  const late = Number(monotonicNs() - start) / 1e9 - count / rate;
  console.log(`llrp-reader: ${sent.length} reads sent at ${rate} a second, ${late.toFixed(3)} s behind`);
  await new Promise((resolve) => setTimeout(resolve, 2000));
  await reader.close();
  process.exit(0);
}

reader = listen();
if (args.flood) flood(); else play();
