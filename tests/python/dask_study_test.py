"""Studies on Dask (python/turnlab/study.py, docs/cluster.md): a real scheduler and two workers
on 127.0.0.1, one killed mid-study; the results match the local study's byte for byte, a study
resumes, and Slurm array tasks take their shard from the environment.

Usage: dask_study_test.py TURNLAB_BINARY   (PYTHONPATH=<build>/python, /usr/bin/python3)
"""
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import unittest

import turnlab
import turnlab.study

CLI = os.path.abspath(sys.argv.pop(1))
DOC = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs", "cluster.md")

# two cells x 5 scenarios x 2 planners: 20 runs of a few simulated seconds
STUDY = """name: dask_small
scenario: low_flow
planners: [gap, icmp]
seed: 5
scenarios: 5
set: {duration_s: 20}
cells:
  - name: low
    draw: {traffic.flow_rate_vph: [300, 600]}
  - name: medium
    set: {traffic.flow_rate_vph: 1000}
case: {cell: low, scenario: 1, planner: icmp}
"""


def read(path):
    with open(path, "rb") as f:
        return f.read()


def doc_block(name):
    with open(DOC) as f:
        m = re.search(r"<!-- test: %s -->\n```(?:sh|python)\n(.*?)\n```" % re.escape(name), f.read(), re.S)
    assert m, f"no block {name} in docs/cluster.md"
    return m.group(1)


