#!/usr/bin/env python3
"""scripts/pick_tuned_setting.py: the rule on hand-made grids, and its exit code and message on
bad input (run by ctest as pick_tuned_setting_rules)."""
import os
import subprocess
import sys
import unittest

SCRIPT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts",
                      "pick_tuned_setting.py")

# The validation grid of a real run (sigma_x^2 x fusion widths): the lowest MPJPE (v9 3/1) is
# also the jerkiest; the narrowest-accel one (v4 3/3) is not the most accurate.
GRID = ("v4 3/3\t23.10\t2.56\n"
        "v4 3/1\t22.67\t3.33\n"
        "v9 3/3\t21.98\t2.66\n"
        "v9 3/1\t21.48\t3.39\n")


def run(stdin, *args):
    done = subprocess.run([sys.executable, SCRIPT, *args], input=stdin, capture_output=True, text=True)
    return done.returncode, done.stdout.strip(), done.stderr.strip()


class PickTunedSetting(unittest.TestCase):
    def test_without_limit_the_lowest_mpjpe(self):
        self.assertEqual(run(GRID), (0, "v9 3/1", ""))

    def test_limit_keeps_the_lowest_mpjpe_within_it(self):
        # 2.70 admits both 3/3 settings; of those v9 has the lower MPJPE.
        self.assertEqual(run(GRID, "--accel_limit", "2.70")[:2], (0, "v9 3/3"))
        # 2.60 admits v4 3/3 only; a limit exactly on a value admits it.
        self.assertEqual(run(GRID, "--accel_limit", "2.60")[:2], (0, "v4 3/3"))
        self.assertEqual(run(GRID, "--accel_limit", "2.56")[:2], (0, "v4 3/3"))
        # A limit every setting meets is the plain rule.
        self.assertEqual(run(GRID, "--accel_limit", "10")[:2], (0, "v9 3/1"))

    def test_limit_no_setting_meets_gives_the_lowest_accel(self):
        self.assertEqual(run(GRID, "--accel_limit", "1.0")[:2], (0, "v4 3/3"))

    def test_ties_keep_the_first_and_labels_keep_spaces(self):
        self.assertEqual(run("b model\t20\t3\na\t20\t2\n")[:2], (0, "b model"))

    def test_bad_input_is_one_line_and_exit_1(self):
        for text, words in (("", "no candidates"),
                            ("x\t20\n", "line 1: want label"),
                            ("ok\t1\t1\nx\tnan\t2\n", "line 2: scores of 'x' are not finite"),
                            ("x\t2O\t2\n", "line 1: scores of 'x' are not numbers")):
            code, out, err = run(text)
            self.assertEqual(code, 1, text)
            self.assertEqual(out, "", text)
            self.assertIn(words, err)
            self.assertEqual(len(err.splitlines()), 1, err)


if __name__ == "__main__":
    unittest.main()
