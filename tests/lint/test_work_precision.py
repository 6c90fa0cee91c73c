#!/usr/bin/python3
"""Tests of scripts/work_precision.py's analysis: the exact references, the observed orders,
the interpolation at a probe time, the headline's choice, failed runs kept in the tables.
With a coupler given (argv[1]), also runs the quick gas and solid sweeps end to end."""
import math
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from work_precision_lib import families, report, runner  # noqa: E402

COUPLER = None


def record(wall, status="completed", **q):
    return {"wall": wall, "cpu": wall, "status": status, "message": "", "q": q,
            "load_before": 0.0, "load_after": 0.0}


class Exact(unittest.TestCase):
    def test_constant_volume_pressure_without_ambient_gas_is_eq33_at_the_loading_density(self):
        scene = {"gas": {"eos": {"gas_constant": 360.0, "cv": 1440.0}, "ambient_pressure": 101325.0,
                         "ambient_temperature": 293.15, "porosity_floor": 0.0,
                         "explosive": {"density": 850.0, "heat": 3.7e6}}}
        T = 3.7e6 / 1440.0
        expected = 360.0 * 850.0 * T / (1.0 - 0.85 * math.exp(-0.4 * 0.85))  # eq. 33
        self.assertAlmostEqual(families.constant_volume_pressure(scene) / expected, 1.0, places=14)

    def test_the_ambient_gas_in_the_pores_of_the_charge_raises_it(self):
        scene = {"gas": {"eos": {"gas_constant": 360.0, "cv": 1440.0}, "ambient_pressure": 101325.0,
                         "ambient_temperature": 293.15, "porosity_floor": 1e-3,
                         "explosive": {"density": 850.0, "heat": 3.7e6}}}
        with_air = families.constant_volume_pressure(scene)
        scene["gas"]["porosity_floor"] = 0.0
        self.assertGreater(with_air, families.constant_volume_pressure(scene))

    def test_lame_displacement_at_the_hole(self):
        # (1 + nu) p a² / (E (b² - a²)) ((1 - 2 nu) a + b² / a) with a = 1, b = 2
        self.assertAlmostEqual(families.lame_u(1.0), 1.25e3 / 3e9 * 4.5, delta=1e-20)


class Analysis(unittest.TestCase):
    def scene(self):
        pts = [families.Point(f"p{k}", "line", "window", w, {}, "exact") for k, w in
               enumerate([4e-5, 2e-5, 1e-5])]
        return families.Scene("s", "S", "gas", pts, "centre_p", 1e-2, exact={"centre_p": 1.0,
                                                                              "hole_p": 1.0,
                                                                              "peak": 1.0})

    def test_a_second_order_line_has_observed_order_two(self):
        s = self.scene()
        recs = {p.id: record(1.0, centre_p=1.0 + (p.value / 1e-5) ** 2 * 1e-3) for p in s.points}
        errs = report.errors(s, recs)
        for order in report.orders(s, recs, errs, "centre_p")["line"]:
            self.assertAlmostEqual(order, 2.0, places=9)

    def test_headline_takes_the_fastest_run_within_the_target_and_never_a_failed_one(self):
        s = self.scene()
        recs = {"p0": record(1.0, centre_p=1.5), "p1": record(2.0, centre_p=1.001),
                "p2": record(0.5, status="failed", centre_p=1.0)}
        text = report.headline(s, recs, report.errors(s, recs))
        self.assertIn("window = 2e-05", text)

    def test_a_failed_run_stays_in_the_table_with_its_message(self):
        s = self.scene()
        recs = {p.id: record(1.0, centre_p=1.0) for p in s.points}
        recs["p1"] = dict(record(1.0, status="failed"), message="step 8 failed")
        rows = report.table(s, recs, report.errors(s, recs))
        self.assertEqual(len(rows), 2 + 3)
        self.assertTrue(any("step 8 failed" in r for r in rows))

    def test_probe_values_are_interpolated_between_window_ends(self):
        h = {"time": [1e-4, 3e-4], "x": [1.0, 3.0]}
        self.assertAlmostEqual(runner.at_time(h, "x", 2e-4), 2.0, places=12)
        self.assertEqual(runner.at_time(h, "x", 3e-4), 3.0)
        with self.assertRaises(ValueError):
            runner.at_time(h, "x", 4e-4)

    def test_the_same_scene_under_two_names_is_one_run(self):
        a = {"scene": {"name": "a", "end_time": 1.0}, "x": 1}
        b = {"scene": {"name": "b", "end_time": 1.0}, "x": 1}
        self.assertEqual(runner.scene_hash(a), runner.scene_hash(b))
        b["x"] = 2
        self.assertNotEqual(runner.scene_hash(a), runner.scene_hash(b))


class EndToEnd(unittest.TestCase):
    def test_quick_gas_and_solid_sweeps_write_the_page(self):
        if COUPLER is None:
            self.skipTest("no coupler given")
        with tempfile.TemporaryDirectory() as tmp:
            doc = os.path.join(tmp, "page.md")  # a scratch page, not docs/
            subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "work_precision.py"),
                            "--bin", os.path.dirname(COUPLER), "--quick", "--only", "gas,solid",
                            "--out", os.path.join(tmp, "runs"), "--doc", doc], check=True)
            with open(doc) as f:
                page = f.read()
            self.assertIn("## Headline", page)
            self.assertNotIn("did not complete**", page)
            self.assertTrue(os.path.exists(os.path.join(tmp, "work-precision", "gas-centre_p.png")))
            self.assertIn("| central differences, safety 0.9 | u_l2 |", page)  # an order was taken


if __name__ == "__main__":
    if len(sys.argv) > 1:
        COUPLER = sys.argv.pop(1)
    unittest.main()
