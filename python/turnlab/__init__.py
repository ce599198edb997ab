"""turnlab from Python: scenarios, runs, scores, videos, a step API and planners in Python.

The simulation is turnlab's own (the C++ core in ``turnlab._turnlab``): the same loop, Bullet
car, checks, metrics and files as the ``turnlab`` command line. See docs/python.md.
"""
from __future__ import annotations

import functools
import io
import json
import os
import shutil
import subprocess
import warnings
from typing import TYPE_CHECKING, Any, Mapping

from . import _turnlab
from ._turnlab import (  # noqa: F401  (the public types)
    Context,
    InputError,
    OncomingLane,
    OncomingVehicle,
    Plan,
    Planner,
    Snapshot,
    VehicleState,
)

if TYPE_CHECKING:
    import numpy as np

__all__ = [
    "Context", "Env", "InputError", "OncomingLane", "OncomingVehicle", "Plan", "Planner", "Run",
    "Scenario", "Snapshot", "VehicleState", "embedded_scenarios", "load_planner_lib",
    "planner_names", "render", "run", "score",
]


class Scenario:
    """A validated scenario: an embedded one (``"embedded:NAME"``) or a scenario file.

    ``set`` changes fields by their dotted paths (``"traffic.flow_rate_vph"``) with the checks
    of a scenario file; a bad path or value raises :class:`InputError` with the message the
    command line prints for the same field.
    """

    def __init__(self, source: str = "embedded:default") -> None:
        self._s = _turnlab.load_scenario(str(source))

    @classmethod
    def from_yaml(cls, text: str, source: str = "<yaml>") -> "Scenario":
        """A scenario from YAML text; ``source`` stands for the file in messages."""
        s = cls.__new__(cls)
        s._s = _turnlab.scenario_from_yaml(text, source)
        return s

    def set(self, path: str | Mapping[str, Any], value: Any = None) -> "Scenario":
        """Sets one field (``set("seed", 3)``) or several (``set({"seed": 3, ...})``); returns
        this scenario. Values are numbers, strings, booleans or lists, as in YAML."""
        items = dict(path) if isinstance(path, Mapping) else {path: value}
        nested: dict[str, Any] = {}
        for dotted, v in items.items():
            node = nested
            keys = str(dotted).split(".")
            for k in keys[:-1]:
                node = node.setdefault(k, {})
                if not isinstance(node, dict):
                    raise InputError(f"set({dotted}): {k} is set to a value and a section at once")
            node[keys[-1]] = v
        source = "set(" + ", ".join(str(k) for k in items) + ")"
        self._s = _turnlab.overlay(self._s, json.dumps(nested), source)  # JSON is YAML
        return self

    def get(self, path: str) -> Any:
        """The value of the field (or the section, as a dict) at the dotted ``path``, as the
        scenario's YAML holds it; raises :class:`InputError` for a path that names no field."""
        return self._s.get(path)

    def copy(self) -> "Scenario":
        """An independent copy."""
        s = Scenario.__new__(Scenario)
        s._s = _turnlab.overlay(self._s, "{}", "copy")
        return s

    @property
    def name(self) -> str:
        return self._s.name

    @property
    def seed(self) -> int:
        return self._s.seed

    @property
    def duration_s(self) -> float:
        return self._s.duration_s

    @property
    def planner(self) -> str:
        """The shipped planner the scenario names (``planner.name``)."""
        return self._s.planner

    def yaml(self) -> str:
        """Every field as scenario-file YAML (what a run folder's scenario.yaml holds)."""
        return self._s.yaml()

    def __repr__(self) -> str:
        return f"Scenario({self.name!r}, seed={self.seed}, planner={self.planner!r})"


def _table(csv_text: str) -> np.ndarray:
    """A CSV file's text as a numpy structured array, one field per column."""
    import numpy as np  # on first use: `import turnlab` stays quick without it

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a header without rows is an empty table
        return np.genfromtxt(io.StringIO(csv_text), delimiter=",", names=True, dtype=None,
                             encoding="utf-8", ndmin=1)


