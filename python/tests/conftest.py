"""Shared fixtures of the Python module's tests: the committed sample, model and body, the
loaded denoiser, and `mdvae denoise` run on the sample (the CLI the results are held to).

Run by ctest (python/CMakeLists.txt), which sets PYTHONPATH to the built module and
MDVAE_BINARY to the built CLI. Both run with one thread, so that the float sums of the
networks run in the same order in both (another thread count moves the noise variances by
about 1e-5 relative: tests/denoise/denoise_outputs_test.cc)."""
import os
import pathlib
import subprocess
import time

import numpy as np
import pytest

import mdvae

SOURCE = pathlib.Path(__file__).resolve().parents[2]
SAMPLE = SOURCE / "data/samples/dataset-1_bye_active_001_joints-gaussian.npz"
MODEL = SOURCE / "data/models/default"
BODY = SOURCE / "data/body/neutral.npz"

# The small budgets of the fixtures' modes (scripts/make-denoise-output-fixtures.sh's).
MODE_FLAGS = {
    "regression": ({}, []),
    "optimize": ({"opt_iterations": 3}, ["--opt_iterations", "3"]),
    "finetune-clip": ({"finetune_clip_iterations": 2, "seed": 0}, ["--finetune_clip_iterations", "2", "--seed", "0"]),
}

mdvae.set_threads(1)
_STARTED = time.time()  # for the summary line (pytest's own start time is private)


def cli_binary():
    binary = os.environ.get("MDVAE_BINARY")
    if not binary:
        pytest.fail("MDVAE_BINARY is not set (run through ctest, or set it to build/mdvae)")
    return binary


def run_cli(command, *args):
    """`mdvae COMMAND ARGS...` at one thread; the completed process (never raises)."""
    return subprocess.run([cli_binary(), command, "--threads", "1", "--progress=false", *map(str, args)],
                          capture_output=True, text=True, timeout=300)


@pytest.fixture(scope="session")
def sample():
    with np.load(SAMPLE) as f:
        return {k: f[k] for k in f.files}


@pytest.fixture(scope="session")
def denoiser():
    return mdvae.Denoiser(str(MODEL))


@pytest.fixture(scope="session")
def cli_outputs(tmp_path_factory):
    """mode -> the arrays `mdvae denoise` writes for the sample (each mode run once)."""
    cache = {}

    def get(mode):
        if mode not in cache:
            out = tmp_path_factory.mktemp("cli") / f"{mode}.npz"
            done = run_cli("denoise", "--model", MODEL, "--mode", mode, "--regression_workers", "1",
                           *MODE_FLAGS[mode][1], SAMPLE, "-o", out)
            assert done.returncode == 0, done.stderr
            with np.load(out) as f:
                cache[mode] = {k: f[k] for k in f.files}
        return cache[mode]

    return get


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    """Also writes pytest's closing counts to $MDVAE_PYTEST_SUMMARY (ctest sets it), which
    scripts/test.sh prints after ctest's own summary: ctest shows a test's output only when it
    fails, and CI should show what pytest ran either way."""
    path = os.environ.get("MDVAE_PYTEST_SUMMARY")
    if not path:
        return
    parts, _ = terminalreporter.build_summary_stats_line()
    seconds = time.time() - _STARTED
    line = f"{', '.join(text for text, _ in parts)} in {seconds:.2f}s"
    pathlib.Path(path).write_text(f"python/tests (pytest {pytest.__version__}): {line}\n")
