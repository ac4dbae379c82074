// What crossing a chain's answer between threads would cost (README, "The chain itself
// still runs on the main thread"): the reports as JSON (parse), and arrays the size of the
// paper preset's (the record's 8 columns, the spectrogram, the two spectra) copied or
// transferred through a MessageChannel, timed in V8 (Node's), median of 200.
// usage: brakevib run --preset paper-cast-iron --json > r.json; node scripts/cross_bench.mjs r.json
import { readFileSync } from 'node:fs';
import { MessageChannel, receiveMessageOnPort } from 'node:worker_threads';
const json = readFileSync(process.argv[2], 'utf8');
const n = 200;
const med = (f) => { const t = []; for (let i = 0; i < n; i++) { const a = performance.now(); f(); t.push(performance.now() - a); } t.sort((x, y) => x - y); return t[n >> 1]; };
const make = () => [...Array(8)].map(() => new Float64Array(28320).map(Math.random))
  .concat([new Float64Array(124 * 1025).map(Math.random), new Float64Array(46930).map(Math.random)]);
const arrays = make();
const bytes = arrays.reduce((s, a) => s + a.byteLength, 0);
const { port1, port2 } = new MessageChannel();
const post = (msg, transfer) => { port1.postMessage(msg, transfer); return receiveMessageOnPort(port2).message; };
console.log(`reports JSON ${json.length} B: JSON.parse ${med(() => JSON.parse(json)).toFixed(3)} ms`);
console.log(`reports as a message (structured clone of the parsed object): ${med(() => post(JSON.parse(json))).toFixed(3)} ms incl. parse`);
console.log(`arrays ${(bytes / 1e6).toFixed(2)} MB copied through a port: ${med(() => post(arrays)).toFixed(3)} ms`);
console.log(`arrays transferred (fresh buffers each time): ${med(() => { const a = arrays.map((x) => x.slice()); return post(a, a.map((x) => x.buffer)); }).toFixed(3)} ms incl. the slice copies`);
console.log(`the slice copies alone: ${med(() => arrays.map((x) => x.slice())).toFixed(3)} ms`);
