#!/usr/bin/python3
"""Golden values of the whole graph Q-network (forward, gradients, one Adam step), from PyTorch.

    scripts/make_qnet_golden.py [--out tests/qnet/data/qnet_golden.txt]

Needs Debian's python3-torch (1.13; `apt-get install python3-torch`), only to regenerate the
committed file: the C++ test (tests/qnet/test_qnet_golden.cpp) reads the file, never Python.

The network is grl's GraphQNetwork (rl/q_network.hpp, docs/architecture.md) written with
plain torch ops in float64, with small widths that differ from block to block (a swapped
dimension cannot go unnoticed) and both heads:

  E = ReLU(ReLU(x W1 + b1) W2 + b2)                 encoder, F -> 8 -> 6, every row
  G = ReLU(Â E Wg)                                  graph conv, 6 -> 5, no bias, per graph
  H = ReLU(G Wf + bf)                               graph FC, 5 -> 7
  P = ReLU(ReLU([H, E] Wp1 + bp1) Wp2 + bp2)        policy over the concatenation, 13 -> 9 -> 8
  plain:   Q = P Wq + bq                            8 -> A
  dueling: Z = P Wd + bd (8 -> 1 + A, column 0 = V), Q = Z_0 + Z_1.. - mean(Z_1..)
  Q rows of slots with mask 0 are 0.

Â = D^-1/2 A D^-1/2 of the 0/1 adjacency A, which holds a self-loop on every present node
and nothing on empty slots (a degree-0 row of Â is 0): docs/semantics.md, "normalisation".

The loss is a DQN-style squared error on the taken action of every agent row,
L = 1/(2K) sum_i m_i (Q(i, a_i) - y_i)^2 with K = sum_i m_i; its gradients come from torch
autograd (not from grl's hand-written backward), and the step is torch.optim.Adam with grl's
hyper-parameters (eps = 1e-4, added to sqrt(v_hat) as in torch; nn/optimizer.hpp).

The weights are drawn so that no ReLU input of a row that matters lies within MARGIN of 0
(rows that are exactly 0, such as Â's rows of empty slots, are exact in float too): float
rounding then cannot flip an activation, and the float test can hold a tight tolerance.

Parameters are written in grl's order and layout (blocks encoder, graph conv, graph FC,
policy, head; per layer W In x Out row-major, the transpose of torch's Linear.weight, then
b). File format: scripts/golden_file.py, as for tests/nn/data/gnn_golden.txt.
"""

import os
import sys

import torch

import golden_file  # scripts/golden_file.py: the file format

torch.set_default_dtype(torch.float64)

GRAPHS, NODES, FEATURES, ACTIONS = 2, 6, 4, 3
ENCODER, GRAPH_CONV, GRAPH_FC, POLICY = [8, 6], 5, [7], [9, 8]
ADAM = {"lr": 1e-2, "beta1": 0.9, "beta2": 0.999, "eps": 1e-4}
MARGIN = 1e-4


def graphs(gen):
    """Two graphs of NODES slots: slots 0..2 HVs, 3..5 AVs (mask 1 when present). Graph 0:
    all present but HV slot 2 empty; graph 1: AV slot 5 empty and HV slot 0 present with only
    its self-loop. Edges random among present nodes, symmetric, self-loops on present ones."""
    empty = [{2}, {5}]
    lonely = [set(), {0}]
    adjacency, features, mask = [], [], []
    for b in range(GRAPHS):
        a = torch.zeros(NODES, NODES)
        x = torch.zeros(NODES, FEATURES)
        m = torch.zeros(NODES)
        for i in range(NODES):
            if i in empty[b]:
                continue
            a[i, i] = 1
            x[i] = torch.rand(FEATURES, generator=gen)
            m[i] = 1.0 if i >= 3 else 0.0
            for j in range(i):
                if j in empty[b] or i in lonely[b] or j in lonely[b]:
                    continue
                if torch.rand(1, generator=gen).item() < 0.6:
                    a[i, j] = a[j, i] = 1
        adjacency.append(a)
        features.append(x)
        mask.append(m)
    return adjacency, torch.cat(features), torch.cat(mask)


def gcn_norm(a):
    deg = a.sum(dim=1)
    d = torch.where(deg > 0, deg.rsqrt(), torch.zeros_like(deg))
    return d.unsqueeze(1) * a * d.unsqueeze(0)


def linear(gen, fan_in, fan_out, bias=True):
    """PyTorch Linear's default init, U(-1/sqrt(fan_in), 1/sqrt(fan_in)), as W In x Out."""
    bound = fan_in ** -0.5
    w = (torch.rand(fan_in, fan_out, generator=gen) * 2 - 1) * bound
    b = (torch.rand(fan_out, generator=gen) * 2 - 1) * bound if bias else None
    return [w, b] if bias else [w]


def parameters(gen, dueling):
    blocks = []
    width = FEATURES
    for out in ENCODER:
        blocks += linear(gen, width, out)
        width = out
    encoder_width = width
    blocks += linear(gen, width, GRAPH_CONV, bias=False)
    width = GRAPH_CONV
    for out in GRAPH_FC:
        blocks += linear(gen, width, out)
        width = out
    width += encoder_width
    for out in POLICY:
        blocks += linear(gen, width, out)
        width = out
    blocks += linear(gen, width, 1 + ACTIONS if dueling else ACTIONS)
    return [t.requires_grad_() for t in blocks]


