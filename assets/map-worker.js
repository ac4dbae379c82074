// A stability-map worker (src/web/workers.rs): the page's own wasm module, started
// from the glue's URL and the compiled module the page sends first, computing the map
// cells it is sent (`map_cells`) and sending their values back.
let ready = null;

self.onmessage = async ({ data }) => {
  if (data.glue) {
    ready = import(data.glue).then(async (glue) => {
      await glue.default({ module_or_path: data.module });
      return glue;
    });
    ready.catch((e) => self.postMessage({ failed: `the module did not start in a worker: ${e}` }));
    return;
  }
  let glue;
  try {
    glue = await ready;
  } catch {
    return;
  }
  const reply = { gen: data.gen, start: data.start, end: data.end };
  try {
    reply.values = glue.map_cells(data.task, data.start, data.end);
  } catch (e) {
    reply.error = String(e);
  }
  self.postMessage(reply, reply.values ? [reply.values.buffer] : []);
};
