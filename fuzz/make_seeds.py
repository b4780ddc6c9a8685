#!/usr/bin/env python3
"""Seed corpora for the fuzz targets (docs/fuzzing.md), made from the repository's own files.

    make_seeds.py REPO_ROOT OUT_DIR

writes OUT_DIR/<target>/* : small valid inputs of every form each reader accepts, cut down from
the real files (the shipped samples, body, model, BVH takes, configs and joint maps) so that a
fuzzer starts from inputs that reach deep into the parser, and runs fast.
"""
import io
import json
import os
import sys
import zipfile

import numpy as np


def npy_bytes(array, allow_pickle=False, fortran=False):
    buf = io.BytesIO()
    np.save(buf, np.asfortranarray(array) if fortran else array, allow_pickle=allow_pickle)
    return buf.getvalue()


def npz_bytes(arrays, compressed=True, zip64=False):
    buf = io.BytesIO()
    method = zipfile.ZIP_DEFLATED if compressed else zipfile.ZIP_STORED
    with zipfile.ZipFile(buf, "w", method) as z:
        for key, value in arrays.items():
            with z.open(key + ".npy", "w", force_zip64=zip64) as f:
                f.write(npy_bytes(value))
    return buf.getvalue()


def write(out, target, name, data):
    os.makedirs(os.path.join(out, target), exist_ok=True)
    with open(os.path.join(out, target, name), "wb") as f:
        f.write(data if isinstance(data, bytes) else data.encode())


def load(path):
    with np.load(path, allow_pickle=False) as d:
        return {k: d[k] for k in d.keys()}


def tiny_model(checkpoint):
    """The shipped denoiser's checkpoint cut to widths 16 and latent 4 (same keys and structure).

    The widths come from its prior's config, so that the cut follows whichever model ships: the
    hidden width H (LSTM and MLPs), the LSTM's initial state (2H) and gates (4H), the latent L and
    its mean and log-variance (2L), and the two layers that concatenate a hidden state with the
    state (2H + state, the posterior) or with the observation's two features (H + 2 obs, q_gamma).
    """
    d = load(checkpoint)
    p = json.loads(str(d["prior_config"]))
    c = json.loads(str(d["config"]))
    h, latent, state, obs2 = p["lstm_hidden"], p["latent_dim"], p["state_dim"], 2 * c["observation_dim"]
    width = {p["mlp_hidden"]: 16, h: 16, 2 * h: 32, 4 * h: 64, latent: 4, 2 * latent: 8,
             2 * h + state: 32 + state, h + obs2: 16 + obs2}
    out = {}
    rng = np.random.default_rng(0)
    for k, a in d.items():
        if k.startswith("model/"):
            shape = tuple(width.get(s, s) for s in a.shape)
            out[k] = (rng.standard_normal(shape) * 0.1).astype(np.float32)
        else:
            out[k] = a
    prior = json.loads(str(d["prior_config"]))
    prior.update(latent_dim=4, lstm_hidden=16, mlp_hidden=16, comment="fuzz seed")
    out["prior_config"] = np.array(json.dumps(prior))
    config = json.loads(str(d["config"]))
    config["prior_config"] = json.dumps(prior)
    out["config"] = np.array(json.dumps(config))
    return out


def tiny_body(body):
    """One vertex per joint: the real body's rest joints and their shape directions."""
    d = load(body)
    j = d["J_regressor"].astype(np.float64)
    joints = j @ d["v_template"]
    n = joints.shape[0]
    return {
        "v_template": joints,
        "shapedirs": np.einsum("jv,vcb->jcb", j, d["shapedirs"][:, :, :4]),
        "posedirs": np.zeros((n, 3, 9 * (n - 1))),
        "J_regressor": np.eye(n),
        "weights": np.eye(n),
        "kintree_table": d["kintree_table"],
        "f": np.array([[0, 1, 2]], dtype=np.int64),
    }


def short_bvh(path, frames):
    text = open(path).read()
    head, motion = text.split("MOTION", 1)
    lines = motion.strip().splitlines()
    rows = lines[2:2 + frames]
    return head + "MOTION\nFrames: %d\n%s\n%s\n" % (len(rows), lines[1], "\n".join(rows))


