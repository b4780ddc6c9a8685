"""The README's Python example, taken from README.md and run, so that the two cannot drift."""
import os
import re
import subprocess
import sys
import textwrap

from conftest import SOURCE

COMMAND = "PYTHONPATH=build/python python3 - <<'EOF'"


def readme_example():
    """The script of the README's here-document that starts with COMMAND."""
    lines = (SOURCE / "README.md").read_text().splitlines()
    starts = [k for k, line in enumerate(lines) if line.strip() == COMMAND]
    assert len(starts) == 1, f"README.md should show `{COMMAND}` once"
    end = next(k for k in range(starts[0] + 1, len(lines)) if lines[k].strip() == "EOF")
    return textwrap.dedent("\n".join(lines[starts[0] + 1:end])) + "\n"


def test_the_readme_example_is_five_lines():
    assert len(readme_example().strip().splitlines()) <= 5


def test_the_readme_example_runs_from_the_source_tree():
    # From the source tree as the README says, with the module this build made (ctest's
    # PYTHONPATH: build/python of the default build folder) and the interpreter running the tests.
    done = subprocess.run([sys.executable, "-"], input=readme_example(), cwd=SOURCE, env=dict(os.environ),
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    found = re.search(r"\(185, 22, 3\) MPJPE \(mm\): noisy ([0-9.]+) denoised ([0-9.]+)", done.stdout)
    assert found, done.stdout
    noisy, denoised = map(float, found.groups())
    assert denoised < noisy
