#!/usr/bin/python3
"""grl-train --export CHECKPOINT --npz FILE, read back by NumPy and rebuilt in PyTorch.

    test_npz_export.py GRL_TRAIN SCRIPTS/load_npz_torch.py round_trip|bad_input [WORK_DIR]

round_trip: one short training run each of dqn (plain head), d3qn (dueling head), d3qn on
the self-loops architecture and d3qn on graph attention and on GraphSAGE; each checkpoint exported. The archive is checked without grl's
code: every entry stored uncompressed with a good CRC (zipfile), every .npy header version
1.0 and 64-byte aligned, the array names and shapes the ones docs/architecture.md lists, every
weight equal to its block of the checkpoint's "online" section (parsed here from the format in
include/grl/io/checkpoint.hpp, layout "W row-major In x Out, then bias", transposed to
PyTorch's Out x In), meta.json's fields; a second export is byte-identical. Then
scripts/load_npz_torch.py rebuilds each network and matches grl's Q on the example batch, and
fails (exit 1) on a file with one weight changed.

bad_input: a missing checkpoint (exit 2, the file named, as --eval), a truncated one (3), a
baseline run's checkpoint (2), a checkpoint of another shape (head or graph layer) or another
agent than its config.json says (3), no config.json
beside the checkpoint (2), an --npz that cannot be written (1, the path named, nothing left
behind), --export without --npz or with a training option (2); load_npz_torch.py on a file
that is not an export or does not exist (2).

Everything happens in a fresh directory (tempfile.mkdtemp) under WORK_DIR (default TMPDIR),
removed at the end.
"""

import io
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import zipfile

import numpy as np

GRL_TRAIN, SCRIPT, CASE = sys.argv[1], sys.argv[2], sys.argv[3]
WORK = sys.argv[4] if len(sys.argv) > 4 else tempfile.gettempdir()

N, F, A = 40, 8, 3


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True, stdin=subprocess.DEVNULL)


def small_config(tmp):
    """As tests/train/run_program.hpp's small_config: 300-step episodes, updates from the start."""
    return {"random_steps": 50, "replay_capacity": 5000, "replay_start_size": 32, "batch_size": 8,
            "target_update_interval": 50, "episodes": 1, "test_episodes": 0,
            "scenario": {"horizon": 300, "warmup_steps": 20, "work_dir": os.path.join(tmp, "sumo")}}


def train(tmp, name, *args):
    """A finished one-episode run in tmp/name; returns its directory."""
    config = os.path.join(tmp, "config.json")
    if not os.path.exists(config):
        with open(config, "w") as f:
            json.dump(small_config(tmp), f)
    out = os.path.join(tmp, name)
    r = run([GRL_TRAIN, "--config", config, "--out", out, "--quiet", *args])
    assert r.returncode == 0, (name, r)
    assert os.path.exists(os.path.join(out, "checkpoint.grl")), name
    return out


def export(checkpoint, npz, *extra):
    return run([GRL_TRAIN, "--export", checkpoint, "--npz", npz, *extra])


def checkpoint_sections(path):
    """(shape signature, {section name: bytes}) of a grl checkpoint."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"GRLCKPT\0", path
    version, _, length, _ = struct.unpack_from("<IIQQ", data, 8)
    assert version == 1 and length == len(data) - 32, path
    pos = 32

    def take(n):
        nonlocal pos
        pos += n
        return data[pos - n:pos]

    def string():
        (n,) = struct.unpack("<Q", take(8))
        return take(n).decode()

    signature = string()
    (count,) = struct.unpack("<Q", take(8))
    sections = {}
    for _ in range(count):
        name = string()
        (n,) = struct.unpack("<Q", take(8))
        sections[name] = take(n)
    assert pos == len(data), path
    return signature, sections


def attention_width(l):
    """Columns per head of a graph_attention layer."""
    return l["out"] // l["heads"] if l["combine"] == "concat" else l["out"]


def expected_arrays(layers):
    """{name: shape} of the weights, derived from meta.json's layers as docs/architecture.md says."""
    out = {}
    for l in layers:
        if l["kind"] == "graph_attention":
            h, c = l["heads"], attention_width(l)
            out.update({"graph_conv.lin.weight": (h * c, l["in"]), "graph_conv.att_src": (1, h, c),
                        "graph_conv.att_dst": (1, h, c)})
            if l["bias"]:
                out["graph_conv.bias"] = (l["out"],)
        elif l["kind"] == "graph_sage":
            out["graph_conv.lin_l.weight"] = (l["out"], l["in"])
            if l["root"]:
                out["graph_conv.lin_r.weight"] = (l["out"], l["in"])
            if l["bias"]:
                out["graph_conv.lin_l.bias"] = (l["out"],)
        elif l["kind"] == "dueling_head":
            out.update({"head.value.weight": (1, l["in"]), "head.value.bias": (1,),
                        "head.advantage.weight": (l["out"], l["in"]), "head.advantage.bias": (l["out"],)})
        else:
            out[l["name"] + ".weight"] = (l["out"], l["in"])
            if l["bias"]:
                out[l["name"] + ".bias"] = (l["out"],)
    return out


