"""bench/compare_runs.py, on synthetic runs whose differences are known by construction:
- a run against a copy of itself with the particles stored in another order: the same bits
  (particles are matched by id, not by row);
- against the copy with one value of one field moved by one unit in the last place: different,
  and the reported relative difference is that ulp over the field's largest magnitude;
- against a run with one output step fewer: different;
- a directory without particles.h5part: bad input (FileNotFoundError, exit 2 from the command).
"""
import contextlib
import io
import os
import sys
import tempfile
import unittest

import numpy as np

ROOT = os.environ.get("SPHIMPACT_SOURCE_DIR",
                      os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "bench"))
sys.path.insert(0, os.path.join(ROOT, "post"))
import compare_runs  # noqa: E402
import synthetic_run  # noqa: E402


def fields(n, seed):
    rng = np.random.default_rng(seed)
    return {"x": rng.random(n), "y": rng.random(n), "p": 1e9 * rng.random(n),
            "id": np.arange(n)}


def write(directory, steps):
    os.makedirs(directory, exist_ok=True)
    synthetic_run.write_run(os.path.join(directory, "particles.h5part"), steps)


def quietly(f, *args):
    with contextlib.redirect_stdout(io.StringIO()) as out:
        result = f(*args)
    return result, out.getvalue()


class CompareRunsTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.steps = [(0.0, fields(50, 1)), (1e-6, fields(50, 2))]
        self.a = os.path.join(self.tmp.name, "a")
        write(self.a, self.steps)

    def tearDown(self):
        self.tmp.cleanup()

    def test_reordered_particles_are_the_same_bits(self):
        order = np.random.default_rng(3).permutation(50)
        shuffled = [(t, {k: v[order] for k, v in f.items()}) for t, f in self.steps]
        b = os.path.join(self.tmp.name, "b")
        write(b, shuffled)
        same, out = quietly(compare_runs.compare, self.a, b)
        self.assertTrue(same, out)

    def test_one_ulp_is_found_and_sized(self):
        changed = [(t, {k: v.copy() for k, v in f.items()}) for t, f in self.steps]
        p = changed[1][1]["p"]
        p[7] = np.nextafter(p[7], np.inf)
        b = os.path.join(self.tmp.name, "b")
        write(b, changed)
        same, out = quietly(compare_runs.compare, self.a, b)
        self.assertFalse(same)
        line = next(s for s in out.splitlines() if s.strip().startswith("p:"))
        reported = float(line.split("differs,")[1].split()[0])
        expected = (p[7] - self.steps[1][1]["p"][7]) / np.max(np.abs(p))
        self.assertAlmostEqual(reported / expected, 1.0, places=3)  # printed to 4 digits
        self.assertIn("x: same bits", out)

    def test_missing_step_differs(self):
        b = os.path.join(self.tmp.name, "b")
        write(b, self.steps[:1])
        same, _ = quietly(compare_runs.compare, self.a, b)
        self.assertFalse(same)

    def test_not_a_run_directory(self):
        with self.assertRaises(FileNotFoundError):
            compare_runs.compare(self.a, self.tmp.name)


if __name__ == "__main__":
    unittest.main()
