"""Bad input raises mdvae.Error carrying the one-line message the library (and so the CLI) gives."""
import numpy as np
import pytest

import mdvae
from conftest import BODY, MODEL, run_cli


def message(call):
    with pytest.raises(mdvae.Error) as caught:
        call()
    text = str(caught.value)
    assert "\n" not in text
    return text


def cli_error(*args):
    done = run_cli(*args)
    assert done.returncode != 0
    return done.stderr.strip().splitlines()[-1]


def test_error_is_a_runtime_error():
    assert issubclass(mdvae.Error, RuntimeError)


def test_missing_model_folder_as_the_cli_says(tmp_path, sample):
    missing = tmp_path / "no-such-model"
    text = message(lambda: mdvae.Denoiser(str(missing)))
    assert text == f"{missing}: no best.npz or checkpoint.npz (not a denoiser model folder?)"
    np.savez(tmp_path / "in.npz", joints=sample["joints"][:10], fps=30.0)
    assert cli_error("denoise", "--model", missing, tmp_path / "in.npz", "-o", tmp_path / "out.npz") == \
        f"mdvae denoise: {text}"


def test_missing_body():
    missing = "/nonexistent/body.npz"
    assert message(lambda: mdvae.Denoiser(str(MODEL), body=missing)) == \
        f"{missing}: body model not found (run `mdvae make-body` or pass --body)"
    assert "body model not found" in message(lambda: mdvae.BodyModel(missing))


def test_wrong_joint_count_as_the_cli_says(tmp_path, denoiser):
    joints = np.zeros((10, 21, 3))
    path = tmp_path / "bad.npz"
    np.savez(path, joints=joints, fps=30.0)
    text = message(lambda: denoiser.denoise(joints, name=str(path)))
    assert text == f"{path}: joints must be [N,22,3], got [10, 21, 3]"
    assert cli_error("denoise", "--model", MODEL, path, "-o", tmp_path / "out.npz") == f"mdvae denoise: {text}"


def test_shape_errors_name_the_input(denoiser):
    assert message(lambda: denoiser.denoise(np.zeros((10, 22)))) == "denoise: joints must be [N,22,3], got [10, 22]"
    assert message(lambda: denoiser.denoise(np.zeros((0, 22, 3)))) == "denoise: empty clip (0 frames)"
    assert message(lambda: denoiser.denoise(np.zeros((10, 22, 3)), mask=np.ones((10, 21), bool))) == \
        "denoise: mask must be [10,22], got [10, 21]"


def test_wrong_dtype(denoiser):
    assert message(lambda: denoiser.denoise(np.zeros((10, 22, 3), np.complex128))) == \
        "denoise: joints must be an array of float32 or float64 numbers, got complex128"
    assert message(lambda: denoiser.denoise(np.full((10, 22, 3), "x"))) == \
        "denoise: joints must be an array of float32 or float64 numbers, got <U1"
    assert message(lambda: denoiser.denoise(np.zeros((10, 22, 3)), mask=np.full((10, 22), "1"))) == \
        "denoise: mask must be an array of bool or numbers, got <U1"


def test_nan_only_input(denoiser):
    assert message(lambda: denoiser.denoise(np.full((5, 22, 3), np.nan), name="clip7")) == \
        "clip7: no observed joint in 5 frames"
    assert message(lambda: denoiser.denoise(np.zeros((5, 22, 3)), mask=np.zeros((5, 22)))) == \
        "denoise: no observed joint in 5 frames"


def test_bad_settings(denoiser, sample):
    joints = sample["joints"][:20]
    assert message(lambda: denoiser.denoise(joints, fps=0.0)) == "denoise: frame rate must be > 0, got 0"
    assert message(lambda: denoiser.denoise(joints, mode="fast")).startswith("mode: ")
    assert message(lambda: denoiser.denoise(joints * 1e4)).startswith("denoise: 'joints' has a coordinate of")
    assert message(lambda: mdvae.set_threads(0)) == "set_threads: threads must be >= 1, got 0"
