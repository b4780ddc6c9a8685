"""mdvae.Denoiser.denoise: the CLI's result, shapes and dtypes, input handling, masks."""
import threading
import time

import numpy as np
import pytest

import mdvae
from conftest import MODE_FLAGS

# Keys of the CLI's .npz that are not arrays of the result (the AMASS header and the timing).
NOT_RESULT_KEYS = {"gender", "mocap_framerate", "runtime_s"}


@pytest.mark.parametrize("mode", ["regression", "optimize", "finetune-clip"])
def test_equals_the_cli_output(mode, denoiser, sample, cli_outputs):
    cli = cli_outputs(mode)
    out = denoiser.denoise(sample["joints"], fps=float(sample["fps"]), mask=sample["mask"], mode=mode,
                           **MODE_FLAGS[mode][0])
    missing = set(cli) - NOT_RESULT_KEYS - set(out)
    assert not missing, f"keys of the CLI's output missing from the Python result: {sorted(missing)}"
    for key in set(cli) - NOT_RESULT_KEYS:
        if key == "fps":
            assert out["fps"] == float(cli["fps"])
        elif key == "mask":
            np.testing.assert_array_equal(out["mask"], cli["mask"] != 0)
        elif key == "noise_variance":  # m^2, spanning orders of magnitude
            np.testing.assert_allclose(out[key], cli[key], rtol=1e-5, atol=0, err_msg=key)
        else:
            np.testing.assert_allclose(out[key], cli[key], rtol=0, atol=1e-5, err_msg=key)
    assert (out["summary"] == "") == (mode == "regression")


def test_shapes_and_dtypes(denoiser, sample):
    n = sample["joints"].shape[0]
    out = denoiser.denoise(sample["joints"], fps=float(sample["fps"]))
    expected = {
        "joints": (n, 22, 3), "motion_joints": (n, 22, 3), "decoded_joints": (n, 22, 3),
        "poses": (n, 156), "trans": (n, 3), "decoded_poses": (n, 156), "decoded_trans": (n, 3),
        "noise_variance": (n, 22), "mask": (n, 22),
    }
    for key, shape in expected.items():
        assert out[key].shape == shape, key
        assert out[key].dtype == (np.bool_ if key == "mask" else np.float64), key
        assert out[key].flags.c_contiguous and out[key].flags.owndata, key
    assert out["betas"].ndim == 1 and out["betas"].dtype == np.float64
    assert np.isfinite(out["joints"]).all()
    assert out["fps"] == float(sample["fps"])


def test_denoising_beats_the_noisy_input(denoiser, sample):
    out = denoiser.denoise(sample["joints"], fps=float(sample["fps"]))
    noisy = mdvae.mpjpe_mm(sample["joints"], sample["gt_joints"])
    assert mdvae.mpjpe_mm(out["joints"], sample["gt_joints"]) < 0.6 * noisy


def test_input_is_read_not_written(denoiser, sample):
    joints = sample["joints"][:40].copy()
    joints[3, 5] = np.nan
    before = joints.copy()
    denoiser.denoise(joints)
    np.testing.assert_array_equal(joints, before)


def test_any_layout_and_real_dtype_gives_the_same_result(denoiser, sample):
    joints = np.ascontiguousarray(sample["joints"][:40])
    reference = denoiser.denoise(joints)
    # A Fortran-order copy and a strided view are converted (exactly) to C-order float64.
    fortran = denoiser.denoise(np.asfortranarray(joints))
    strided = denoiser.denoise(np.repeat(joints, 2, axis=0)[::2])
    big_endian = denoiser.denoise(joints.astype(">f8"))
    listed = denoiser.denoise(joints.tolist())
    for other in (fortran, strided, big_endian, listed):
        np.testing.assert_array_equal(other["joints"], reference["joints"])
    # float32 is read as it is: the result moves by about float32's rounding of the input.
    single = denoiser.denoise(joints.astype(np.float32))
    np.testing.assert_allclose(single["joints"], reference["joints"], rtol=0, atol=1e-5)
    assert not np.array_equal(single["joints"], reference["joints"])


def test_mask_none_means_all_finite_entries(denoiser, sample):
    joints = sample["joints"][:40]
    none = denoiser.denoise(joints)
    ones = denoiser.denoise(joints, mask=np.ones((40, 22), bool))
    np.testing.assert_array_equal(none["joints"], ones["joints"])
    assert none["mask"].all()


def test_masked_entries_are_missing_as_nan_entries_are(denoiser, sample):
    joints = sample["joints"][:40].copy()
    mask = np.ones((40, 22), bool)
    mask[10:20, 4] = False   # a knee dropped for 10 frames
    mask[25] = False         # a whole frame dropped
    masked = denoiser.denoise(joints, mask=mask)
    np.testing.assert_array_equal(masked["mask"], mask)
    with_nan = joints.copy()
    with_nan[~mask] = np.nan
    nan = denoiser.denoise(with_nan)
    np.testing.assert_array_equal(nan["mask"], mask)
    np.testing.assert_array_equal(nan["joints"], masked["joints"])
    # Numbers are a mask too (nonzero = observed), e.g. the sample files' uint8.
    as_uint8 = denoiser.denoise(joints, mask=mask.astype(np.uint8))
    np.testing.assert_array_equal(as_uint8["joints"], masked["joints"])
    # And the mask matters: the dropped entries are not the observed values.
    unmasked = denoiser.denoise(joints)
    assert not np.array_equal(unmasked["joints"], masked["joints"])


def test_the_gil_is_released_while_it_works(denoiser, sample):
    # The main thread keeps stamping the time while another thread denoises: with the GIL held
    # through the C++ call, no stamp could fall inside it.
    span = {}

    def work():
        span["start"] = time.perf_counter()
        denoiser.denoise(sample["joints"])
        span["end"] = time.perf_counter()

    worker = threading.Thread(target=work)
    stamps = []
    worker.start()
    while worker.is_alive():
        stamps.append(time.perf_counter())
        time.sleep(0.001)
    worker.join()
    start, end = span["start"], span["end"]
    middle = [t for t in stamps if start + 0.25 * (end - start) < t < end - 0.25 * (end - start)]
    assert middle, f"no Python ran during the {end - start:.3f} s call"


def test_model_properties(denoiser):
    assert repr(denoiser) == f"mdvae.Denoiser('{denoiser.model_dir}', body='{denoiser.body_path}')"
    assert denoiser.model_dir.endswith("data/models/default")
    assert denoiser.body_path.endswith("neutral.npz")
    assert denoiser.inference["decoder_variance_cm2"] > 0