class DaskStudy(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls._tmp = tempfile.TemporaryDirectory(prefix="turnlab_dask_")
        cls.dir = cls._tmp.name
        cls.study = os.path.join(cls.dir, "small.yaml")
        with open(cls.study, "w") as f:
            f.write(STUDY)
        local = subprocess.run([CLI, "study", cls.study, "--out", os.path.join(cls.dir, "local"),
                                "--jobs", "2"], capture_output=True, text=True)
        assert local.returncode == 0, local.stdout + local.stderr
        env = dict(os.environ, PYTHONPATH=os.environ["PYTHONPATH"])
        sched_file = os.path.join(cls.dir, "scheduler.json")
        cls.log = log = open(os.path.join(cls.dir, "dask.log"), "w")
        cls.procs = [subprocess.Popen(["/usr/bin/python3", "-m", "distributed.cli.dask_scheduler",
                                       "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                       "--scheduler-file", sched_file], stdout=log, stderr=log,
                                      env=env)]
        for _ in range(2):  # no nanny: a killed worker stays dead
            cls.procs.append(subprocess.Popen(
                ["/usr/bin/python3", "-m", "distributed.cli.dask_worker", "--scheduler-file",
                 sched_file, "--nthreads", "1", "--no-nanny", "--no-dashboard"],
                stdout=log, stderr=log, env=env))
        from distributed import Client

        deadline = time.time() + 60
        while not os.path.exists(sched_file) and time.time() < deadline:
            time.sleep(0.2)
        cls.client = Client(scheduler_file=sched_file, timeout=30)
        cls.client.wait_for_workers(2, timeout=60)
        cls.address = cls.client.scheduler.address

    @classmethod
    def tearDownClass(cls):
        cls.client.close()
        for p in reversed(cls.procs):
            if p.poll() is None:
                p.terminate()
                p.wait(timeout=20)
        cls.log.close()
        cls._tmp.cleanup()

    def assertSameStudy(self, folder):
        local = os.path.join(self.dir, "local")
        for name in ("results.csv", "table.md", "samples.csv"):
            self.assertEqual(read(os.path.join(local, name)), read(os.path.join(folder, name)), name)
        self.assertEqual(read(os.path.join(local, "case", "tracks.csv")),
                         read(os.path.join(folder, "case", "tracks.csv")))

    def test_1_worker_killed_mid_study_loses_nothing_and_results_match_the_local_study(self):
        out = os.path.join(self.dir, "dask")
        study = subprocess.Popen([CLI, "study", self.study, "--dask", self.address, "--out", out],
                                 stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        runs = os.path.join(out, "runs")
        deadline = time.time() + 120
        while time.time() < deadline and (not os.path.isdir(runs) or len(os.listdir(runs)) < 3):
            time.sleep(0.05)
        self.assertLess(len(os.listdir(runs)), 20, "the study ended before a worker was killed")
        victim = self.procs[1]
        victim.send_signal(signal.SIGKILL)
        victim.wait()
        output, _ = study.communicate(timeout=300)
        self.assertEqual(study.returncode, 0, output)
        self.assertEqual(len(self.client.scheduler_info()["workers"]), 1)
        self.assertEqual(len([f for f in os.listdir(runs) if f.endswith(".json")]), 20)
        self.assertSameStudy(out)
        # the figures but fig. 16, which plots the planners' wall times
        for name in ("fig12_case_cooperation.png", "fig13_pet.png", "fig14_travel_time.png",
                     "fig15_jerk.png"):
            self.assertEqual(read(os.path.join(self.dir, "local", "figures", name)),
                             read(os.path.join(out, "figures", name)), name)

    def test_2_python_api_resumes_a_study(self):
        out = os.path.join(self.dir, "dask")
        for name in sorted(os.listdir(os.path.join(out, "runs")))[:3]:
            os.remove(os.path.join(out, "runs", name))
        os.remove(os.path.join(out, "results.csv"))
        turnlab.study.run(self.study, client=self.client, out=out, figures=False)
        self.assertSameStudy(out)
        with self.assertRaisesRegex(turnlab.InputError, "different study"):
            with open(os.path.join(self.dir, "other.yaml"), "w") as f:
                f.write(STUDY.replace("seed: 5", "seed: 6"))
            turnlab.study.run(os.path.join(self.dir, "other.yaml"), client=self.client, out=out)

    def test_3_docs_examples_run_as_written(self):
        cwd = os.getcwd()
        os.chdir(self.dir)
        try:
            ns = {"SCHEDULER": self.address, "STUDY": self.study}
            exec(doc_block("python"), ns)
            self.assertEqual(read("out/studies/dask_small/results.csv"),
                             read(os.path.join(self.dir, "local", "results.csv")))
            # the Slurm job script, as two array tasks would run it, then the merge
            script = doc_block("slurm")
            for task in ("0", "1"):
                env = dict(os.environ, SLURM_ARRAY_TASK_ID=task, SLURM_ARRAY_TASK_COUNT="2",
                           SLURM_ARRAY_TASK_MIN="0", STUDY=self.study,
                           PATH=os.path.dirname(CLI) + os.pathsep + os.environ["PATH"])
                p = subprocess.run(["bash", "-euc", script], env=env, capture_output=True, text=True)
                self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
                self.assertIn(f"shard {int(task) + 1}/2 from SLURM_ARRAY_TASK_ID", p.stdout)
            env = dict(os.environ, STUDY=self.study,
                       PATH=os.path.dirname(CLI) + os.pathsep + os.environ["PATH"])
            p = subprocess.run(["bash", "-euc", doc_block("merge")], env=env, capture_output=True,
                               text=True)
            self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
            self.assertEqual(read("out/studies/merged/results.csv"),
                             read(os.path.join(self.dir, "local", "results.csv")))
        finally:
            os.chdir(cwd)

    def test_4_bad_address_and_slurm_values_exit_two(self):
        p = subprocess.run([CLI, "study", self.study, "--dask", "tcp://127.0.0.1:1", "--out",
                            os.path.join(self.dir, "none")], capture_output=True, text=True,
                           timeout=120, env=dict(os.environ, TURNLAB_DASK_TIMEOUT="2"))
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("--dask tcp://127.0.0.1:1", p.stderr)
        env = dict(os.environ, SLURM_ARRAY_TASK_ID="x", SLURM_ARRAY_TASK_COUNT="2")
        p = subprocess.run([CLI, "study", self.study, "--out", os.path.join(self.dir, "none")],
                           capture_output=True, text=True, env=env)
        self.assertEqual(p.returncode, 2)
        self.assertIn("SLURM_ARRAY_TASK_ID=x: expected a whole number", p.stderr)

    def test_5_without_a_client_the_study_runs_in_this_process(self):
        out, cli_out = os.path.join(self.dir, "inproc"), os.path.join(self.dir, "cli_shard")
        turnlab.study.run(self.study, out=out, shard="2/4", figures=False)
        p = subprocess.run([CLI, "study", self.study, "--out", cli_out, "--shard", "2/4",
                            "--no-figures"], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(len(os.listdir(os.path.join(out, "runs"))), 5)
        self.assertEqual(read(os.path.join(out, "results.csv")),
                         read(os.path.join(cli_out, "results.csv")))


if __name__ == "__main__":
    unittest.main(verbosity=2)
