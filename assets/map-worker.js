// A worker of the page (src/web/workers.rs, src/web/diagram_worker.rs): the page's own
// wasm module, started from the glue's URL and the compiled module the page sends
// first. It computes the map cells it is sent (`map_cells`) and sends their values
// back, or steps a steady-state diagram (`DiagramRun`) in slices, sending its progress
// and snapshots, until a newer diagram (or a stop) replaces it.
let ready = null;
let diagramGen = 0;

// Lets queued messages in (a newer diagram) between two slices of work.
const channel = new MessageChannel();
const waiting = [];
channel.port1.onmessage = () => waiting.shift()?.();
const yieldNow = () => new Promise((resume) => { waiting.push(resume); channel.port2.postMessage(0); });

async function diagram(glue, gen, task) {
  let run;
  try {
    run = new glue.DiagramRun(task);
  } catch (e) {
    self.postMessage(e instanceof WebAssembly.RuntimeError
      ? { failed: `the diagram's worker trapped: ${e}` }
      : { gen, error: String(e), done: true });
    return;
  }
  let shown = -Infinity;
  try {
    for (let more = true; more;) {
      const t0 = performance.now();
      while (more && performance.now() - t0 < 40) more = run.step();
      if (diagramGen !== gen) return;
      const now = performance.now();
      if (!more || now - shown >= 250) {
        shown = now;
        self.postMessage({ gen, progress: run.progress(), snapshot: run.snapshot(), done: !more });
      } else {
        self.postMessage({ gen, progress: run.progress() });
      }
      await yieldNow();
      if (diagramGen !== gen) return;
    }
  } catch (e) {
    if (e instanceof WebAssembly.RuntimeError) {
      // A trap (a panic): this instance's state is not to be trusted any more.
      self.postMessage({ failed: `the diagram's worker trapped: ${e}` });
      return;
    }
    let snapshot;
    try { snapshot = run.snapshot(); } catch { /* the error alone */ }
    self.postMessage({ gen, error: String(e), snapshot, done: true });
  } finally {
    run.free();
  }
}

self.onmessage = async ({ data }) => {
  if (data.glue) {
    ready = import(data.glue).then(async (glue) => {
      await glue.default({ module_or_path: data.module });
      return glue;
    });
    ready.catch((e) => self.postMessage({ failed: `the module did not start in a worker: ${e}` }));
    return;
  }
  if (data.diagram !== undefined || data.stop) diagramGen = data.gen;
  let glue;
  try {
    glue = await ready;
  } catch {
    return;
  }
  if (data.stop) return;
  if (data.diagram !== undefined) {
    if (diagramGen === data.gen) await diagram(glue, data.gen, data.diagram);
    return;
  }
  const reply = { gen: data.gen, start: data.start, end: data.end };
  try {
    reply.values = glue.map_cells(data.task, data.start, data.end);
  } catch (e) {
    if (e instanceof WebAssembly.RuntimeError) {
      self.postMessage({ failed: `a map worker trapped: ${e}` });
      return;
    }
    reply.error = String(e);
  }
  self.postMessage(reply, reply.values ? [reply.values.buffer] : []);
};
