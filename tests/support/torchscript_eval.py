"""Python-side check of an exported TorchScript policy, for the export parity test:
    /usr/bin/python3 torchscript_eval.py MODULE INPUT OUTPUT
INPUT and OUTPUT use the format of onnx_eval.js."""
import sys

import torch

module_path, input_path, output_path = sys.argv[1:4]
with open(input_path) as f:
    rows, width = map(int, f.readline().split())
    values = [list(map(float, f.readline().split())) for _ in range(rows)]
data = torch.tensor(values, dtype=torch.float32)
obs, beta = data[:, :width], data[:, width:]
module = torch.jit.load(module_path)
outputs = {"action": module(obs, beta)}
if hasattr(module, "quantiles"):
    outputs["quantiles"] = module.quantiles(obs, beta)
with open(output_path, "w") as f:
    for name, t in outputs.items():
        f.write(" ".join([name, str(t.shape[0]), str(t.shape[1])] +
                         ["%.9g" % x for x in t.flatten().tolist()]) + "\n")
