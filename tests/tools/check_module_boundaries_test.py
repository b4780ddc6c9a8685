#!/usr/bin/env python3
"""scripts/check_module_boundaries.py on small made-up trees: each rule caught, each allowed
include let through (run by ctest as module_boundaries_rules)."""
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts",
                      "check_module_boundaries.py")


def run_on(files):
    """Writes {relative path: text} under a temporary root; returns (exit code, stdout)."""
    with tempfile.TemporaryDirectory() as root:
        for rel, text in files.items():
            path = os.path.join(root, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w") as f:
                f.write(text)
        done = subprocess.run([sys.executable, SCRIPT, root], capture_output=True, text=True)
        return done.returncode, done.stdout


class ModuleBoundaries(unittest.TestCase):
    def test_own_machinery_and_own_tests_are_allowed(self):
        code, out = run_on({
            "src/io/npz.h": '#include "io/npy.h"\n',
            "src/io/npz.cc": '#include "io/internal/zip.h"\n',
            "src/io/internal/zip.h": "",
            "tests/io/zip_test.cc": '#include "io/internal/zip.h"\n',
            "src/io/README.md": '#include "prior/internal/x.h"\n'})  # not a source file
        self.assertEqual(code, 0, out)
        self.assertIn("0 violation(s) in 4 files", out)

    def test_another_module_including_internals_is_caught(self):
        code, out = run_on({
            "src/io/internal/zip.h": "",
            "src/prior/checkpoint.cc": 'int x;\n#include "io/internal/zip.h"\n'})
        self.assertEqual(code, 1)
        self.assertIn("src/prior/checkpoint.cc:2: includes io/internal/zip.h (another module's internals)", out)

    def test_apps_and_other_modules_tests_are_caught(self):
        code, out = run_on({
            "src/io/internal/zip.h": "",
            "apps/mdvae/main.cc": '#include "io/internal/zip.h"\n',
            "tests/prior/x_test.cc": '  #  include "io/internal/zip.h"\n'})
        self.assertEqual(code, 1)
        self.assertIn("apps/mdvae/main.cc:1:", out)
        self.assertIn("tests/prior/x_test.cc:1:", out)
        self.assertIn("2 violation(s)", out)

    def test_public_header_pulling_in_internals_is_caught(self):
        code, out = run_on({"src/io/npz.h": '#include "io/internal/zip.h"\n'})
        self.assertEqual(code, 1)
        self.assertIn("src/io/npz.h:1: includes io/internal/zip.h (a public header pulls in", out)

    def test_root_without_src_is_refused(self):
        with tempfile.TemporaryDirectory() as root:
            done = subprocess.run([sys.executable, SCRIPT, root], capture_output=True, text=True)
        self.assertEqual(done.returncode, 2)
        self.assertIn("no src/ folder", done.stderr)


if __name__ == "__main__":
    unittest.main()
