#!/usr/bin/python3
"""A grl Q-network in PyTorch, from the .npz that `grl-train --export` writes.

    scripts/load_npz_torch.py WEIGHTS.npz [--tolerance T] [--float32]

Rebuilds the network as a torch.nn.Module, loads the arrays into it (its state_dict keys are
the array names), computes Q on the example batch stored in the file and compares it with
grl's own Q values for that batch (example.q). Prints the largest difference; exit status 0
when it is within the tolerance, 1 when it is not, 2 for a file it cannot read.

Needs Debian's python3-torch (1.13) and python3-numpy. As a module (sys.path holding scripts/):

    import load_npz_torch
    net, meta = load_npz_torch.load("run.npz")
    q = net(features, adjacency, mask)   # [B, N, F] float, [B, N, N] 0/1, [B, N] 0/1 -> [B, N, A]

The network, as grl computes it (include/grl/rl/q_network.hpp, docs/semantics.md):

  e  = encoder(x)                           Linear + activation per layer, per node; a first
                                            layer of kind nearest_concat (knn_mlp) puts each
                                            node's k nearest neighbours (N(i) as below, by
                                            |x_j[P] - x_i[P]|, ties by slot) beside it:
                                            [x_i, (x_j - x_i, 1) ...], zeros where fewer
                                            and on empty slots
  Â  = D^-1/2 A D^-1/2                      A the 0/1 adjacency with its self-loops (nothing
                                            is added), D its row sums; rows and columns of
                                            degree-0 nodes (empty slots) are 0, never NaN
  g  = act(graph_conv(Â e))                 aggregation "dense"/"csr": Â e; "self_loops": e_i
                                            where Â_ii != 0, else 0 (the graph-blind ablation)
     or graph attention (kind graph_attention, PyG GATConv: per head α_ij = softmax_j
     LeakyReLU_0.2(a_dst·W e_i + a_src·W e_j) over N(i) = {j : A_ij != 0}, heads concatenated
     or averaged, + bias, act)
     or GraphSAGE (kind graph_sage, PyG SAGEConv: lin_l(mean or sum of e_j, j in N(i), j != i)
     + lin_r(e_i), optionally L2-normalised, act)
                                            either: rows with an empty adjacency row (empty
                                            slots) are exactly 0
  g  = graph_fc(g)
  h  = policy([g, e])                       concatenation: graph block first, then the encoder
  Q  = head(h)                              plain: Linear; dueling: V + A - mean(A)
  Q  = Q * mask                             rows of slots with mask 0 are 0

Array names and shapes (PyTorch's orientation, weight Out x In): encoder.<i>.weight/bias,
graph_conv.weight (+ .bias) (GCN), graph_conv.lin.weight, .att_src, .att_dst (1, H, C), .bias
(attention), graph_conv.lin_l.weight/bias, .lin_r.weight (SAGE), graph_fc.<i>.weight/bias,
policy.<i>.weight/bias, head.weight/bias
or head.value.weight/bias and head.advantage.weight/bias; meta.json (uint8, JSON) describes
the layers; example.features, example.adjacency, example.mask, example.q are the check batch.
"""

import argparse
import json
import sys
import zipfile
import zlib

import numpy as np
import torch

ACTIVATIONS = {"relu": torch.relu, "identity": lambda x: x}
AGGREGATIONS = ("dense", "csr", "self_loops")


class BadFile(Exception):
    """An .npz this script cannot read: its message says what is missing or unexpected."""


def gcn_norm(adjacency, dtype=torch.float64):
    """Â = D^-1/2 A D^-1/2 of a batch of 0/1 adjacencies [B, N, N] (self-loops included)."""
    a = adjacency.to(dtype)
    deg = a.sum(dim=-1)
    d = torch.where(deg > 0, deg.clamp(min=1).rsqrt(), torch.zeros_like(deg))
    return d.unsqueeze(-1) * a * d.unsqueeze(-2)


class DuelingHead(torch.nn.Module):
    def __init__(self, width, actions):
        super().__init__()
        self.value = torch.nn.Linear(width, 1)
        self.advantage = torch.nn.Linear(width, actions)

    def forward(self, h):
        adv = self.advantage(h)
        return self.value(h) + adv - adv.mean(dim=-1, keepdim=True)


