#!/usr/bin/python3
"""Golden forward values of GraphAttention and GraphSage, from PyTorch.

    scripts/make_gnn_golden.py [--out tests/nn/data/gnn_golden.txt]

Needs Debian's python3-torch (1.13; `apt-get install python3-torch`), only to regenerate the
committed file: the C++ test (tests/nn/test_gnn_golden.cpp) reads the file, never Python.

torch_geometric is not packaged for Debian, so PyG 2.x's GATConv and SAGEConv forwards are
written below with plain torch ops, line by line as PyG computes them (float64):

  GATConv(in, out, heads, concat, negative_slope=0.2, add_self_loops=True, bias):
    x' = x @ lin.weight.T, viewed [N, H, C]; alpha_src = (x' * att_src).sum(-1), alpha_dst
    likewise; edge_index with its self-loops removed, then one added per node; per edge
    j -> i: alpha = leaky_relu(alpha_src[j] + alpha_dst[i], 0.2), torch_geometric.utils.
    softmax over the edges into i (minus the scatter max, exp, over the scatter sum + 1e-16);
    out_i = sum_j alpha * x'_j; reshape to [N, H*C] (concat) or mean over heads; + bias.
  SAGEConv(in, out, aggr, normalize, root_weight, bias):
    out = lin_l(aggr_{j -> i} x_j) (+ lin_r(x_i)); F.normalize(out, p=2, dim=-1) if
    normalize. aggr "mean" divides the scatter sum by the in-degree clamped to 1.

grl's graph convention (docs: nn/graph_attention.hpp, nn/graph_sage.hpp): the 0/1 adjacency
has a self-loop on every present node; an empty slot has none and no edges. The graphs
below follow it, with two empty slots (random, non-zero features: the layer must ignore
them) and one present node whose only entry is its self-loop. What is written as the
expected output:

  - GAT: PyG's output for the edge_index of A (PyG removes and re-adds the self-loops, which
    for present nodes is A's own pattern: the script checks that against an evaluation on
    A's pattern as it is); rows of empty slots are 0 (PyG would give W x_i + b there, as it
    adds a self-loop to every node: grl keeps empty slots zero by design);
  - SAGE: PyG's output for the edge_index of A without its self-loops (grl's neighbourhood
    N(i) = {j != i : A_ij = 1}; x_i enters through the root weight); rows of empty slots 0.

Parameters are written in grl's layout (W = lin.weight.T row-major, then att_src [H, C],
att_dst [H, C], bias; SAGE: W_l, W_r, bias). File format: "case NAME", then lines
"KEY COUNT V1 V2 ...", then "end" (scripts/golden_file.py).
"""

import os
import sys
import warnings

import torch
import torch.nn.functional as F

import golden_file  # scripts/golden_file.py: the file format

torch.set_default_dtype(torch.float64)
warnings.filterwarnings("ignore", message="scatter_reduce")  # beta in 1.13; its 'amax' is stable

NODES = 9
IN = 5


def graph(gen):
    """A symmetric 0/1 adjacency (self-loops on present nodes), slots 3 and 7 empty, slot 5
    present with no neighbours, and features for every slot (empty ones included)."""
    present = [i not in (3, 7) for i in range(NODES)]
    a = torch.zeros(NODES, NODES)
    for i in range(NODES):
        if not present[i]:
            continue
        a[i, i] = 1
        for j in range(i):
            if present[j] and i != 5 and j != 5 and torch.rand(1, generator=gen).item() < 0.45:
                a[i, j] = a[j, i] = 1
    x = torch.rand(NODES, IN, generator=gen) * 2 - 1
    return a, x, present


def edge_index_of(a):
    """PyG's edge_index for A: an entry A_ij = 1 is the edge j -> i (source j, target i)."""
    dst, src = torch.nonzero(a, as_tuple=True)
    return torch.stack([src, dst])


def remove_self_loops(ei):
    return ei[:, ei[0] != ei[1]]


def add_self_loops(ei, n):
    loop = torch.arange(n)
    return torch.cat([ei, torch.stack([loop, loop])], dim=1)


def pyg_softmax(src, index, n):
    """torch_geometric.utils.softmax(src, index, num_nodes=n) over dim 0."""
    idx = index.unsqueeze(-1).expand_as(src)
    src_max = torch.full((n,) + src.shape[1:], float("-inf")).scatter_reduce(
        0, idx, src, reduce="amax", include_self=True)
    out = (src - src_max.index_select(0, index)).exp()
    out_sum = torch.zeros((n,) + src.shape[1:]).index_add_(0, index, out) + 1e-16
    return out / out_sum.index_select(0, index)


def gat_forward(x, ei, w, att_src, att_dst, bias, heads, c, concat):
    n = x.shape[0]
    src, dst = ei
    xp = (x @ w).view(n, heads, c)  # w = lin.weight.T
    alpha_src = (xp * att_src.view(1, heads, c)).sum(-1)
    alpha_dst = (xp * att_dst.view(1, heads, c)).sum(-1)
    alpha = F.leaky_relu(alpha_src[src] + alpha_dst[dst], 0.2)
    alpha = pyg_softmax(alpha, dst, n)
    out = torch.zeros(n, heads, c).index_add_(0, dst, xp[src] * alpha.unsqueeze(-1))
    out = out.reshape(n, heads * c) if concat else out.mean(dim=1)
    return out + bias if bias is not None else out


