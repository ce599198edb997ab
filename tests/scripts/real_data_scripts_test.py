#!/usr/bin/python3
"""Tests of scripts/left_turn_table.py and scripts/compare_studies.py on small files of the forms
turnlab data import and turnlab study write. CTest runs this file from the source root (test
scripts_real_data).
"""

import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
LEFT_TURNS = os.path.join(ROOT, "scripts", "left_turn_table.py")
COMPARE = os.path.join(ROOT, "scripts", "compare_studies.py")

TURN_HEADER = ("file,track_id,entry_arm,exit_arm,control,entry,entry_speed_mps,min_speed_mps,"
               "exit_speed_mps,entry_to_exit_s,peak_lat_accel_mps2,waiting_s,interactions,"
               "turn_length_m,turn_deg,turn_radius_m,lanes_crossed,lane_width_m\n")


def run(*args):
    return subprocess.run([sys.executable] + list(args), capture_output=True, text=True)


class LeftTurnTableTest(unittest.TestCase):
    def write_import(self, d):
        with open(os.path.join(d, "left_turns.csv"), "w") as f:
            f.write(TURN_HEADER)
            # three E->S turns (times 2, 3, 10 s) and one of another movement
            f.write("0,1,E,S,priority,turn_start,3.0,2.0,7.0,2.0,2.5,0.0,1,15.0,70.0,12.28,2,4.0\n")
            f.write("0,2,E,S,priority,turn_start,4.0,3.0,8.0,3.0,2.7,0.0,0,16.0,70.0,13.10,2,4.2\n")
            f.write("0,3,E,S,priority,turn_start,1.0,0.0,6.0,10.0,3.0,8.0,1,14.0,70.0,11.46,2,4.4\n")
            f.write("0,4,S,W,priority,turn_start,9.0,9.0,9.0,1.0,1.0,0.0,0,10.0,80.0,7.16,0,\n")
        with open(os.path.join(d, "manoeuvres.csv"), "w") as f:
            f.write("file,track_id,agent_type,manoeuvre,source,turning_deg,entry_arm,exit_arm,"
                    "control\n")
            f.write("0,1,car,left,trajectory,90,E,S,priority\n")
            f.write("0,9,car,through,trajectory,0,W,E,priority\n")
            f.write("0,8,car,through,trajectory,0,N,S,priority\n")
        with open(os.path.join(d, "interactions.csv"), "w") as f:
            f.write("file,left_track,oncoming_track,control,t_oncoming_s\n")
            f.write("0,1,9,permissive,1.0\n")
        # the track file: 3600 s long, vehicle 9 at 10 m/s when it passes P at 1.0 s
        with open(os.path.join(d, "tracks.csv"), "w") as f:
            f.write("track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,length,width\n")
            f.write("9,1,900,car,0,0,6,8,0,4,2\n9,2,1000,car,1,0,6,8,0,4,2\n")
            f.write("8,1,3600900,car,0,0,1,0,0,4,2\n")

    def test_medians_of_the_selected_turns_and_the_oncoming_side(self):
        with tempfile.TemporaryDirectory() as d:
            self.write_import(d)
            r = run(LEFT_TURNS, d, "--entry", "E", "--exit", "S", "--label", "x", "--header",
                    "--tracks", os.path.join(d, "tracks.csv"))
            self.assertEqual(r.returncode, 0, r.stderr)
            row = r.stdout.strip().splitlines()[-1]
            cells = [c.strip() for c in row.strip("|").split("|")]
            self.assertEqual(cells[0], "x")
            self.assertEqual(cells[1], "3")
            self.assertEqual(cells[2], "3.00 [2.00, 10.00]")  # times of the E->S turns only
            self.assertEqual(cells[10], "2")                  # lanes crossed
            self.assertEqual(cells[11], "4.20 [4.00, 4.40]")
            self.assertEqual(cells[12], "1 [1, 1]")           # one W->E vehicle in one hour
            self.assertEqual(cells[13], "10.00 [10.00, 10.00] (1 pairs)")

    def test_no_matching_turn_is_an_error(self):
        with tempfile.TemporaryDirectory() as d:
            self.write_import(d)
            r = run(LEFT_TURNS, d, "--entry", "N")
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("no left turns", r.stderr)
            r = run(LEFT_TURNS, os.path.join(d, "missing"))
            self.assertIn("no such file", r.stderr)


class CompareStudiesTest(unittest.TestCase):
    HEADER = ("run_id,cell,planner,status,pet_s,no_conflict,travel_time_s,timed_out,pred_tp,"
              "pred_fp,pred_tn,pred_fn\n")

    def test_side_by_side_per_group_and_planner(self):
        with tempfile.TemporaryDirectory() as d:
            a, b = os.path.join(d, "a.csv"), os.path.join(d, "b.csv")
            with open(a, "w") as f:
                f.write(self.HEADER)
                f.write("low-000-icmp,low,icmp,completed,2.0,0,10.0,0,1,0,3,0\n")
                f.write("low-001-icmp,low,icmp,collision,,1,20.0,0,0,1,0,1\n")
            with open(b, "w") as f:
                f.write(self.HEADER)
                f.write("low-000-icmp,low,icmp,completed,3.0,0,12.0,0,1,0,1,0\n")
                f.write("low-001-icmp,low,icmp,timeout,1.0,0,60.0,1,0,0,0,0\n")
            r = run(COMPARE, a, b, "--labels", "A,B")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("| low | icmp | 15.00 / 36.00 | 2.00 / 2.00 | 1 / 0 | 0 / 1 | "
                          "6, 66.7 %, 50.0 % | 2, 100.0 %, 100.0 % |", r.stdout)
            with open(b, "w") as f:
                f.write(self.HEADER)
                f.write("high-000-icmp,high,icmp,completed,3.0,0,12.0,0,1,0,1,0\n")
            r = run(COMPARE, a, b)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("different flow groups", r.stderr)


if __name__ == "__main__":
    unittest.main()