class GraphConv(torch.nn.Linear):
    """grl's GraphConv: act(Linear(Â x)), or the self-loops ablation (x_i where Â_ii != 0)."""

    def __init__(self, layer):
        super().__init__(layer["in"], layer["out"], bias=layer["bias"])
        self.act = ACTIVATIONS[layer["activation"]]
        self.self_loops = layer["aggregation"] == "self_loops"

    def forward(self, x, adjacency):
        a_hat = gcn_norm(adjacency, x.dtype)
        if self.self_loops:
            h = x * (torch.diagonal(a_hat, dim1=-2, dim2=-1) != 0).unsqueeze(-1).to(x.dtype)
        else:
            h = a_hat @ x
        return self.act(super().forward(h))


def keep_present(y, adjacency):
    """y with the rows of nodes without any adjacency entry (empty slots) set to exactly 0."""
    return y * (adjacency != 0).any(dim=-1).unsqueeze(-1).to(y.dtype)


class GraphAttention(torch.nn.Module):
    """PyG's GATConv (negative slope 0.2, no dropout, the adjacency's own self-loops) + act."""

    def __init__(self, layer):
        super().__init__()
        self.heads, self.concat = layer["heads"], layer["combine"] == "concat"
        if layer["combine"] not in ("concat", "mean"):
            raise BadFile(f"meta.json: graph_conv combine {layer['combine']!r}, expected concat or mean")
        self.width = layer["out"] // self.heads if self.concat else layer["out"]
        self.lin = torch.nn.Linear(layer["in"], self.heads * self.width, bias=False)
        self.att_src = torch.nn.Parameter(torch.zeros(1, self.heads, self.width))
        self.att_dst = torch.nn.Parameter(torch.zeros(1, self.heads, self.width))
        self.bias = torch.nn.Parameter(torch.zeros(layer["out"])) if layer["bias"] else None
        self.act = ACTIVATIONS[layer["activation"]]

    def forward(self, x, adjacency):
        b, n, _ = x.shape
        xp = self.lin(x).view(b, n, self.heads, self.width)
        src = (xp * self.att_src).sum(-1)  # [B, N, H]
        dst = (xp * self.att_dst).sum(-1)
        logits = torch.nn.functional.leaky_relu(dst.unsqueeze(2) + src.unsqueeze(1), 0.2)  # [B, i, j, H]
        edge = (adjacency != 0).unsqueeze(-1)
        alpha = torch.softmax(logits.masked_fill(~edge, float("-inf")), dim=2)
        alpha = torch.where(edge, alpha, torch.zeros_like(alpha))  # empty rows: NaN -> 0
        out = torch.einsum("bijh,bjhc->bihc", alpha, xp)
        out = out.reshape(b, n, self.heads * self.width) if self.concat else out.mean(dim=2)
        if self.bias is not None:
            out = out + self.bias
        return keep_present(self.act(out), adjacency)


class GraphSage(torch.nn.Module):
    """PyG's SAGEConv on the graph without self-loops (the node enters through lin_r) + act."""

    def __init__(self, layer):
        super().__init__()
        if layer["reduce"] not in ("mean", "sum"):
            raise BadFile(f"meta.json: graph_conv reduce {layer['reduce']!r}, expected mean or sum")
        self.mean, self.normalize = layer["reduce"] == "mean", layer["normalize"]
        self.lin_l = torch.nn.Linear(layer["in"], layer["out"], bias=layer["bias"])
        self.lin_r = torch.nn.Linear(layer["in"], layer["out"], bias=False) if layer["root"] else None
        self.act = ACTIVATIONS[layer["activation"]]

    def forward(self, x, adjacency):
        eye = torch.eye(adjacency.shape[-1], dtype=torch.bool)
        neighbours = ((adjacency != 0) & ~eye).to(x.dtype)
        h = neighbours @ x
        if self.mean:
            h = h / neighbours.sum(dim=-1, keepdim=True).clamp(min=1)
        z = self.lin_l(h)
        if self.lin_r is not None:
            z = z + self.lin_r(x)
        if self.normalize:
            z = z / z.norm(dim=-1, keepdim=True).clamp(min=1e-12)
        return keep_present(self.act(z), adjacency)


