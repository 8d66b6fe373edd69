"""Evaluates an ONNX file of dart's tracking policy with numpy, node by node (the operators the
exporter writes: Sub, Div, Gemm, Elu, Clip, Cast, Squeeze, Gather), after ONNX's own checker:
an evaluation independent of the exporter's C++ and of OpenCV (ONNX 1.12, Debian 12's, has no
reference evaluator). Usage: run_onnx.py MODEL INPUTS.json OUTPUTS.json, where INPUTS maps each
input name to a nested list; OUTPUTS gets every graph output as a nested list."""
import json
import sys

import numpy as np
import onnx
from onnx import numpy_helper

model = onnx.load(sys.argv[1])
onnx.checker.check_model(model, full_check=True)
values = {t.name: numpy_helper.to_array(t) for t in model.graph.initializer}
for name, v in json.load(open(sys.argv[2])).items():
    values[name] = np.asarray(v, dtype=np.float32)
types = {onnx.TensorProto.INT64: np.int64, onnx.TensorProto.FLOAT: np.float32}
for node in model.graph.node:
    a = {x.name: onnx.helper.get_attribute_value(x) for x in node.attribute}
    x = [values[i] for i in node.input]
    op = node.op_type
    if op == "Sub":
        y = x[0] - x[1]
    elif op == "Div":
        y = x[0] / x[1]
    elif op == "Gemm":
        b = x[1].T if a.get("transB", 0) else x[1]
        y = x[0] @ b + (x[2] if len(x) > 2 else 0)
    elif op == "Elu":
        alpha = a.get("alpha", 1.0)
        y = np.where(x[0] > 0, x[0], alpha * np.expm1(np.minimum(x[0], 0)))
    elif op == "Clip":
        y = np.clip(x[0], x[1], x[2])
    elif op == "Cast":
        y = x[0].astype(types[a["to"]])
    elif op == "Squeeze":
        y = np.squeeze(x[0], axis=tuple(a["axes"]))
    elif op == "Gather":
        y = np.take(x[0], x[1], axis=a.get("axis", 0))
    else:
        sys.exit(f"run_onnx.py: operator {op} is not evaluated here")
    values[node.output[0]] = np.asarray(y, dtype=np.float32 if y.dtype != np.int64 else np.int64)
json.dump({o.name: values[o.name].tolist() for o in model.graph.output}, open(sys.argv[3], "w"))
