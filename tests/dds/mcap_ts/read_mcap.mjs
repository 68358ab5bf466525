// Reads an MCAP file with the official TypeScript reader (@mcap/core), both
// through its index (McapIndexedReader: footer, summary, chunk indexes,
// message indexes) and linearly with CRC validation (McapStreamReader), and
// prints what it found as one JSON object.
import { readFile } from "node:fs/promises";
import { McapIndexedReader, McapStreamReader } from "@mcap/core";

const path = process.argv[2];
const bytes = new Uint8Array(await readFile(path));
const readable = {
  size: async () => BigInt(bytes.byteLength),
  read: async (offset, size) => bytes.subarray(Number(offset), Number(offset + size)),
};
const indexed = await McapIndexedReader.Initialize({ readable });
const channels = {};
for (const [id, ch] of indexed.channelsById) {
  const schema = indexed.schemasById.get(ch.schemaId);
  channels[ch.topic] = {
    id,
    messageEncoding: ch.messageEncoding,
    schemaName: schema?.name,
    schemaEncoding: schema?.encoding,
    schemaHasType: schema ? new TextDecoder().decode(schema.data).includes("struct") : false,
    indexedCount: 0,
    streamCount: 0,
    statisticsCount: Number(indexed.statistics?.channelMessageCounts.get(id) ?? -1n),
  };
}
const byId = new Map([...indexed.channelsById].map(([id, ch]) => [id, ch.topic]));
for await (const message of indexed.readMessages({ validateCrcs: true })) {
  channels[byId.get(message.channelId)].indexedCount += 1;
}
const stream = new McapStreamReader({ validateCrcs: true });
stream.append(bytes);
let records = 0;
for (let record; (record = stream.nextRecord()); ) {
  records += 1;
  if (record.type === "Message") channels[byId.get(record.channelId)].streamCount += 1;
}
const found = {
  channels,
  messageCount: Number(indexed.statistics?.messageCount ?? -1n),
  chunkCount: indexed.chunkIndexes.length,
  streamDone: stream.done(),
  records,
};
console.log(JSON.stringify(found));

// With a second argument (the JSON summary printed by `coilsim record --json`),
// compare and exit 1 on any difference.
if (process.argv[3]) {
  const recorded = JSON.parse(await readFile(process.argv[3], "utf8"));
  const problems = [];
  if (found.messageCount !== recorded.messages) problems.push(`message count ${found.messageCount} != ${recorded.messages}`);
  if (!found.streamDone) problems.push("the stream reader did not reach the end of the file");
  if (found.chunkCount < 1) problems.push("no chunk index");
  for (const [topic, count] of Object.entries(recorded.channels)) {
    const ch = channels[topic];
    if (!ch) { problems.push(`channel ${topic} missing`); continue; }
    for (const key of ["indexedCount", "streamCount", "statisticsCount"]) {
      if (ch[key] !== count) problems.push(`${topic}: ${key} ${ch[key]} != ${count}`);
    }
    if (ch.messageEncoding !== "cdr" || ch.schemaEncoding !== "omgidl" || !ch.schemaHasType ||
        !ch.schemaName.startsWith("coilsim::msg::")) {
      problems.push(`${topic}: encodings ${ch.messageEncoding} / ${ch.schemaEncoding} / ${ch.schemaName}`);
    }
  }
  if (Object.keys(channels).length !== Object.keys(recorded.channels).length) problems.push("channel count differs");
  if (problems.length > 0) {
    console.error(problems.join("\n"));
    process.exit(1);
  }
  console.error("@mcap/core reads the recording: channels, schemas and message counts match");
}