class Run:
    """The outcome of one run: ``summary`` (summary.json as a dict), ``ego``, ``tracks`` and
    ``drivers`` (the CSV files as numpy structured arrays), ``plans`` (plans.jsonl, one dict per
    planning cycle) and ``plan_table`` (its scalar fields as a numpy structured array);
    ``write(dir)`` writes the run folder the command line writes."""

    def __init__(self, core: Any) -> None:
        self._core = core
        self.texts: dict[str, str] = core.texts  # file name -> content, as written
        self.summary: dict = json.loads(self.texts["summary.json"])

    # the logs are parsed on first use: a run whose logs are not read costs no parsing
    @functools.cached_property
    def ego(self) -> np.ndarray:
        return _table(self.texts["ego.csv"])

    @functools.cached_property
    def tracks(self) -> np.ndarray:
        return _table(self.texts["tracks.csv"])

    @functools.cached_property
    def drivers(self) -> np.ndarray:
        return _table(self.texts["drivers.csv"])

    @functools.cached_property
    def plans(self) -> list[dict]:
        return [json.loads(line) for line in self.texts["plans.jsonl"].splitlines() if line]

    @functools.cached_property
    def plan_table(self) -> np.ndarray:
        """The planning cycles as a numpy structured array: one row per cycle, one field per
        number, flag or string of its plans.jsonl record (t, decision, solve_time_ms, ...)."""
        import numpy as np

        rows = self.plans
        keys = [k for k, v in (rows[0].items() if rows else ())
                if isinstance(v, (int, float, str, bool)) or v is None]
        columns = []
        for k in keys:
            values = [r.get(k) for r in rows]
            if all(isinstance(v, str) for v in values):
                columns.append(np.array(values, dtype=str))
            else:
                columns.append(np.array([np.nan if v is None else v for v in values]))
        return np.rec.fromarrays(columns, names=keys) if keys else np.zeros(0)

    @property
    def status(self) -> str:
        return self.summary["status"]

    @property
    def metrics(self) -> dict:
        return self.summary["metrics"]

    def write(self, out: str | os.PathLike) -> str:
        """Writes the run folder (scene.json, scenario.yaml, the logs, summary.json); returns it."""
        self._core.write(os.fspath(out))
        return os.fspath(out)


def _scenario(scenario: Scenario | str) -> Scenario:
    return scenario if isinstance(scenario, Scenario) else Scenario(scenario)


def run(scenario: Scenario | str = "embedded:default", planner: str | Planner | None = None,
        out: str | os.PathLike | None = None) -> Run:
    """Runs ``scenario`` with its own planner, a shipped one by name (``"icmp"``, ``"pf"``,
    ``"gap"``) or a :class:`Planner` instance, and writes the run folder to ``out`` when given."""
    s = _scenario(scenario)
    if isinstance(planner, Planner):
        core = _turnlab.run_python(s._s, planner)
    else:
        if planner is not None:
            s = s.copy().set("planner.name", planner)
        core = _turnlab.run(s._s)
    result = Run(core)
    if out is not None:
        result.write(out)
    return result


def score(run_dir: str | os.PathLike) -> dict:
    """The metrics of a run folder, as ``turnlab score --json`` prints them."""
    return json.loads(_turnlab.score(os.fspath(run_dir)))


def _binary() -> str:
    """The turnlab binary: $TURNLAB_BINARY, the installed one beside this package, the one this
    module was built with, or the one on the PATH."""
    here = os.path.dirname(os.path.abspath(__file__))
    for candidate in (os.environ.get("TURNLAB_BINARY"),
                      os.path.join(here, "..", "..", "..", "..", "bin", "turnlab"),
                      getattr(_turnlab, "BUILD_BINARY", None), shutil.which("turnlab")):
        if candidate and os.access(candidate, os.X_OK):
            return os.path.normpath(candidate)
    raise RuntimeError("cannot find the turnlab binary; set TURNLAB_BINARY")


def render(run_dir: str | os.PathLike, video: str | os.PathLike, camera: str = "birdseye",
           size: str = "1280x720", fps: float = 30) -> str:
    """Renders a run folder's video with ``turnlab render``; returns the video's path. Bad flags
    raise :class:`InputError` with the command's message."""
    cmd = [_binary(), "render", os.fspath(run_dir), "--video", os.fspath(video), "--camera", camera,
           "--size", size, "--fps", str(fps)]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode == 2:
        raise InputError(p.stderr.strip())
    if p.returncode != 0:
        raise RuntimeError(p.stderr.strip() or f"turnlab render exited {p.returncode}")
    return os.fspath(video)


class Env:
    """The step API at the planning rate: ``reset(seed)`` starts a run and returns the first
    :class:`Snapshot`; ``step(plan)`` has the Bullet car execute ``plan`` until the next planning
    cycle and returns ``(snapshot, done)``; ``result()`` is the :class:`Run` once done."""

    def __init__(self, scenario: Scenario | str = "embedded:default") -> None:
        self._stepper = _turnlab.Stepper(_scenario(scenario)._s)
        self._done = True

    def reset(self, seed: int) -> Snapshot | None:
        snapshot = self._stepper.reset(int(seed))
        self._done = snapshot is None
        return snapshot

    def step(self, plan: Plan) -> tuple[Snapshot | None, bool]:
        if self._done:
            raise InputError("turnlab.Env.step: the run has ended; call reset(seed)")
        snapshot = self._stepper.step(plan)
        self._done = snapshot is None
        return snapshot, self._done

    @property
    def context(self) -> Context:
        """The run's intersection and left-turn path (after reset)."""
        return self._stepper.context

    def result(self) -> Run:
        return Run(self._stepper.result())


def embedded_scenarios() -> list[str]:
    """Names of the scenarios built into turnlab (for ``"embedded:NAME"``)."""
    return _turnlab.embedded_scenarios()


def planner_names() -> list[str]:
    """The planners a scenario may name."""
    return _turnlab.planner_names()


def load_planner_lib(path: str | os.PathLike) -> str:
    """Loads a C++ planner plug-in (docs/plugins.md) as the planner ``"plugin"``; returns its
    name."""
    return _turnlab.load_planner_lib(os.fspath(path))