class NearestConcat(torch.nn.Module):
    """grl's NearestConcat (nn/nearest_concat.hpp): no parameters."""

    def __init__(self, layer):
        super().__init__()
        self.k, self.position = int(layer["neighbours"]), int(layer["position"])

    def forward(self, x, adjacency):
        b, n, f = x.shape
        eye = torch.eye(n, dtype=torch.bool, device=x.device)
        present = torch.diagonal(adjacency, dim1=-2, dim2=-1) != 0
        neighbour = (adjacency != 0) & ~eye
        p = x[..., self.position]
        distance = (p.unsqueeze(-1) - p.unsqueeze(-2)).abs().masked_fill(~neighbour, float("inf"))
        order = torch.sort(distance, dim=-1, stable=True).indices[..., : self.k]  # ties: lower slot
        valid = torch.gather(distance, -1, order).isfinite() & present.unsqueeze(-1)
        if order.shape[-1] < self.k:  # fewer slots than k
            pad = self.k - order.shape[-1]
            order = torch.cat([order, order.new_zeros(b, n, pad)], dim=-1)
            valid = torch.cat([valid, valid.new_zeros(b, n, pad)], dim=-1)
        neighbours = torch.gather(x.unsqueeze(1).expand(b, n, n, f), 2, order.unsqueeze(-1).expand(b, n, self.k, f))
        slots = torch.cat([neighbours - x.unsqueeze(2), torch.ones_like(neighbours[..., :1])], dim=-1)
        slots = slots * valid.unsqueeze(-1).to(x.dtype)
        own = x * present.unsqueeze(-1).to(x.dtype)
        return torch.cat([own, slots.reshape(b, n, self.k * (f + 1))], dim=-1)


GRAPH_LAYERS = {"graph_conv": GraphConv, "graph_attention": GraphAttention, "graph_sage": GraphSage}


class GrlQNetwork(torch.nn.Module):
    """grl's GraphQNetwork from the `layers` list of meta.json."""

    def __init__(self, layers):
        super().__init__()
        blocks = {"encoder": [], "graph_conv": [], "graph_fc": [], "policy": [], "head": []}
        for layer in layers:
            blocks[layer["name"].split(".")[0]].append(layer)
        if len(blocks["graph_conv"]) != 1 or len(blocks["head"]) != 1:
            raise BadFile("meta.json: expected one graph_conv and one head layer")
        conv, head = blocks["graph_conv"][0], blocks["head"][0]
        if conv.get("kind") not in GRAPH_LAYERS:
            raise BadFile(f"meta.json: graph_conv kind {conv.get('kind')!r}, expected one of {tuple(GRAPH_LAYERS)}")
        aggregations = AGGREGATIONS if conv["kind"] == "graph_conv" else AGGREGATIONS[:2]
        if conv.get("aggregation") not in aggregations:
            raise BadFile(f"meta.json: graph_conv aggregation {conv.get('aggregation')!r}, "
                          f"expected one of {aggregations}")
        for layer in layers:
            if layer["activation"] not in ACTIVATIONS:
                raise BadFile(f"meta.json: layer {layer['name']}: activation {layer['activation']!r}, "
                              f"expected one of {tuple(ACTIVATIONS)}")

        def linears(block):
            return torch.nn.ModuleList(torch.nn.Linear(l["in"], l["out"], bias=l["bias"]) for l in block)

        # A nearest_concat layer (knn_mlp) opens the encoder; the rest are Linear layers.
        self.encoder = torch.nn.ModuleList(
            NearestConcat(l) if l["kind"] == "nearest_concat" else torch.nn.Linear(l["in"], l["out"], bias=l["bias"])
            for l in blocks["encoder"])
        try:
            self.graph_conv = GRAPH_LAYERS[conv["kind"]](conv)
        except KeyError as e:
            raise BadFile(f"meta.json: graph_conv layer without {e}") from e
        self.graph_fc = linears(blocks["graph_fc"])
        self.policy = linears(blocks["policy"])
        if head["kind"] == "dueling_head":
            self.head = DuelingHead(head["in"], head["out"])
        elif head["kind"] == "dense":
            self.head = torch.nn.Linear(head["in"], head["out"], bias=head["bias"])
        else:
            raise BadFile(f"meta.json: head kind {head['kind']!r}, expected dense or dueling_head")
        self.activations = {l["name"]: ACTIVATIONS[l["activation"]] for l in layers}

    def _chain(self, name, modules, x, adjacency=None):
        for i, m in enumerate(modules):
            x = self.activations[f"{name}.{i}"](m(x, adjacency) if isinstance(m, NearestConcat) else m(x))
        return x

    def forward(self, features, adjacency, mask):
        """Q [B, N, A] of a batch: features [B, N, F], adjacency [B, N, N] (0/1), mask [B, N]."""
        e = self._chain("encoder", self.encoder, features, adjacency)
        g = self.graph_conv(e, adjacency)
        g = self._chain("graph_fc", self.graph_fc, g)
        h = self._chain("policy", self.policy, torch.cat([g, e], dim=-1))
        q = self.activations["head"](self.head(h))
        return q * mask.unsqueeze(-1).to(q.dtype)


