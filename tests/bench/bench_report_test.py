#!/usr/bin/env python3
"""scripts/bench_report.py's verdicts on the Benchmarks targets, on synthetic
bench directories whose answers are known: step times chosen so that the
median and p99 fall on either side of 1 ms and 4 ms, an embolization whose
last coil runs at 100 or 40 steps/s, one stuck short of its length. The
report is what users read: its "met" must follow the numbers.

    bench_report_test.py REPO_ROOT
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

HEADER = ("step,sim_time_s,deployed_length_m,contacts,wall_contacts,self_contacts,iterations,residual,"
          "projection_passes,sticking,sliding,step_time_ms,max_wall_penetration_m,max_self_penetration_m,"
          "worst_wall_element,free_motion_ms,detection_ms,compliance_ms,solve_ms,correction_ms,passes_ms,active_coil,"
          "obstacle_contacts,overlap_after_passes_m,status,substeps,w_columns")
ROOT = os.path.abspath(sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", ".."))


def write_timeline(path, step_ms, coils=None, deployed_m=None, status=None):
    """One row per step: step_ms[i] ms, on coil coils[i] (0), deployed deployed_m[i] (0.05 m)."""
    with open(path, "w") as f:
        f.write(HEADER + "\n")
        for i, ms in enumerate(step_ms):
            coil = coils[i] if coils else 0
            dep = deployed_m[i] if deployed_m else 0.05
            st = status[i] if status else "ok"
            f.write(f"{i + 1},{(i + 1) * 1e-3:.6f},{dep},10,6,4,5,1e-4,1,5,5,{ms},1e-7,1e-7,3,"
                    f"0.1,0.1,0.1,0.1,0.01,{max(ms - 0.41, 0.0):.4f},{coil},0,1e-7,{st},0,0\n")


def write_result(path, coil_length_m, deployed_m):
    with open(path, "w") as f:
        json.dump({"coil_length_m": coil_length_m, "deployed_length_m": deployed_m,
                   "max_wall_penetration_m": 1e-6, "max_self_penetration_m": 1e-6}, f)


def report(bench_dir):
    out = os.path.join(os.path.dirname(bench_dir), "BENCHMARKS.md")
    subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "bench_report.py"),
                    os.path.dirname(bench_dir), out], check=True, cwd=ROOT, capture_output=True)
    with open(out) as f:
        return f.read()


def embolization(bench, name, last_ms, last_deployed_m):
    """Five coils of 1000 steps each at 1 ms, the last coil's steps at last_ms."""
    coils = [c for c in range(5) for _ in range(1000)]
    ms = [1.0 if c < 4 else last_ms for c in coils]
    deployed = [0.06 * (i % 1000 + 1) / 1000 for i in range(len(coils))]
    deployed[-1] = last_deployed_m
    write_timeline(os.path.join(bench, name + ".timeline.csv"), ms, coils, deployed)
    write_result(os.path.join(bench, name + ".result.json"), 0.06, last_deployed_m)


class Verdicts(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.bench = os.path.join(self.tmp.name, "bench")
        os.makedirs(self.bench)

    def tearDown(self):
        self.tmp.cleanup()

    def assertIn(self, member, container, msg=None):  # the report is long: name the sentence only
        self.assertTrue(member in container, msg or f"not in the report: {member!r}")

    def assertNotIn(self, member, container, msg=None):
        self.assertTrue(member not in container, msg or f"in the report: {member!r}")

    def test_median_met_and_p99_not_met(self):
        # 97 % of the steps at 0.5 ms, 3 % at 6 ms: median 0.5, p99 6.
        ms = [6.0 if i % 100 < 3 else 0.5 for i in range(10000)]
        write_timeline(os.path.join(self.bench, "sphere-3d-h1ms.timeline.csv"), ms)
        text = report(self.bench)
        self.assertIn("median <= 1 ms **met** (0.50 ms), p99 <= 4 ms **not met** (6.00 ms)", text)

    def test_both_met_and_a_tilted_run_that_misses(self):
        write_timeline(os.path.join(self.bench, "sphere-3d-h1ms.timeline.csv"), [0.8] * 9850 + [3.0] * 150)
        write_timeline(os.path.join(self.bench, "sphere-3d-tilt-x+3.timeline.csv"), [0.9] * 9800 + [9.0] * 200)
        text = report(self.bench)
        self.assertIn("median <= 1 ms **met** (0.80 ms), p99 <= 4 ms **met** (3.00 ms)", text)
        self.assertIn("2 runs: p99 per run 3.00 to 9.00 ms", text)
        self.assertIn("p99 <= 4 ms in every run: **not met**", text)

    def test_the_embolization_rate_and_a_stuck_trajectory(self):
        write_timeline(os.path.join(self.bench, "sphere-3d-h1ms.timeline.csv"), [0.8] * 1000)
        embolization(self.bench, "embolization-7mm", 10.0, 0.06)                # 100 steps/s, whole
        embolization(self.bench, "embolization-7mm-tilt-x+2", 10.0, 0.06)       # whole, 100 steps/s
        embolization(self.bench, "embolization-7mm-tilt-y-2", 2.0, 0.007)       # fast, but stuck at 7 mm
        text = report(self.bench)
        self.assertIn("1000 beams with contacts at >= 60 steps/s: **met** (100 steps/s", text)
        self.assertIn("all five coils deployed in full in 1 of 2, the last coil at >= 60 steps/s in 1 of them; "
                      "not deployed in full: y-2", text)

    def test_a_slow_embolization_is_not_met(self):
        write_timeline(os.path.join(self.bench, "sphere-3d-h1ms.timeline.csv"), [0.8] * 1000)
        embolization(self.bench, "embolization-7mm", 25.0, 0.06)  # 40 steps/s
        text = report(self.bench)
        self.assertIn("1000 beams with contacts at >= 60 steps/s: **not met** (40 steps/s", text)

    def test_nothing_measured_says_so(self):
        text = report(self.bench)
        self.assertIn("Not measured (no *.timeline.csv).", text)
        self.assertNotIn("**met**", text)


if __name__ == "__main__":
    unittest.main()
