"""The metrics against numpy computations of their definitions (docs/evaluation.md)."""
import numpy as np
import pytest

import mdvae


def walk(n=12, j=24, seed=0):
    """A random smooth-ish motion [n,j,3] and a noisy copy."""
    rng = np.random.default_rng(seed)
    gt = np.cumsum(rng.normal(0, 0.01, (n, j, 3)), axis=0) + rng.normal(0, 0.3, (1, j, 3))
    return gt + rng.normal(0, 0.02, gt.shape), gt


def test_mpjpe_is_the_mean_distance_over_the_22_body_joints():
    pred, gt = walk()
    expected = 1000 * np.linalg.norm(pred[:, :22] - gt[:, :22], axis=-1).mean()
    assert mdvae.mpjpe_mm(pred, gt) == pytest.approx(expected, rel=1e-12)
    # Missing ground truth (NaN) is left out of the mean.
    gt_missing = gt.copy()
    gt_missing[2, 5] = np.nan
    keep = np.ones((12, 22), bool)
    keep[2, 5] = False
    expected = 1000 * np.linalg.norm(pred[:, :22] - gt[:, :22], axis=-1)[keep].mean()
    assert mdvae.mpjpe_mm(pred, gt_missing) == pytest.approx(expected, rel=1e-12)
    assert mdvae.mpjpe_mm(pred.astype(np.float32), gt) == pytest.approx(mdvae.mpjpe_mm(pred, gt), rel=1e-6)


def test_pa_mpjpe_forgives_a_similarity_transform():
    _, gt = walk()
    angle = 0.7
    rot = np.array([[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0], [0, 0, 1]])
    pred = 1.3 * gt @ rot.T + np.array([0.5, -2.0, 0.1])
    assert mdvae.mpjpe_mm(pred, gt) > 100
    assert mdvae.pa_mpjpe_mm(pred, gt) == pytest.approx(0, abs=1e-6)


def test_v2v():
    pred, gt = walk(j=50)
    assert mdvae.v2v_mm(pred, gt) == pytest.approx(1000 * np.linalg.norm(pred - gt, axis=-1).mean(), rel=1e-12)


def test_acceleration_error_and_magnitude():
    pred, gt = walk()
    fps = 30.0
    accel = lambda p: p[2:, :22] - 2 * p[1:-1, :22] + p[:-2, :22]
    per_frame2 = np.linalg.norm(accel(pred) - accel(gt), axis=-1).mean()
    e = mdvae.acceleration_error(pred, gt, fps=fps)
    assert e["m_per_s2"] == pytest.approx(per_frame2 * fps ** 2, rel=1e-12)
    assert e["mm_per_frame2"] == pytest.approx(per_frame2 * 1000, rel=1e-12)
    assert mdvae.acceleration_m_s2(pred, fps=fps) == pytest.approx(
        np.linalg.norm(accel(pred), axis=-1).mean() * fps ** 2, rel=1e-12)


def test_foot_skating_of_feet_sliding_on_the_floor():
    n, fps, speed = 10, 30.0, 0.3
    joints = np.zeros((n, 22, 3))
    joints[..., 2] = 1.0                                   # everything a metre up ...
    for foot in (7, 8, 10, 11):                            # ... but the feet, on the floor,
        joints[:, foot, 2] = 0.0
        joints[:, foot, 0] = np.arange(n) * speed / fps    # sliding along x
    s = mdvae.foot_skating(joints, fps=fps)
    assert s["contact_steps"] == 4 * (n - 1)
    assert s["mean_speed_m_s"] == pytest.approx(speed, rel=1e-12)
    lifted = joints.copy()
    lifted[..., 2] += np.arange(n)[:, None] * 0.5 / fps   # rising at 0.5 m/s: never in contact
    assert mdvae.foot_skating(joints, contact_joints=lifted, fps=fps)["contact_steps"] == 0


def test_score_motion_gathers_the_metrics():
    pred, gt = walk()
    s = mdvae.score_motion(pred, gt, fps=30.0)
    assert s["frames"] == 12
    assert s["mpjpe_mm"] == pytest.approx(mdvae.mpjpe_mm(pred, gt))
    assert s["pa_mpjpe_mm"] == pytest.approx(mdvae.pa_mpjpe_mm(pred, gt))
    assert s["accel_error_m_s2"] == pytest.approx(mdvae.acceleration_error(pred, gt)["m_per_s2"])
    assert np.isnan(s["v2v_mm"])  # no vertices given


def test_metric_errors():
    pred, gt = walk()
    with pytest.raises(mdvae.Error, match=r"^MPJPE: expected joints \[N,J>=22,3\], got \[12, 21, 3\]$"):
        mdvae.mpjpe_mm(pred[:, :21], gt[:, :21])
    with pytest.raises(mdvae.Error, match=r"^point error: frame counts differ: 12 vs 11$"):
        mdvae.mpjpe_mm(pred, gt[:11])
    with pytest.raises(mdvae.Error, match=r"^MPJPE: pred must be an array of float32 or float64 numbers, got complex"):
        mdvae.mpjpe_mm(pred.astype(np.complex128), gt)
    with pytest.raises(mdvae.Error, match=r"^acceleration: frame rate must be positive, got -1$"):
        mdvae.acceleration_m_s2(pred, fps=-1.0)
