// Independent ONNX evaluation for the export parity test:
//   node onnx_eval.js MODEL INPUT OUTPUT
// INPUT: first line "rows obs_width", then rows lines of obs values followed by beta.
// OUTPUT: for each model output (in the model's order) a line "name rows cols v1 v2 ...".
const fs = require('fs');
const ort = require('onnxruntime-node');

async function main() {
  const [model, input, output] = process.argv.slice(2);
  const lines = fs.readFileSync(input, 'utf8').trim().split('\n');
  const [rows, width] = lines[0].split(' ').map(Number);
  const obs = new Float32Array(rows * width), beta = new Float32Array(rows);
  for (let r = 0; r < rows; ++r) {
    const v = lines[r + 1].trim().split(/\s+/).map(Number);
    obs.set(v.slice(0, width), r * width);
    beta[r] = v[width];
  }
  const session = await ort.InferenceSession.create(model);
  const result = await session.run({
    obs: new ort.Tensor('float32', obs, [rows, width]),
    beta: new ort.Tensor('float32', beta, [rows, 1]),
  });
  const out = session.outputNames.map((name) => {
    const t = result[name];
    return [name, t.dims[0], t.dims[1], ...Array.from(t.data, (x) => x.toPrecision(9))].join(' ');
  });
  fs.writeFileSync(output, out.join('\n') + '\n');
}
main().catch((e) => { console.error(e); process.exit(1); });
