// A Foxglove WebSocket client for the bridge test: connects as Foxglove/Lichtblick would,
// subscribes to the topics asked for, decodes each message with the ros2msg schema the
// server advertised (CDR) and prints one JSON line per event on stdout:
//   {"event":"serverInfo","name":...,"capabilities":[...]}
//   {"event":"advertise","topic":...,"encoding":"cdr","schemaName":...,"schemaEncoding":...}
//   {"event":"subscribed","topic":...}
//   {"event":"message","topic":...,"message":{...}}   (typed arrays as arrays, int64 as numbers)
//   {"event":"done"}
// It exits 0 once every topic gave its count of messages, 2 on --timeout (the missing topics on
// stderr), 1 on any other error.
//
// Usage: node foxglove_client.mjs --url ws://127.0.0.1:8765 --topics /map,/esni/pose:2
//          [--count 1] [--timeout 20] [--modules DIR]
// A topic's ":N" asks for N messages on it; others wait for --count.
// DIR holds the node_modules with @foxglove/ws-protocol, ws, @foxglove/rosmsg and
// @foxglove/rosmsg2-serialization (tools/js of the workspace by default).

import { createRequire } from 'node:module';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

function parseArgs(argv) {
  const args = { url: 'ws://127.0.0.1:8765', topics: [], count: 1, timeout: 20, modules: null };
  for (let i = 0; i < argv.length; i += 2) {
    const [key, value] = [argv[i], argv[i + 1]];
    if (value === undefined) throw new Error(`${key} needs a value`);
    if (key === '--url') args.url = value;
    else if (key === '--topics') args.topics = value.split(',').filter(Boolean).map(topicSpec);
    else if (key === '--count') args.count = Number(value);
    else if (key === '--timeout') args.timeout = Number(value);
    else if (key === '--modules') args.modules = value;
    else throw new Error(`unknown argument ${key}`);
  }
  if (args.topics.length === 0) throw new Error('--topics is required');
  return args;
}

// "/esni/pose:2": wait for two messages on /esni/pose; "/map": for --count.
function topicSpec(spec) {
  const match = /^(.*?)(?::(\d+))?$/.exec(spec);
  return { topic: match[1], count: match[2] === undefined ? null : Number(match[2]) };
}

// JSON for decoded ROS messages: typed arrays become arrays, bigints numbers.
function toJson(value) {
  return JSON.stringify(value, (_, v) => {
    if (typeof v === 'bigint') return Number(v);
    if (ArrayBuffer.isView(v)) return Array.from(v, (x) => (typeof x === 'bigint' ? Number(x) : x));
    return v;
  });
}

function emit(record) {
  process.stdout.write(toJson(record) + '\n');
}

function main() {
  const args = parseArgs(process.argv.slice(2));
  const here = path.dirname(fileURLToPath(import.meta.url));
  const modules = path.resolve(args.modules ?? path.join(here, '..', '..', '..', '..', 'tools', 'js'));
  const require = createRequire(path.join(modules, 'package.json'));
  const { FoxgloveClient } = require('@foxglove/ws-protocol');
  const WebSocket = require('ws');
  const { parse } = require('@foxglove/rosmsg');
  const { MessageReader } = require('@foxglove/rosmsg2-serialization');

  // foxglove-sdk answers only the subprotocol foxglove.sdk.v1 (foxglove.websocket.v1 gets 400).
  const client = new FoxgloveClient({ ws: new WebSocket(args.url, ['foxglove.sdk.v1']) });
  const expected = new Map(args.topics.map(({ topic, count }) => [topic, count ?? args.count]));
  const wanted = new Set(expected.keys());
  const received = new Map([...expected.keys()].map((topic) => [topic, 0]));
  const subscriptions = new Map(); // subscription id -> { topic, reader }
  let finished = false;

  const finish = (code, error) => {
    if (finished) return;
    finished = true;
    clearTimeout(timer);
    if (error) process.stderr.write(error + '\n');
    if (code === 0) emit({ event: 'done' });
    client.close();
    process.exitCode = code;
    // The socket's close handshake may linger; the output is complete, so leave now.
    setImmediate(() => process.exit(code));
  };
  const timer = setTimeout(() => {
    const missing = [...received].filter(([topic, n]) => n < expected.get(topic))
      .map(([topic, n]) => `${topic} (${n} of ${expected.get(topic)})`);
    finish(2, `timed out after ${args.timeout} s waiting for ${missing.join(', ')}`);
  }, args.timeout * 1000);

  client.on('error', (error) => finish(1, `websocket error: ${error?.message ?? error}`));
  client.on('close', (event) => {
    if (!finished) finish(1, `connection closed by the server (code ${event?.code})`);
  });
  client.on('serverInfo', (info) => {
    emit({ event: 'serverInfo', name: info.name, capabilities: info.capabilities });
  });
  client.on('advertise', (channels) => {
    for (const channel of channels) {
      emit({ event: 'advertise', topic: channel.topic, encoding: channel.encoding,
        schemaName: channel.schemaName, schemaEncoding: channel.schemaEncoding });
      if (!wanted.has(channel.topic)) continue;
      wanted.delete(channel.topic);
      if (channel.encoding !== 'cdr' || channel.schemaEncoding !== 'ros2msg') {
        finish(1, `${channel.topic}: expected cdr/ros2msg, got ${channel.encoding}/${channel.schemaEncoding}`);
        return;
      }
      const reader = new MessageReader(parse(channel.schema, { ros2: true }));
      subscriptions.set(client.subscribe(channel.id), { topic: channel.topic, reader });
      emit({ event: 'subscribed', topic: channel.topic });
    }
  });
  client.on('message', ({ subscriptionId, data }) => {
    const subscription = subscriptions.get(subscriptionId);
    if (subscription === undefined || finished) return;
    const bytes = new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
    emit({ event: 'message', topic: subscription.topic, message: subscription.reader.readMessage(bytes) });
    received.set(subscription.topic, received.get(subscription.topic) + 1);
    if ([...received].every(([topic, n]) => n >= expected.get(topic))) finish(0);
  });
}

try {
  main();
} catch (error) {
  process.stderr.write(`${error?.stack ?? error}\n`);
  process.exit(1);
}
