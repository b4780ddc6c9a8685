"""mdvae.StreamingDenoiser: frames leave `lookahead` pushes late, in order, and are the frames
`mdvae stream` writes when it replays the same file; bad frames and settings raise mdvae.Error."""
import numpy as np
import pytest

import mdvae
from conftest import BODY, MODEL, SAMPLE, run_cli


def stream_all(streamer, joints, mask, lookahead):
    """Every frame of a clip pushed, then finish(); checks each frame's lateness on the way."""
    out = {}
    for t in range(joints.shape[0]):
        for f in streamer.push(joints[t], mask[t]):
            assert f["index"] == t - lookahead  # exactly L pushes late, oldest first
            out[f["index"]] = f
    for f in streamer.finish():
        out[f["index"]] = f
    return out


def test_equals_the_cli_replay(sample, tmp_path):
    n = 60
    joints, mask = sample["joints"][:n], sample["mask"][:n]
    clip = tmp_path / "clip.npz"
    np.savez(clip, joints=joints, mask=mask, fps=sample["fps"])
    done = run_cli("stream", "--model", MODEL, "--stream_lookahead", "3", clip, "-o", tmp_path / "cli.npz")
    assert done.returncode == 0, done.stderr
    with np.load(tmp_path / "cli.npz") as f:
        cli = {k: f[k] for k in f.files}
    streamer = mdvae.StreamingDenoiser(str(MODEL), body=str(BODY), lookahead=3)
    frames = stream_all(streamer, joints, mask, 3)
    assert sorted(frames) == list(range(n))
    got = np.stack([frames[t]["joints"] for t in range(n)])
    np.testing.assert_allclose(got, cli["joints"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(np.stack([frames[t]["noise_variance"] for t in range(n)]), cli["noise_variance"],
                               rtol=1e-9, atol=0)
    assert frames[10]["decoded_joints"].shape == (22, 3)
    assert streamer.frames_pushed == 0  # finish() starts the stream again


def test_dropped_frames_keep_the_clock_and_are_filled(sample):
    streamer = mdvae.StreamingDenoiser(str(MODEL), body=str(BODY), lookahead=2, half_precision=False)
    seen = []
    for t in range(40):
        due = streamer.push_dropped() if 20 <= t < 23 else streamer.push(sample["joints"][t])
        seen += [f["index"] for f in due]
        for f in due:
            assert np.isfinite(f["joints"]).all()
    seen += [f["index"] for f in streamer.finish()]
    assert seen == list(range(40))


def test_bad_frames_and_settings_raise_one_line(sample):
    streamer = mdvae.StreamingDenoiser(str(MODEL), body=str(BODY))
    with pytest.raises(mdvae.Error, match=r"^push: joints must be 22 x 3 numbers, got 21$"):
        streamer.push(np.zeros((7, 3)))
    with pytest.raises(mdvae.Error, match=r"^push: mask must be 22 values, got 3$"):
        streamer.push(sample["joints"][0], mask=[1, 0, 1])
    with pytest.raises(mdvae.Error, match=r"^stream: look-ahead must be >= 0 frames, got -1$"):
        mdvae.StreamingDenoiser(str(MODEL), body=str(BODY), lookahead=-1)
    with pytest.raises(mdvae.Error, match="no best.npz or checkpoint.npz"):
        mdvae.StreamingDenoiser("/nonexistent/model", body=str(BODY))