def check_weights_match_checkpoint(arrays, layers, online):
    """Each layer's block of the flat online parameters is W (In x cols, row-major), then b."""
    offset = 0

    def take(n):
        nonlocal offset
        offset += n
        return online[offset - n:offset]

    for l in layers:
        if l["kind"] == "graph_attention":  # W (In x H*C), a_src (H x C), a_dst (H x C), b
            h, c = l["heads"], attention_width(l)
            assert np.array_equal(arrays["graph_conv.lin.weight"], take(l["in"] * h * c).reshape(l["in"], h * c).T)
            assert np.array_equal(arrays["graph_conv.att_src"], take(h * c).reshape(1, h, c))
            assert np.array_equal(arrays["graph_conv.att_dst"], take(h * c).reshape(1, h, c))
            if l["bias"]:
                assert np.array_equal(arrays["graph_conv.bias"], take(l["out"]))
            continue
        if l["kind"] == "graph_sage":  # W_neigh, W_root (In x Out each), b
            for name in ("lin_l", "lin_r") if l["root"] else ("lin_l",):
                w = take(l["in"] * l["out"]).reshape(l["in"], l["out"])
                assert np.array_equal(arrays[f"graph_conv.{name}.weight"], w.T), name
            if l["bias"]:
                assert np.array_equal(arrays["graph_conv.lin_l.bias"], take(l["out"]))
            continue
        cols = 1 + l["out"] if l["kind"] == "dueling_head" else l["out"]
        w = online[offset:offset + l["in"] * cols].reshape(l["in"], cols)
        offset += l["in"] * cols
        b = None
        if l["bias"]:
            b = online[offset:offset + cols]
            offset += cols
        if l["kind"] == "dueling_head":
            pieces = [("head.value", slice(0, 1)), ("head.advantage", slice(1, cols))]
        else:
            pieces = [(l["name"], slice(0, cols))]
        for name, s in pieces:
            assert np.array_equal(arrays[name + ".weight"], w[:, s].T), name
            if b is not None:
                assert np.array_equal(arrays[name + ".bias"], b[s]), name
    assert offset == online.size, (offset, online.size)


def check_archive(npz):
    """The ZIP and .npy structure, with zipfile and the raw header bytes."""
    with zipfile.ZipFile(npz) as z:
        assert z.testzip() is None, npz  # every CRC-32 matches
        for info in z.infolist():
            assert info.compress_type == zipfile.ZIP_STORED, info.filename
            assert info.filename.endswith(".npy"), info.filename
            raw = z.read(info)
            assert raw[:8] == b"\x93NUMPY\x01\x00", info.filename
            (hlen,) = struct.unpack_from("<H", raw, 8)
            assert (10 + hlen) % 64 == 0 and raw[10 + hlen - 1:10 + hlen] == b"\n", info.filename
            header = raw[10:10 + hlen].decode("latin1")
            assert "'fortran_order': False" in header, header
            # NumPy's own header parser agrees, and the data is exactly what it announces.
            f = io.BytesIO(raw)
            assert np.lib.format.read_magic(f) == (1, 0)
            shape, fortran, dtype = np.lib.format.read_array_header_1_0(f)
            assert not fortran and dtype.str in ("<f4", "|u1"), (info.filename, dtype)
            assert len(raw) - f.tell() == dtype.itemsize * int(np.prod(shape)), info.filename


