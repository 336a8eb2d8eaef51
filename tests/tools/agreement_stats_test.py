"""The statistics of tools/agreement.py (Debian's scipy underneath) against
values worked out by hand (closed forms of the t distribution for 1 and 2
degrees of freedom, small samples whose Welch, Mann-Whitney and
Kolmogorov-Smirnov statistics can be computed on paper or by enumerating
every split), and against a numerical integral of the t density. No DDS, no
binaries. Runs with /usr/bin/python3 (python3-scipy).

Usage: agreement_stats_test.py [TOOLS_DIR]
"""
import itertools
import math
import os
import sys
import unittest

TOOLS_DIR = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "..", "tools")
sys.path.insert(0, os.path.abspath(TOOLS_DIR))
import agreement as ag  # noqa: E402


def t_density(x, df):
    log_c = math.lgamma((df + 1) / 2) - math.lgamma(df / 2) - 0.5 * math.log(df * math.pi)
    return math.exp(log_c - (df + 1) / 2 * math.log1p(x * x / df))


def simpson(f, a, b, steps=20000):
    h = (b - a) / steps
    s = f(a) + f(b)
    for k in range(1, steps):
        s += (4 if k % 2 else 2) * f(a + k * h)
    return s * h / 3


class StudentTTest(unittest.TestCase):
    def test_cauchy_and_two_degrees(self):
        for t in (-7.0, -1.0, 0.3, 2.0, 12.706):
            # df = 1 is the Cauchy distribution; df = 2 has F(t) = 1/2 + t / (2 sqrt(2 + t^2)).
            self.assertAlmostEqual(ag.t_cdf(t, 1), 0.5 + math.atan(t) / math.pi, places=12)
            self.assertAlmostEqual(ag.t_cdf(t, 2), 0.5 + t / (2 * math.sqrt(2 + t * t)), places=12)

    def test_quantiles(self):
        self.assertAlmostEqual(ag.t_quantile(0.975, 1), math.tan(math.pi * 0.475), places=8)  # 12.7062
        p = 0.9
        self.assertAlmostEqual(ag.t_quantile(p, 2), (2 * p - 1) / math.sqrt(2 * p * (1 - p)), places=9)
        self.assertAlmostEqual(ag.t_quantile(0.975, 4), 2.776445, places=5)  # the printed tables' value
        self.assertAlmostEqual(ag.t_quantile(0.975, 29), 2.045230, places=5)
        self.assertAlmostEqual(ag.t_quantile(0.975, 1e7), 1.959964, places=5)  # the normal limit
        self.assertAlmostEqual(ag.t_quantile(0.025, 10), -ag.t_quantile(0.975, 10), places=12)

    def test_two_sided_p_against_the_integral_of_the_density(self):
        for t, df in ((1.7320508, 4.4117647), (0.4, 3.0), (2.5, 17.2)):
            # The mass beyond 400 is below 1e-7 for these df.
            tail = simpson(lambda x: t_density(x, df), abs(t), 400.0)
            self.assertAlmostEqual(ag.t_two_sided_p(t, df), 2 * tail, delta=2e-6)


