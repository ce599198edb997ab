#!/usr/bin/python3
"""Python-side overhead of a default run (docs/python.md, docs/performance.md): the median wall
time of `turnlab run embedded:default --out DIR` against `turnlab.run("embedded:default",
out=DIR)` in this process, and against a fresh `python3 -c` process doing the same (import
included), over N repetitions each.

Usage: PYTHONPATH=build/python /usr/bin/python3 scripts/python_overhead.py build/app/turnlab [N]
"""
import os
import statistics
import subprocess
import sys
import tempfile
import time

import turnlab


def median_wall(fn, n):
    times = []
    for _ in range(n):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main():
    cli = sys.argv[1]
    n = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run")
        script = f"import turnlab; turnlab.run('embedded:default', out={out!r})"
        t_cli = median_wall(lambda: subprocess.run([cli, "run", "embedded:default", "--out", out],
                                                   check=True, capture_output=True), n)
        t_in = median_wall(lambda: turnlab.run("embedded:default", out=out), n)
        t_proc = median_wall(lambda: subprocess.run([sys.executable, "-c", script], check=True,
                                                    env=os.environ), n)
    print(f"default run, median of {n}: CLI process {t_cli:.3f} s, turnlab.run in-process "
          f"{t_in:.3f} s ({100 * (t_in / t_cli - 1):+.1f} %), python3 process {t_proc:.3f} s "
          f"({100 * (t_proc / t_cli - 1):+.1f} %)")


if __name__ == "__main__":
    main()
