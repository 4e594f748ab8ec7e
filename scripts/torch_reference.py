#!/usr/bin/python3
"""PyTorch autograd reference for camx's training loss (SPEC sections 2 and 7).

Reads a CAM (.safetensors, reference layout) and a JSON batch written by camx's tests
({"free", "danger", "pair_now", "pair_next"}: each {"offset", "feature", "type", "action"},
plus "config": {g1, g2, g3, lambda}); builds the network from the module composition of the
reference (per-type max with zero for a missing type, one message network per layer shared by
both edge types), computes the three-term loss and every parameter's gradient with autograd,
and prints {"loss": {...}, "grads": {key: flat list}} as JSON.
Usage: torch_reference.py MODEL.safetensors BATCH.json
"""
import json
import sys

import torch

from safetensors_torch import read_safetensors


def load(path):
    tensors, meta = read_safetensors(path)
    return {k: v.double().requires_grad_(True) for k, v in tensors.items()}, meta


def mlp(w, prefix, x):
    x = torch.relu(x @ w[prefix + ".0.weight"].T + w[prefix + ".0.bias"])
    return x @ w[prefix + ".2.weight"].T + w[prefix + ".2.bias"]


def phi_of(w, meta, g):
    layers = int(meta["layers"])
    hidden = int(meta["hidden"])
    edim = int(meta["edge_dim"])
    adim = int(meta["action_dim"])
    feat = torch.tensor(g["feature"], dtype=torch.float64).reshape(-1, edim)
    types = g["type"]
    act = torch.tensor(g["action"], dtype=torch.float64).reshape(-1, adim)
    m0 = mlp(w, "embed", torch.tensor([1.0, 0.0, 0.0], dtype=torch.float64))
    out = []
    for i in range(len(g["offset"]) - 1):
        lo, hi = g["offset"][i], g["offset"][i + 1]
        m = m0
        n = mlp(w, "edge_embed", feat[lo:hi]) if hi > lo else None
        for k in range(layers):
            fx = "convs.%d.convs.agent__a_near_a__agent.fx" % k
            aggs = []
            for t in (0, 1):
                idx = [e - lo for e in range(lo, hi) if (types[e] == 0) == (t == 0)]
                if idx:
                    aggs.append(mlp(w, fx, n[idx]).max(dim=0).values)
                else:
                    aggs.append(torch.zeros(hidden, dtype=torch.float64))
            m = m + torch.maximum(aggs[0], aggs[1])
            if n is not None and k < layers - 1:
                cat = torch.cat([n, m.expand(n.shape[0], hidden)], dim=1)
                n = n + mlp(w, "edge_mlps.%d" % k, cat)
        out.append(mlp(w, "field", torch.cat([m, act[i]]))[0])
    return torch.stack(out) if out else torch.zeros(0, dtype=torch.float64)


def main():
    w, meta = load(sys.argv[1])
    batch = json.load(open(sys.argv[2]))
    cfg = batch["config"]
    loss = {}
    total = torch.zeros((), dtype=torch.float64)
    if len(batch["free"]["offset"]) > 1:
        t = torch.relu(cfg["g1"] - phi_of(w, meta, batch["free"])).mean()
        loss["free"] = t.item()
        total = total + t
    if len(batch["danger"]["offset"]) > 1:
        t = torch.relu(cfg["g2"] + phi_of(w, meta, batch["danger"])).mean()
        loss["danger"] = t.item()
        total = total + t
    if len(batch["pair_now"]["offset"]) > 1:
        now = phi_of(w, meta, batch["pair_now"])
        nxt = phi_of(w, meta, batch["pair_next"])
        t = torch.relu(cfg["g3"] - (nxt - now + cfg["lambda"] * now)).mean()
        loss["pair"] = t.item()
        total = total + t
    total.backward()
    grads = {k: (v.grad.flatten().tolist() if v.grad is not None else [0.0] * v.numel())
             for k, v in w.items()}
    print(json.dumps({"loss": loss, "grads": grads}))


if __name__ == "__main__":
    main()
