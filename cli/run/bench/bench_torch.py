#!/usr/bin/python3
"""PyTorch eager baseline for `camx bench`: CAM head scoring of (subgraph x candidate) pairs.

Reads the head weights of a CAM from a .safetensors file, scores S subgraph states against C
candidate actions in two forms and prints pairs/s as one JSON object:
  - naive: concatenate [h, a] for every pair, then Linear - ReLU - Linear (the reference code's
    form);
  - factored: W_h h and W_a a once each, broadcast add, ReLU, then the last Linear (the best
    eager form).
Usage: bench_torch.py MODEL.safetensors --rows S --candidates C --threads T [--seconds X]
"""
import argparse
import json
import sys
import time


def load_head(path):
    from safetensors_torch import read_safetensors
    tensors, _ = read_safetensors(path)
    return {k: tensors[k] for k in ("field.0.weight", "field.0.bias", "field.2.weight", "field.2.bias")}


def rate(fn, pairs, seconds):
    fn()  # warm up
    reps, t0 = 0, time.perf_counter()
    while True:
        fn()
        reps += 1
        el = time.perf_counter() - t0
        if el >= seconds and reps >= 3:
            return pairs * reps / el


def main():
    p = argparse.ArgumentParser()
    p.add_argument("model")
    p.add_argument("--rows", type=int, default=64)
    p.add_argument("--candidates", type=int, default=2048)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--seconds", type=float, default=1.0)
    a = p.parse_args()
    try:
        import torch
    except ImportError:
        print(json.dumps({"error": "torch is not installed"}))
        return 0
    torch.set_num_threads(a.threads)
    w = load_head(a.model)
    w1, b1, w2, b2 = w["field.0.weight"], w["field.0.bias"], w["field.2.weight"], w["field.2.bias"]
    hidden = w1.shape[0]
    adim = w1.shape[1] - hidden
    g = torch.Generator().manual_seed(0)
    h = torch.randn(a.rows, hidden, generator=g)
    act = torch.rand(a.candidates, adim, generator=g) * 2 - 1
    pairs = a.rows * a.candidates
    wh, wa = w1[:, :hidden], w1[:, hidden:]

    def naive():
        with torch.no_grad():
            x = torch.cat([h[:, None, :].expand(-1, a.candidates, -1),
                           act[None, :, :].expand(a.rows, -1, -1)], dim=2).reshape(pairs, -1)
            y = torch.relu(torch.nn.functional.linear(x, w1, b1))
            return torch.nn.functional.linear(y, w2, b2)

    def factored():
        with torch.no_grad():
            zh = torch.nn.functional.linear(h, wh, b1)
            za = torch.nn.functional.linear(act, wa)
            y = torch.relu(zh[:, None, :] + za[None, :, :])
            return torch.matmul(y, w2[0]) + b2

    out = {
        "torch_version": torch.__version__,
        "threads": a.threads,
        "rows": a.rows,
        "candidates": a.candidates,
        "naive_pairs_per_s": rate(naive, pairs, a.seconds),
        "factored_pairs_per_s": rate(factored, pairs, a.seconds),
    }
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