def main():
    root, out = sys.argv[1], sys.argv[2]
    # npy: each dtype and layout the reader takes.
    write(out, "npy", "f4.npy", npy_bytes(np.arange(6, dtype=np.float32).reshape(2, 3)))
    write(out, "npy", "f8-0d.npy", npy_bytes(np.float64(2.5)))
    write(out, "npy", "f8-fortran.npy", npy_bytes(np.arange(6.0).reshape(2, 3), fortran=True))
    write(out, "npy", "i8.npy", npy_bytes(np.arange(4, dtype=np.int64)))
    write(out, "npy", "i4.npy", npy_bytes(np.arange(4, dtype=np.int32)))
    write(out, "npy", "u1.npy", npy_bytes(np.arange(4, dtype=np.uint8)))
    write(out, "npy", "bool.npy", npy_bytes(np.array([True, False, True])))
    write(out, "npy", "unicode.npy", npy_bytes(np.array("female")))
    write(out, "npy", "bytes.npy", npy_bytes(np.array(b"male")))
    pickled = npy_bytes(np.array("neutral", dtype=object), allow_pickle=True)
    write(out, "npy", "object.npy", pickled)
    # pickled strings: the data part of object arrays, protocols as numpy writes them.
    header_len = int.from_bytes(pickled[8:10], "little")
    write(out, "pickled_string", "0d.pkl", pickled[10 + header_len:])
    one = npy_bytes(np.array(["female"], dtype=object), allow_pickle=True)
    write(out, "pickled_string", "1elem.pkl", one[10 + int.from_bytes(one[8:10], "little"):])
    # npz: stored, deflated and zip64 archives.
    small = {"poses": np.zeros((2, 72)), "gender": np.array("male"), "fps": np.float64(30)}
    write(out, "npz", "stored.npz", npz_bytes(small, compressed=False))
    write(out, "npz", "deflated.npz", npz_bytes(small))
    write(out, "npz", "zip64.npz", npz_bytes(small, zip64=True))
    # Denoising inputs: the shipped samples' first frames.
    for name in sorted(os.listdir(os.path.join(root, "data/samples"))):
        if not name.endswith(".npz"):
            continue
        d = load(os.path.join(root, "data/samples", name))
        cut = {k: (v[:8] if v.ndim >= 1 and v.shape[0] == d["joints"].shape[0] else v) for k, v in d.items()}
        write(out, "observation", name, npz_bytes(cut))
        write(out, "npz_rows", name, npz_bytes(cut, compressed=False))
        write(out, "npz_rows", "deflated-" + name, npz_bytes(cut))
        write(out, "npz", name, npz_bytes(cut, compressed=False))
    write(out, "body_model", "tiny-body.npz", npz_bytes(tiny_body(os.path.join(root, "data/body/neutral.npz"))))
    write(out, "model_folder", "tiny-model.npz", npz_bytes(tiny_model(os.path.join(root, "data/models/default/best.npz"))))
    # BVH: the shipped takes, a few frames each.
    for name in sorted(os.listdir(os.path.join(root, "data/mocap"))):
        if name.endswith(".bvh"):
            write(out, "bvh", name, short_bvh(os.path.join(root, "data/mocap", name), 3))
    # JSON: the first byte picks the reader (json_fuzzer.cc).
    for i, path in enumerate(sorted(os.listdir(os.path.join(root, "configs")))):
        text = open(os.path.join(root, "configs", path)).read()
        write(out, "json", "flat-" + path, "\x00" + text)
        write(out, "json", "prior-" + path, "\x01" + text)
    write(out, "json", "denoiser.json", "\x02" + open(os.path.join(root, "data/models/default/denoiser.json")).read())
    for path in sorted(os.listdir(os.path.join(root, "data/joint_maps"))):
        write(out, "json", "map-" + path, "\x03" + open(os.path.join(root, "data/joint_maps", path)).read())


if __name__ == "__main__":
    main()
