"""Studies on a Dask cluster (docs/cluster.md): ``turnlab.study.run(STUDY, client=...)`` and
``turnlab study STUDY.yaml --dask ADDRESS`` (which runs ``python3 -m turnlab.study``).

Each run of the study is one Dask task; a worker expands the study once, simulates the run and
returns the record a local study writes (``runs/ID.json``, byte for byte), and this process
writes it. A worker lost mid-run has its tasks rescheduled by Dask; a study interrupted is
resumed by running it again (runs with a record are skipped, as locally). The tables, figures
and report are then built by ``turnlab study merge`` on the folder, so ``results.csv``,
``table.md`` and the figures are the local study's.
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sys
from typing import Any

from . import InputError, _binary, _turnlab

_plans: dict[tuple, Any] = {}  # per worker process: the expanded studies it has run


def _run_on_worker(text: str, source: str, base_dir: str, track: bool, index: int,
                   with_files: bool) -> tuple[str, dict | None]:
    key = (text, source, base_dir, track)
    if key not in _plans:
        _plans.clear()
        _plans[key] = _turnlab.StudyPlan(text, source, base_dir, track)
    return _plans[key].run(index, with_files)


def _write_atomic(path: str, text: str) -> None:
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w", encoding="utf-8", newline="") as f:
        f.write(text)
    os.replace(tmp, path)


def _shard(text: str | None) -> tuple[int, int] | None:
    if not text:
        return None
    try:
        i, n = (int(x) for x in text.split("/"))
    except ValueError:
        i = n = 0
    if not 1 <= i <= n:
        raise InputError(f"--shard {text}: expected I/N with 1 <= I <= N, e.g. 2/8")
    return i, n


def run(study: str | os.PathLike, client: Any = None, out: str | os.PathLike | None = None,
        shard: str | None = None, keep_logs: bool = False, figures: bool = True,
        track: bool = False, progress: bool = True) -> str:
    """Runs the study file ``study`` on the Dask ``client`` (a ``distributed.Client``; None: in
    this process, one run after another) into ``out`` (default ``out/studies/NAME``, or
    ``out/track/NAME`` for ``track``), then builds its tables; returns the folder. Raises
    :class:`turnlab.InputError` for a bad study file or a folder holding another study."""
    source = os.fspath(study)
    base_dir = os.path.dirname(source)
    if not os.path.isfile(source):
        raise InputError(f"{source}: cannot open the study file: no such file")
    with open(source, encoding="utf-8", newline="") as f:
        text = f.read()
    plan = _turnlab.StudyPlan(text, source, base_dir, track)
    folder = os.fspath(out) if out is not None else os.path.join(
        "out", "track" if track else "studies", plan.name)
    os.makedirs(os.path.join(folder, "runs"), exist_ok=True)
    copy = os.path.join(folder, "study.yaml")
    if os.path.exists(copy):
        with open(copy, encoding="utf-8", newline="") as f:
            if f.read() != plan.text:
                raise InputError(f"{folder} holds the runs of a different study (its study.yaml "
                                 f"differs from {source}); use another --out or remove the folder")
    else:
        _write_atomic(copy, plan.text)

    ids = plan.ids
    chosen = range(len(ids))
    if (sh := _shard(shard)) is not None:
        chosen = range(sh[0] - 1, len(ids), sh[1])
    record = lambda i: os.path.join(folder, "runs", ids[i] + ".json")  # noqa: E731
    pending = [i for i in chosen if not os.path.exists(record(i))]
    where = "in this process" if client is None else f"on {client.scheduler.address}"
    print(f"study {plan.name}: {len(ids)} runs, {len(pending)} to run {where}", flush=True)

    def keep(i: int, result: tuple[str, dict | None]) -> None:
        record_json, files = result
        for sub, wanted in (("case", plan.is_case(i)), (os.path.join("runs", ids[i]), keep_logs)):
            if wanted and files is not None:
                os.makedirs(os.path.join(folder, sub), exist_ok=True)
                for name, content in files.items():
                    _write_atomic(os.path.join(folder, sub, name), content)
        _write_atomic(record(i), record_json)  # last: a record means the run is complete

    done = 0
    if client is None:
        for i in pending:
            keep(i, plan.run(i, keep_logs or plan.is_case(i)))
            done += 1
    else:
        from distributed import as_completed

        futures = {}
        for i in pending:
            f = client.submit(_run_on_worker, text, source, os.path.abspath(base_dir or "."),
                              track, i, keep_logs or plan.is_case(i),
                              key=f"turnlab-{plan.name}-{ids[i]}", pure=False, retries=2)
            futures[f] = i
        for f in as_completed(futures):
            keep(futures[f], f.result())
            done += 1
            if progress and (done % max(1, len(pending) // 10) == 0 or done == len(pending)):
                print(f"study: {done}/{len(pending)} runs", flush=True)

    # the tables, figures and report of the records, as a local study builds them
    cmd = [_binary(), "track" if track else "study", "merge", os.path.abspath(folder)]
    if not figures:
        cmd.append("--no-figures")
    p = subprocess.run(cmd, cwd=base_dir or None, capture_output=True, text=True)
    sys.stdout.write(p.stdout)
    if p.returncode != 0:
        raise (InputError if p.returncode == 2 else RuntimeError)(p.stderr.strip())
    return folder


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="turnlab study --dask",
                                     description="Run a turnlab study on a Dask cluster")
    parser.add_argument("study")
    parser.add_argument("--dask", required=True, help="scheduler address, e.g. tcp://host:8786")
    parser.add_argument("--out")
    parser.add_argument("--shard")
    parser.add_argument("--keep-logs", action="store_true")
    parser.add_argument("--no-figures", action="store_true")
    parser.add_argument("--track", action="store_true")
    a = parser.parse_args(argv)
    text = os.environ.get("TURNLAB_DASK_TIMEOUT", "30")  # [s] to reach the scheduler
    try:
        timeout = float(text)
    except ValueError:
        timeout = -1.0
    if not timeout > 0:
        print(f"error: TURNLAB_DASK_TIMEOUT={text}: expected seconds > 0", file=sys.stderr)
        return 2
    try:
        from distributed import Client

        with Client(a.dask, timeout=timeout) as client:
            run(a.study, client=client, out=a.out, shard=a.shard, keep_logs=a.keep_logs,
                figures=not a.no_figures, track=a.track)
    except InputError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except OSError as e:  # no scheduler at that address
        print(f"error: --dask {a.dask}: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