def forward(params, a_hat, x, mask, dueling, pre_activations):
    """Q (GRAPHS*NODES x ACTIONS); appends (ReLU input, rows that matter) to pre_activations."""
    it = iter(params)
    every_row = torch.ones(x.shape[0], dtype=torch.bool)
    agents = mask > 0

    def relu(z, rows):
        pre_activations.append((z.detach(), rows))
        return torch.relu(z)

    e = x
    for _ in ENCODER:
        w, b = next(it), next(it)
        e = relu(e @ w + b, every_row)
    wg = next(it)
    blocks = [a_hat[g] @ e[g * NODES:(g + 1) * NODES] for g in range(GRAPHS)]
    h = relu(torch.cat(blocks) @ wg, every_row)
    for _ in GRAPH_FC:
        w, b = next(it), next(it)
        h = relu(h @ w + b, agents)
    p = torch.cat([h, e], dim=1)
    for _ in POLICY:
        w, b = next(it), next(it)
        p = relu(p @ w + b, agents)
    w, b = next(it), next(it)
    z = p @ w + b
    q = z[:, :1] + z[:, 1:] - z[:, 1:].mean(dim=1, keepdim=True) if dueling else z
    return q * mask.unsqueeze(1)


def loss_of(q, mask, action, target):
    taken = q.gather(1, action.unsqueeze(1)).squeeze(1)
    return 0.5 * (mask * (taken - target) ** 2).sum() / mask.sum()


def smallest_margin(pre_activations):
    worst = float("inf")
    for z, rows in pre_activations:
        v = z[rows].abs()
        v = v[v > 0]  # exact zeros (empty slots' Â rows) are exact in float too
        if v.numel():
            worst = min(worst, v.min().item())
    return worst


def draw(seed, dueling):
    """Inputs, parameters, the forward, gradients and one Adam step from one seed; the
    smallest ReLU margin of the two forwards (before and after the step)."""
    gen = torch.Generator().manual_seed(seed)
    adjacency, x, mask = graphs(gen)
    a_hat = [gcn_norm(a) for a in adjacency]
    params = parameters(gen, dueling)
    action = torch.randint(0, ACTIONS, (GRAPHS * NODES,), generator=gen) * (mask > 0)
    target = (torch.rand(GRAPHS * NODES, generator=gen) * 2 - 1) * (mask > 0)
    pre = []
    q = forward(params, a_hat, x, mask, dueling, pre)
    loss = loss_of(q, mask, action, target)
    loss.backward()
    before = torch.cat([t.detach().flatten() for t in params])
    grads = torch.cat([t.grad.flatten() for t in params])
    adam = torch.optim.Adam(params, lr=ADAM["lr"], betas=(ADAM["beta1"], ADAM["beta2"]), eps=ADAM["eps"])
    adam.step()
    after = torch.cat([t.detach().flatten() for t in params])
    with torch.no_grad():
        q_after = forward(params, a_hat, x, mask, dueling, pre)
    values = {
        "seed": [seed],
        "dueling": [int(dueling)],
        "graphs": [GRAPHS], "nodes": [NODES], "features": [FEATURES], "actions": [ACTIONS],
        "encoder": ENCODER, "graph_conv": [GRAPH_CONV], "graph_fc": GRAPH_FC, "policy": POLICY,
        "lr": [ADAM["lr"]], "beta1": [ADAM["beta1"]], "beta2": [ADAM["beta2"]], "eps": [ADAM["eps"]],
        "adjacency": [int(v) for a in adjacency for v in a.flatten().tolist()],
        "x": x.flatten().tolist(),
        "mask": [int(v) for v in mask.tolist()],
        "action": [int(v) for v in action.tolist()],
        "target": target.tolist(),
        "params": before.tolist(),
        "q": q.detach().flatten().tolist(),
        "loss": [loss.item()],
        "grads": grads.tolist(),
        "params_after": after.tolist(),
        "q_after": q_after.flatten().tolist(),
    }
    return values, smallest_margin(pre)


def make_case(name, seed, dueling):
    # Draw until every ReLU input that matters is clear of 0 (see MARGIN); the seed that
    # passed is recorded in the file.
    for attempt in range(1000):
        values, margin = draw(seed + attempt, dueling)
        if margin >= MARGIN:
            print("%s: seed %d, %d parameters, smallest ReLU margin %.2e" %
                  (name, seed + attempt, len(values["params"]), margin), file=sys.stderr)
            return name, values
    sys.exit(name + ": no draw kept every ReLU input " + str(MARGIN) + " away from 0")


def main():
    out = golden_file.output_path(__doc__.splitlines()[0], "tests/qnet/data/qnet_golden.txt")
    header = ["GraphQNetwork golden values: generated by scripts/make_qnet_golden.py",
              "(PyTorch " + torch.__version__ + ", float64, autograd, torch.optim.Adam); do not edit by hand.",
              "case NAME / KEY COUNT VALUES... / end; adjacency per graph row-major N x N (0/1),",
              "x (graphs*N) x F, params / grads / params_after in grl's order, q and q_after",
              "(graphs*N) x A (rows of mask 0 are 0), loss = 1/(2K) sum_i m_i (Q(i, a_i) - y_i)^2."]
    cases = []
    for name, seed, dueling in (("plain", 101, False), ("dueling", 202, True)):
        name, values = make_case(name, seed, dueling)
        cases.append((name, list(values.items())))
    golden_file.write(out, header, cases)
    print("wrote", os.path.relpath(out), file=sys.stderr)


if __name__ == "__main__":
    main()
