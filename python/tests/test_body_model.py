"""mdvae.BodyModel.forward against the C++ side's joints and the model's own properties."""
import numpy as np
import pytest

import mdvae
from conftest import BODY


@pytest.fixture(scope="module")
def body():
    return mdvae.BodyModel(str(BODY))


def test_properties(body):
    assert body.num_joints == 24
    assert body.parents[0] == -1 and len(body.parents) == 24
    assert body.num_betas > 0 and body.num_vertices > 0
    assert mdvae.BodyModel().path == str(BODY)  # the default body


def test_joints_of_the_cli_output_are_its_motion_joints(body, cli_outputs):
    # `mdvae denoise` writes the exported motion (poses, trans, betas) and the C++ forward
    # kinematics of it (motion_joints); [N,156] poses with zero hands: the first 72 columns are
    # SMPL's 24 joints.
    cli = cli_outputs("regression")
    out = body.forward(cli["poses"][:, :72], betas=cli["betas"], trans=cli["trans"])
    assert out["joints"].shape == (cli["poses"].shape[0], 24, 3) and out["joints"].dtype == np.float64
    np.testing.assert_allclose(out["joints"][:, :22], cli["motion_joints"], rtol=0, atol=1e-5)


def test_translation_moves_every_joint_and_vertex(body):
    rng = np.random.default_rng(0)
    poses = rng.normal(0, 0.3, (3, 24, 3))
    betas = rng.normal(0, 1, body.num_betas)
    trans = rng.normal(0, 1, (3, 3))
    still = body.forward(poses, betas=betas, vertices=True)
    moved = body.forward(poses, betas=betas, trans=trans, vertices=True)
    assert moved["vertices"].shape == (3, body.num_vertices, 3)
    np.testing.assert_allclose(moved["joints"], still["joints"] + trans[:, None], atol=1e-12)
    np.testing.assert_allclose(moved["vertices"], still["vertices"] + trans[:, None], atol=1e-12)
    # Rotations turn about the root joint, which stays where the shape puts it; the pose moves
    # the other joints.
    rest = body.forward(np.zeros((1, 72)), betas=betas)["joints"]
    np.testing.assert_allclose(still["joints"][:, 0], np.repeat(rest[:, 0], 3, axis=0), atol=1e-12)
    assert np.abs(still["joints"][:, 1:] - rest[:, 1:]).max() > 0.01


def test_pose_shape_error(body):
    with pytest.raises(mdvae.Error, match=r"pose has shape \[2, 70\]"):
        body.forward(np.zeros((2, 70)))
