// What the capture scripts share: a capture opened with @mcap/core's indexed reader, and a
// cursor over the leading fields of a sample as monorail-record keeps it (what Cyclone sent:
// XCDR1 little endian, each field aligned to its size from the body's start, after the 4-byte
// encapsulation header).
import { readFile } from "node:fs/promises";
import { McapIndexedReader } from "@mcap/core";
import { decompress } from "fzstd";

const decompressHandlers = { zstd: (buffer, size) => decompress(buffer, new Uint8Array(Number(size))) };

export async function openCapture(path) {
  const bytes = new Uint8Array(await readFile(path));
  return McapIndexedReader.Initialize({
    readable: { size: async () => BigInt(bytes.length), read: async (o, l) => bytes.subarray(Number(o), Number(o + l)) },
    decompressHandlers,
  });
}

export function xcdrCursor(data) {
  const view = new DataView(data.buffer, data.byteOffset + 4, data.byteLength - 4);
  let at = 0;
  return {
    string() { at = (at + 3) & ~3; const n = view.getUint32(at, true); at += 4 + n; },
    i64() { at = (at + 7) & ~7; const v = view.getBigInt64(at, true); at += 8; return v; },
    u32() { at = (at + 3) & ~3; const v = view.getUint32(at, true); at += 4; return v; },
  };
}