def read_npz(path):
    """(meta, {name: numpy array}) of an exported file."""
    try:
        with np.load(path, allow_pickle=False) as z:
            arrays = {name: z[name] for name in z.files}
    # What a truncated or damaged archive raises: EOFError for an empty file, BadZipFile for a
    # lost directory or a bad CRC, NotImplementedError and zlib.error for a damaged method.
    except (OSError, ValueError, EOFError, NotImplementedError, zipfile.BadZipFile, zlib.error) as e:
        raise BadFile(f"{path}: not a readable .npz ({e})") from e
    if "meta.json" not in arrays:
        raise BadFile(f"{path}: no meta.json array (not written by grl-train --export)")
    try:
        meta = json.loads(arrays.pop("meta.json").tobytes().decode("utf-8"))
        meta["layers"]
    except (ValueError, KeyError) as e:
        raise BadFile(f"{path}: meta.json is not grl-train's metadata ({e})") from e
    return meta, arrays


def load(path, dtype=torch.float64):
    """(GrlQNetwork with the file's weights, meta) in `dtype`; the examples stay in the file."""
    meta, arrays = read_npz(path)
    net = GrlQNetwork(meta["layers"])
    weights = {k: torch.from_numpy(v) for k, v in arrays.items() if not k.startswith("example.")}
    expected = net.state_dict()
    if set(weights) != set(expected):
        raise BadFile(f"{path}: arrays {sorted(set(weights) ^ set(expected))} differ between the file "
                      f"and the network its meta.json describes")
    for k, v in weights.items():
        if tuple(v.shape) != tuple(expected[k].shape):
            raise BadFile(f"{path}: array {k} has shape {tuple(v.shape)}, expected {tuple(expected[k].shape)}")
    net.load_state_dict(weights)
    return net.to(dtype).eval(), meta


def examples(path, dtype=torch.float64):
    """(features, adjacency, mask, grl's q) of the file's example batch, as tensors."""
    _, arrays = read_npz(path)
    names = ("example.features", "example.adjacency", "example.mask", "example.q")
    missing = [n for n in names if n not in arrays]
    if missing:
        raise BadFile(f"{path}: no {', '.join(missing)}")
    f, a, m, q = (torch.from_numpy(arrays[n]) for n in names)
    return f.to(dtype), a, m, q


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("npz", help="the file grl-train --export --npz wrote")
    parser.add_argument("--tolerance", type=float, default=1e-5,
                        help="largest allowed |Q_torch - Q_grl| / max(1, max |Q_grl|) (default 1e-5)")
    parser.add_argument("--float32", action="store_true",
                        help="compute in float32 (default float64: the difference is grl's own rounding)")
    args = parser.parse_args()
    dtype = torch.float32 if args.float32 else torch.float64
    try:
        net, meta = load(args.npz, dtype)
        features, adjacency, mask, q_grl = examples(args.npz, dtype)
    except BadFile as e:
        print(f"load_npz_torch.py: {e}", file=sys.stderr)
        return 2
    with torch.no_grad():
        q = net(features, adjacency, mask)
    if q.shape != q_grl.shape:
        print(f"load_npz_torch.py: Q has shape {tuple(q.shape)}, example.q {tuple(q_grl.shape)}", file=sys.stderr)
        return 1
    q_grl = q_grl.to(dtype)
    err = (q - q_grl).abs().max().item()
    scale = max(1.0, q_grl.abs().max().item())
    agents = int(mask.sum().item())
    ok = err <= args.tolerance * scale
    print(f"{meta['algo']} ({meta.get('graph_layer', 'gcn')}, {meta['architecture']}, {meta['head']} head): max |Q_torch - Q_grl| = {err:.3g} "
          f"over {q.shape[0]} graphs, {agents} agent rows (tolerance {args.tolerance:g} x {scale:.3g}): "
          + ("ok" if ok else "MISMATCH"))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
