#!/usr/bin/python3
"""Tests of scripts/work_precision.py's analysis: the exact references, the observed orders,
the interpolation at a probe time, the headline's choice, failed runs kept in the tables, the
verification cases posed as scenes (G3, G4, S1). With a coupler given (argv[1]), also runs the
quick gas, solid, G3 and S1 sweeps end to end."""
import math
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
from work_precision_lib import families, report, runner, verification  # noqa: E402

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


class VerificationScenes(unittest.TestCase):
    GRID = {"origin": [-1.0, -1.0], "cell_size": 0.25, "cells": [8, 4]}

    def test_the_node_boxes_tile_the_grid_without_overlap(self):
        boxes = list(verification.node_boxes(self.GRID).values())
        self.assertEqual(len(boxes), 9 * 5)
        self.assertAlmostEqual(sum(sx * sy for _, (sx, sy) in boxes), 2.0 * 1.0, places=12)
        for k, (c, s) in enumerate(boxes):  # touching is not overlapping (gas_solver's test)
            for c2, s2 in boxes[k + 1:]:
                self.assertFalse(abs(c[0] - c2[0]) < 0.5 * (s[0] + s2[0]) - 1e-12 and
                                 abs(c[1] - c2[1]) < 0.5 * (s[1] + s2[1]) - 1e-12)

    def test_a_node_below_the_least_charge_density_gets_no_charge(self):
        charges = verification.charges_for(self.GRID, lambda x, y: 100.0 if x < 0 else 1.0)
        self.assertEqual(len(charges), 4 * 5)  # x = -1, -0.75, -0.5, -0.25
        self.assertTrue(all(c["density"] == 100.0 for c in charges))

    def test_the_g3_amplitude_is_exact_for_a_mix_of_modes(self):
        grid = {"origin": [0.0, 0.0], "cell_size": 1.0 / 16, "cells": [16, 16]}
        a = grid["cell_size"]
        rho = [[100.0 + 0.3 * verification.g3_mode(i * a, j * a) +
                0.7 * math.cos(2 * math.pi * i * a) * math.cos(3 * math.pi * j * a)
                for i in range(17)] for j in range(17)]
        self.assertAlmostEqual(verification.g3_amplitude(rho, grid), 0.3, places=12)

    def test_the_g3_decay_is_that_of_the_continuous_mode(self):
        scene = {"grid": {"cell_size": 0.5, "cells": [2, 2]},
                 "gas": {"permeability_max": 1e-4, "eos": {"gas_constant": 360.0, "temperature": 293.15}}}
        D = 1e-4 * 360.0 * 293.15 * verification.G3_RHO0
        self.assertAlmostEqual(verification.g3_exact_ratio(scene, 1e-5, 3e-5),
                               math.exp(-D * 2 * math.pi ** 2 * 2e-5), places=14)

    def test_barenblatt_holds_its_mass_and_vanishes_at_its_front(self):
        tau, n, L = verification.G4_TAU0, 400, 0.6
        h = 2 * L / n
        mass = sum(verification.barenblatt(math.hypot(-L + (i + 0.5) * h, -L + (j + 0.5) * h), tau)
                   for i in range(n) for j in range(n)) * h * h
        self.assertAlmostEqual(mass / verification.G4_MASS, 1.0, places=4)
        r_f = verification.g4_front(tau)
        self.assertAlmostEqual(verification.barenblatt(r_f * (1 - 1e-9), tau), 0.0, places=3)
        self.assertGreater(verification.barenblatt(0.99 * r_f, tau), 0.0)

    def test_the_bar_wave_carries_the_end_load(self):
        # rho c du/dt at X = 0 is the pressure: p(t) = peak t / rise, then the peak
        dt, rho_c = 1e-9, 1000.0 * 1000.0
        for t, p in ((1e-4, 0.5e3), (3e-4, 1e3)):
            v = (verification.bar_u(0.0, t + dt) - verification.bar_u(0.0, t - dt)) / (2 * dt)
            self.assertAlmostEqual(rho_c * v / p, 1.0, places=6)
        self.assertEqual(verification.bar_u(0.5, 4e-4), 0.0)  # the front is at 0.4 m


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

    def test_headline_never_takes_a_run_measured_against_its_own_lines_finest_point(self):
        ref = families.Point("r", "reference", "window", 1e-8, {}, "self")
        fast = families.Point("c", "element size", "element size (m)", 0.02, {}, "f")
        finest = families.Point("f", "element size", "element size (m)", 0.005, {}, "f")
        slow = families.Point("w", "serial-explicit", "window", 1e-6, {}, "r")
        s = families.Scene("s", "S", "gas", [ref, fast, finest, slow], "centre_p", 1e-2)
        recs = {"r": record(9.0, centre_p=1.0), "c": record(0.1, centre_p=1.3),
                "f": record(5.0, centre_p=1.3), "w": record(2.0, centre_p=1.001)}
        text = report.headline(s, recs, report.errors(s, recs))
        self.assertIn("**serial-explicit**", text)  # "c" is 30 % off the answer, 0 off "f"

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

    def test_a_richardson_reference_extrapolates_two_first_order_runs(self):
        pts = [families.Point("a", "explicit x", "safety_factor", 0.9, {}, "richardson:a,b"),
               families.Point("b", "explicit x", "safety_factor", 0.45, {}, "richardson:a,b")]
        s = families.Scene("f", "F", "flow", pts, "centre_p", 1e-2)
        recs = {"a": record(1.0, centre_p=1.2, hole_p=1.0), "b": record(2.0, centre_p=1.1, hole_p=1.0)}
        self.assertAlmostEqual(report.reference_value(s, pts[0], recs, "centre_p"), 1.0, places=12)
        self.assertAlmostEqual(report.errors(s, recs)["b"]["centre_p"], 0.1, places=12)
        self.assertEqual(report.orders(s, recs, report.errors(s, recs), "centre_p"), {})  # 1 by construction

    def test_the_comparison_gives_both_costs_and_their_ratio_or_says_none_reached(self):
        pts = [families.Point("e", "explicit 8²", "safety_factor", 0.9, {}, "exact"),
               families.Point("i", "implicit 8²", "step_tolerance", 1e-2, {}, "exact")]
        s = families.Scene("f", "F", "flow", pts, "centre_p", 1e-2, exact={"centre_p": 1.0},
                           compare=("explicit", "implicit"))
        recs = {"e": record(6.0, centre_p=1.001), "i": record(2.0, centre_p=1.002)}
        self.assertIn("implicit 3.00x faster than explicit", report.comparison(s, recs, report.errors(s, recs))[0])
        recs["i"] = dict(record(1.0, status="failed"), message="stopped")
        text = report.comparison(s, recs, report.errors(s, recs))[0]
        self.assertIn("Implicit: no run reached", text)
        self.assertIn("1 did not complete", text)

    def test_a_run_limited_by_another_is_stopped_at_its_multiple_of_that_wall_time(self):
        p = families.Point("i", "implicit", "step_tolerance", 1e-2, {}, "exact", 1.5, "e")
        limit, why = runner.point_timeout(p, {"e": record(4.0)}, 1800.0)
        self.assertEqual(limit, 6.0)
        self.assertIn("1.5 x the wall time of e", why)
        self.assertEqual(runner.point_timeout(p, {}, 1800.0), (1800.0, None))

    def test_the_same_scene_under_two_names_is_one_run(self):
        a = {"scene": {"name": "a", "end_time": 1.0}, "x": 1}
        b = {"scene": {"name": "b", "end_time": 1.0}, "x": 1}
        self.assertEqual(runner.scene_hash(a), runner.scene_hash(b))
        b["x"] = 2
        self.assertNotEqual(runner.scene_hash(a), runner.scene_hash(b))


class EndToEnd(unittest.TestCase):
    def test_quick_sweeps_write_the_page(self):
        if COUPLER is None:
            self.skipTest("no coupler given")
        with tempfile.TemporaryDirectory() as tmp:
            doc = os.path.join(tmp, "page.md")  # a scratch page, not docs/
            subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "work_precision.py"),
                            "--bin", os.path.dirname(COUPLER), "--quick", "--only", "gas,solid,g3,s1",
                            "--out", os.path.join(tmp, "runs"), "--doc", doc], check=True)
            with open(doc) as f:
                page = f.read()
            self.assertIn("## Headline", page)
            self.assertNotIn("did not complete**", page)
            self.assertTrue(os.path.exists(os.path.join(tmp, "work-precision", "gas-centre_p.png")))
            self.assertIn("| central differences, safety 0.9 | u_l2 |", page)  # an order was taken
            self.assertIn("| explicit | decay |", page)  # G3 read from the field file
            self.assertIn("| central differences, safety 0.9 | u_rms |", page)  # S1


if __name__ == "__main__":
    if len(sys.argv) > 1:
        COUPLER = sys.argv.pop(1)
    unittest.main()