class SampleTests(unittest.TestCase):
    def test_summary_interval(self):
        s = ag.summary([1, 2, 3, 4, 5])
        # mean 3, sd sqrt(2.5), half width 2.776445 * sqrt(2.5) / sqrt(5).
        self.assertAlmostEqual(s["mean"], 3.0)
        self.assertAlmostEqual(s["sd"], math.sqrt(2.5))
        self.assertAlmostEqual(s["ci_high"] - 3.0, 2.776445 * math.sqrt(0.5), places=5)
        self.assertIsNone(ag.summary([4.0])["ci_low"])

    def test_welch_by_hand(self):
        # Means 2.5 and 5, variances 5/3 and 20/3: se^2 = 5/12 + 20/12 = 25/12,
        # t = -2.5 / sqrt(25/12) = -sqrt(3), df = (25/12)^2 / ((5/12)^2/3 + (20/12)^2/3) = 75/17.
        w = ag.welch_t_test([1, 2, 3, 4], [2, 4, 6, 8])
        self.assertAlmostEqual(w["t"], -math.sqrt(3), places=12)
        self.assertAlmostEqual(w["df"], 75 / 17, places=12)
        self.assertAlmostEqual(w["p"], ag.t_two_sided_p(math.sqrt(3), 75 / 17), places=15)
        self.assertTrue(0.1 < w["p"] < 0.2)
        self.assertEqual(ag.welch_t_test([5, 5, 5], [5, 5])["p"], 1.0)
        self.assertEqual(ag.welch_t_test([5, 5, 5], [6, 6])["p"], 0.0)
        self.assertIsNone(ag.welch_t_test([1], [1, 2]))

    def test_mann_whitney_by_hand(self):
        # No ties: U = 0, mu = 4.5, var = 3 * 3 * 7 / 12 = 5.25, z = (4.5 - 0.5) / sqrt(5.25).
        m = ag.mann_whitney_u([1, 2, 3], [4, 5, 6])
        self.assertEqual(m["U"], 0.0)
        self.assertAlmostEqual(m["p"], math.erfc(4 / math.sqrt(5.25) / math.sqrt(2)), places=12)
        self.assertAlmostEqual(m["p"], 0.0808556, places=6)
        # Ties: ranks 1, 3, 3 | 3, 5.5, 5.5, U = 7 - 6 = 1; sum(t^3 - t) = 24 + 6 = 30;
        # var = 9/12 * (7 - 30/30) = 4.5, z = (3.5 - 0.5) / sqrt(4.5) = sqrt(2), p = erfc(1).
        m = ag.mann_whitney_u([1, 2, 2], [2, 3, 3])
        self.assertEqual(m["U"], 1.0)
        self.assertAlmostEqual(m["p"], math.erfc(1.0), places=12)
        # One shared value everywhere: nothing to tell apart.
        self.assertEqual(ag.mann_whitney_u([7, 7], [7, 7, 7])["p"], 1.0)

    def test_kolmogorov_smirnov_by_hand(self):
        # F1 - F2 reaches 1 - 1/3 at x = 3.
        xs, ys = [1, 2, 3], [2.5, 3.5, 4.5]
        k = ag.ks_two_sample(xs, ys)
        self.assertAlmostEqual(k["D"], 2 / 3, places=12)
        # The exact p: of the 20 ways to split the six values 3 + 3, those
        # whose D is at least 2/3 (by enumeration, here): 12 of 20.
        values = sorted(xs + ys)
        at_least = 0
        splits = list(itertools.combinations(range(6), 3))
        for left in splits:
            a = [values[i] for i in left]
            b = [values[i] for i in range(6) if i not in left]
            d = max(abs(sum(v <= x for v in a) / 3 - sum(v <= x for v in b) / 3) for x in values)
            at_least += d >= 2 / 3 - 1e-12
        self.assertEqual((at_least, len(splits)), (12, 20))
        self.assertAlmostEqual(k["p"], at_least / len(splits), places=12)
        self.assertEqual(ag.ks_two_sample([1, 2], [1, 2])["D"], 0.0)
        self.assertIsNone(ag.ks_two_sample([], [1.0]))

    def test_verdicts(self):
        same = [60 + (k * 37) % 41 for k in range(30)]
        self.assertEqual(ag.compare(same, list(reversed(same)), 0.05)["verdict"], "agree")
        shifted = [x + 100 for x in same]
        c = ag.compare(same, shifted, 0.05)
        self.assertEqual(c["verdict"], "disagree")
        self.assertFalse(c["ci_overlap"])
        p = ag.paired({1: 10.0, 2: 12.0, 3: 9.0}, {1: 10.0, 2: 11.0, 4: 3.0})
        self.assertEqual(p["seeds"], 2)
        self.assertEqual(p["identical"], 1)
        self.assertEqual(p["per_seed"], {"1": 0.0, "2": 1.0})


if __name__ == "__main__":
    unittest.main(verbosity=2)
