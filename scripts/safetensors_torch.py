"""Reads a .safetensors file into PyTorch float32 tensors (for camx's PyTorch reference scripts)."""
import json
import struct

import torch


def read_safetensors(path):
    """Returns ({key: float32 tensor}, metadata dict)."""
    with open(path, "rb") as f:
        n = struct.unpack("<Q", f.read(8))[0]
        header = json.loads(f.read(n))
        data = f.read()
    tensors = {}
    for key, meta in header.items():
        if key == "__metadata__":
            continue
        b, e = meta["data_offsets"]
        t = torch.frombuffer(bytearray(data[b:e]), dtype=torch.float32).reshape(meta["shape"])
        tensors[key] = t.clone()
    return tensors, header.get("__metadata__", {})