def sage_forward(x, ei, w_l, b_l, w_r, aggr, normalize):
    n = x.shape[0]
    src, dst = ei
    agg = torch.zeros(n, x.shape[1]).index_add_(0, dst, x[src])
    if aggr == "mean":
        count = torch.zeros(n).index_add_(0, dst, torch.ones(src.shape[0]))
        agg = agg / count.clamp(min=1).unsqueeze(-1)
    out = agg @ w_l
    if b_l is not None:
        out = out + b_l
    if w_r is not None:
        out = out + x @ w_r
    return F.normalize(out, p=2.0, dim=-1) if normalize else out


def uniform(gen, *shape):
    return torch.rand(*shape, generator=gen) * 2 - 1


def gat_case(name, seed, out, heads, concat, bias):
    gen = torch.Generator().manual_seed(seed)
    a, x, present = graph(gen)
    c = out // heads if concat else out
    w = uniform(gen, IN, heads * c)
    att_src, att_dst = uniform(gen, heads, c), uniform(gen, heads, c)
    b = uniform(gen, out) if bias else None
    ei = edge_index_of(a)
    y = gat_forward(x, add_self_loops(remove_self_loops(ei), NODES), w, att_src, att_dst, b, heads, c, concat)
    # A's own pattern (its self-loops, nothing added) gives the same rows for present nodes.
    y_pattern = gat_forward(x, ei, w, att_src, att_dst, b, heads, c, concat)
    mask = torch.tensor(present)
    assert torch.allclose(y[mask], y_pattern[mask], rtol=0, atol=1e-14), name
    # And the scatter softmax against a dense one: logits -inf off the pattern, torch.softmax.
    xp = (x @ w).view(NODES, heads, c)
    logits = F.leaky_relu((xp * att_dst).sum(-1).unsqueeze(1) + (xp * att_src).sum(-1).unsqueeze(0), 0.2)
    alpha = torch.softmax(logits.masked_fill((a == 0).unsqueeze(-1), float("-inf")), dim=1)  # [i, j, h]
    dense = torch.einsum("ijh,jhc->ihc", alpha[mask], xp)
    dense = dense.reshape(-1, heads * c) if concat else dense.mean(dim=1)
    assert torch.allclose(y_pattern[mask], dense + (b if bias else 0), rtol=0, atol=1e-14), name
    y[~mask] = 0
    params = [w.flatten(), att_src.flatten(), att_dst.flatten()] + ([b] if bias else [])
    return name, {"in": [IN], "out": [out], "heads": [heads], "concat": [int(concat)], "bias": [int(bias)]}, a, x, params, y


def sage_case(name, seed, out, aggr, root, normalize, bias):
    gen = torch.Generator().manual_seed(seed)
    a, x, present = graph(gen)
    w_l = uniform(gen, IN, out)
    w_r = uniform(gen, IN, out) if root else None
    b = uniform(gen, out) if bias else None
    y = sage_forward(x, remove_self_loops(edge_index_of(a)), w_l, b, w_r, aggr, normalize)
    y[~torch.tensor(present)] = 0
    params = [w_l.flatten()] + ([w_r.flatten()] if root else []) + ([b] if bias else [])
    meta = {"in": [IN], "out": [out], "mean": [int(aggr == "mean")], "root": [int(root)],
            "normalize": [int(normalize)], "bias": [int(bias)]}
    return name, meta, a, x, params, y


CASES = [
    lambda: gat_case("gat_h1_concat_bias", 11, out=6, heads=1, concat=True, bias=True),
    lambda: gat_case("gat_h3_concat_bias", 12, out=6, heads=3, concat=True, bias=True),
    lambda: gat_case("gat_h3_mean_bias", 13, out=4, heads=3, concat=False, bias=True),
    lambda: gat_case("gat_h2_concat_nobias", 14, out=4, heads=2, concat=True, bias=False),
    lambda: sage_case("sage_mean_root_bias", 21, out=4, aggr="mean", root=True, normalize=False, bias=True),
    lambda: sage_case("sage_mean_noroot_bias", 22, out=4, aggr="mean", root=False, normalize=False, bias=True),
    lambda: sage_case("sage_sum_root_bias", 23, out=4, aggr="add", root=True, normalize=False, bias=True),
    lambda: sage_case("sage_mean_root_normalize", 24, out=4, aggr="mean", root=True, normalize=True, bias=True),
    lambda: sage_case("sage_mean_root_nobias", 25, out=3, aggr="mean", root=True, normalize=False, bias=False),
]


def main():
    out = golden_file.output_path(__doc__.splitlines()[0], "tests/nn/data/gnn_golden.txt")
    header = ["GraphAttention / GraphSage golden values: generated by scripts/make_gnn_golden.py",
              "(PyTorch " + torch.__version__ + ", float64, PyG 2.x formulas); do not edit by hand.",
              "case NAME / KEY COUNT VALUES... / end; adjacency row-major N x N (0/1), x N x in,",
              "params in grl's layout, y N x out (PyG's output, rows of empty slots 0)."]
    cases = []
    for make in CASES:
        name, meta, a, x, params, y = make()
        items = [("nodes", [NODES])] + [(k, v) for k, v in meta.items()]
        items += [("adjacency", [int(v) for v in a.flatten().tolist()]), ("x", x.flatten().tolist()),
                  ("params", torch.cat(params).tolist()), ("y", y.flatten().tolist())]
        cases.append((name, items))
    golden_file.write(out, header, cases)
    print("wrote", len(CASES), "cases to", os.path.relpath(out), file=sys.stderr)


if __name__ == "__main__":
    main()