def check_export(run_dir, algo, architecture, head, tmp, graph_layer="gcn"):
    name = os.path.basename(run_dir)
    checkpoint = os.path.join(run_dir, "checkpoint.grl")
    npz = os.path.join(tmp, name + ".npz")
    r = export(checkpoint, npz)
    assert r.returncode == 0, (name, r)
    assert npz in r.stdout and algo in r.stdout, r.stdout
    check_archive(npz)
    with np.load(npz, allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    meta = json.loads(arrays.pop("meta.json").tobytes().decode())
    signature, sections = checkpoint_sections(checkpoint)
    assert meta["algo"] == algo and meta["architecture"] == architecture and meta["head"] == head, meta
    assert meta["graph_layer"] == graph_layer, meta
    assert (meta["num_nodes"], meta["num_features"], meta["num_actions"]) == (N, F, A), meta
    assert meta["shape_signature"] == signature, (meta["shape_signature"], signature)
    aggregation = "self_loops" if architecture == "self_loops" else "dense"
    kind = {"gcn": "graph_conv", "gat": "graph_attention", "sage": "graph_sage"}[graph_layer]
    assert [(l["kind"], l["aggregation"]) for l in meta["layers"] if l["name"] == "graph_conv"] == \
        [(kind, aggregation)], meta
    names = [l["name"] for l in meta["layers"]]
    assert names == ["encoder.0", "encoder.1", "graph_conv", "graph_fc.0", "policy.0", "policy.1", "head"], names

    weights = {k: v for k, v in arrays.items() if not k.startswith("example.")}
    expected = expected_arrays(meta["layers"])
    assert {k: v.shape for k, v in weights.items()} == expected, (sorted(weights), sorted(expected))
    assert all(v.dtype == np.dtype("<f4") for v in weights.values())
    if graph_layer == "gcn":
        assert "graph_conv.bias" not in weights  # the paper's GCN has none
    assert weights["encoder.0.weight"].shape == (32, F) and weights["policy.0.weight"].shape == (32, 64)
    online = np.frombuffer(sections["online"], dtype="<f4")
    assert online.size == meta["parameter_count"]
    check_weights_match_checkpoint(weights, meta["layers"], online)
    # The online network, not the target one (they differ once updates ran).
    assert meta["checkpoint"]["updates"] > 0, meta["checkpoint"]
    assert not np.array_equal(online, np.frombuffer(sections["target"], dtype="<f4"))

    b = meta["example_graphs"]
    assert arrays["example.features"].shape == (b, N, F) and arrays["example.features"].dtype == np.float32
    assert arrays["example.adjacency"].shape == (b, N, N) and arrays["example.adjacency"].dtype == np.uint8
    assert arrays["example.mask"].shape == (b, N) and arrays["example.q"].shape == (b, N, A)
    adj, mask, q = arrays["example.adjacency"], arrays["example.mask"], arrays["example.q"]
    assert np.array_equal(adj, adj.transpose(0, 2, 1)) and set(np.unique(adj)) <= {0, 1}
    assert np.all(q[mask == 0] == 0) and np.any(q[mask == 1] != 0)
    assert 0 < mask.sum() < b * N and adj.sum() > adj.trace(axis1=1, axis2=2).sum()  # agents, edges

    with open(npz, "rb") as f:
        first = f.read()
    again = os.path.join(tmp, name + "-again.npz")
    assert export(checkpoint, again, "--quiet").returncode == 0
    with open(again, "rb") as f:
        assert f.read() == first, "two exports of one checkpoint differ"

    r = run([sys.executable, SCRIPT, npz])
    assert r.returncode == 0 and "ok" in r.stdout, (name, r)
    print(r.stdout.strip())

    # One weight changed: the rebuilt network no longer gives grl's Q.
    arrays["meta.json"] = np.frombuffer(json.dumps(meta).encode(), dtype=np.uint8)
    # A head weight: the head is linear, so the change reaches Q whatever ReLU units are dead.
    changed_weight = "head.value.weight" if "head.value.weight" in arrays else "head.weight"
    arrays[changed_weight] = arrays[changed_weight] + np.float32(0.5)
    changed = os.path.join(tmp, name + "-changed.npz")
    np.savez(changed, **arrays)
    r = run([sys.executable, SCRIPT, changed])
    assert r.returncode == 1 and "MISMATCH" in r.stdout, (name, r)


def round_trip(tmp):
    dqn = train(tmp, "dqn", "--algo", "dqn")
    d3qn = train(tmp, "d3qn", "--algo", "d3qn")
    self_loops = train(tmp, "d3qn_self_loops", "--algo", "d3qn", "--set", "architecture=self_loops")
    gat = train(tmp, "d3qn_gat", "--algo", "d3qn", "--set", "graph_layer=gat")
    sage = train(tmp, "dqn_sage", "--algo", "dqn", "--set", "graph_layer=sage")
    check_export(dqn, "dqn", "reference", "plain", tmp)
    check_export(d3qn, "d3qn", "reference", "dueling", tmp)
    check_export(self_loops, "d3qn", "self_loops", "dueling", tmp)
    check_export(gat, "d3qn", "reference", "dueling", tmp, "gat")
    check_export(sage, "dqn", "reference", "plain", tmp, "sage")


def knn_round_trip(tmp):
    """The merge's knn_mlp: its NearestConcat layer described in meta.json (k, position), no
    arrays of its own, and load_npz_torch.py's rebuild gives grl's Q (and not with a weight
    changed)."""
    config = os.path.join(tmp, "merge.json")
    small = small_config(tmp)
    small["scenario"] = {"horizon": 300, "work_dir": os.path.join(tmp, "sumo")}
    with open(config, "w") as f:
        json.dump(small, f)
    out = os.path.join(tmp, "merge_knn")
    r = run([GRL_TRAIN, "--scenario", "merge", "--config", config, "--set", "graph_layer=knn_mlp", "--algo", "d3qn",
             "--out", out, "--quiet"])
    assert r.returncode == 0, r
    npz = os.path.join(tmp, "merge_knn.npz")
    r = export(os.path.join(out, "checkpoint.grl"), npz)
    assert r.returncode == 0, r
    with np.load(npz, allow_pickle=False) as z:
        arrays = {k: z[k] for k in z.files}
    meta = json.loads(arrays["meta.json"].tobytes().decode())
    assert meta["graph_layer"] == "knn_mlp" and meta["scenario"] == "merge", meta
    first = meta["layers"][0]
    assert (first["name"], first["kind"], first["neighbours"], first["position"]) == \
        ("encoder.0", "nearest_concat", 4, 1), first
    assert (first["in"], first["out"]) == (8, 8 + 4 * 9), first
    assert not any(k.startswith("encoder.0.") for k in arrays), sorted(arrays)
    assert arrays["encoder.1.weight"].shape == (32, 44), arrays["encoder.1.weight"].shape
    r = run([sys.executable, SCRIPT, npz])
    assert r.returncode == 0 and "ok" in r.stdout, r
    print(r.stdout.strip())
    arrays["encoder.1.weight"] = arrays["encoder.1.weight"] + np.float32(0.5)
    changed = os.path.join(tmp, "merge_knn-changed.npz")
    np.savez(changed, **arrays)
    r = run([sys.executable, SCRIPT, changed])
    assert r.returncode == 1 and "MISMATCH" in r.stdout, r


def refused(r, status, *words):
    assert r.returncode == status, (status, r)
    for w in words:
        assert w in r.stderr, (w, r.stderr)


def bad_input(tmp):
    dqn = train(tmp, "dqn", "--algo", "dqn")
    npz = os.path.join(tmp, "out.npz")

    missing = os.path.join(tmp, "nowhere", "checkpoint.grl")
    refused(export(missing, npz), 2, missing, "no such checkpoint file")  # as --eval
    damaged = os.path.join(tmp, "damaged")
    shutil.copytree(dqn, damaged)
    with open(os.path.join(damaged, "checkpoint.grl"), "r+b") as f:
        f.truncate(100)
    refused(export(os.path.join(damaged, "checkpoint.grl"), npz), 3, "truncated")
    assert not os.path.exists(npz)

    rule = train(tmp, "rule", "--algo", "rule")
    refused(export(os.path.join(rule, "checkpoint.grl"), npz), 2, "baseline 'rule'", "no Q-network")
    assert not os.path.exists(npz)

    # A dueling network's checkpoint in a dqn run.
    foreign = os.path.join(tmp, "foreign")
    shutil.copytree(dqn, foreign)
    d3qn = train(tmp, "d3qn", "--algo", "d3qn")
    shutil.copy(os.path.join(d3qn, "checkpoint.grl"), os.path.join(foreign, "checkpoint.grl"))
    refused(export(os.path.join(foreign, "checkpoint.grl"), npz), 3, "another shape", "DuelingHead")

    # A graph-attention network's checkpoint in a run whose config.json says gcn.
    foreign_layer = os.path.join(tmp, "foreign_layer")
    shutil.copytree(dqn, foreign_layer)
    gat = train(tmp, "dqn_gat", "--algo", "dqn", "--set", "graph_layer=gat")
    shutil.copy(os.path.join(gat, "checkpoint.grl"), os.path.join(foreign_layer, "checkpoint.grl"))
    refused(export(os.path.join(foreign_layer, "checkpoint.grl"), npz), 3, "another shape", "GraphAttention")

    # The network of config.json's algo, but another agent: double_dqn's target rule.
    other_agent = os.path.join(tmp, "other_agent")
    shutil.copytree(dqn, other_agent)
    with open(os.path.join(other_agent, "config.json")) as f:
        config = json.load(f)
    config["algo"] = "double_dqn"
    with open(os.path.join(other_agent, "config.json"), "w") as f:
        json.dump(config, f)
    refused(export(os.path.join(other_agent, "checkpoint.grl"), npz), 3, "plain target rule", "double_dqn")

    alone = os.path.join(tmp, "alone")
    os.makedirs(alone)
    shutil.copy(os.path.join(dqn, "checkpoint.grl"), alone)
    refused(export(os.path.join(alone, "checkpoint.grl"), npz), 2, os.path.join(alone, "config.json"))
    assert not os.path.exists(npz)

    checkpoint = os.path.join(dqn, "checkpoint.grl")
    for target in (os.path.join(tmp, "no such dir", "w.npz"), os.path.join(tmp, "a directory")):
        os.makedirs(os.path.join(tmp, "a directory"), exist_ok=True)
        refused(export(checkpoint, target), 1, "cannot write --npz '" + target + "'")
        parent = os.path.dirname(target)
        left = os.listdir(parent) if os.path.isdir(parent) else []
        assert not [f for f in left if ".tmp" in f], left  # no temporary file stays behind
    assert os.listdir(os.path.join(tmp, "a directory")) == []

    refused(run([GRL_TRAIN, "--export", checkpoint]), 2, "--npz")
    refused(run([GRL_TRAIN, "--npz", npz]), 2, "--export")
    refused(export(checkpoint, npz, "--algo", "dqn"), 2, "--algo is not allowed")
    refused(export(checkpoint, npz, "--episodes", "3"), 2, "--episodes is not allowed")
    assert not os.path.exists(npz)

    not_export = os.path.join(tmp, "plain.npz")
    np.savez(not_export, x=np.zeros(3))
    for path in (not_export, os.path.join(tmp, "missing.npz")):
        r = run([sys.executable, SCRIPT, path])
        assert r.returncode == 2 and path in r.stderr, (path, r)


def main():
    os.makedirs(WORK, exist_ok=True)
    tmp = tempfile.mkdtemp(prefix="grl-npz-export-", dir=WORK)
    try:
        {"round_trip": round_trip, "knn_round_trip": knn_round_trip, "bad_input": bad_input}[CASE](tmp)
    finally:
        shutil.rmtree(tmp)
    print(CASE, "passed")


if __name__ == "__main__":
    main()
