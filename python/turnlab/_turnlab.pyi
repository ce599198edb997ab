# Type stubs of the C++ core turnlab._turnlab (python/module.cpp); see turnlab/__init__.pyi.

BUILD_BINARY: str

class InputError(ValueError): ...

class Vec2:
    x: float
    y: float

class VehicleState:
    t: float
    x: float
    y: float
    yaw: float
    speed: float
    accel: float
    yaw_rate: float
    steer: float

class OncomingVehicle:
    id: int
    lane: int
    s: float
    state: VehicleState
    length: float
    width: float

class Snapshot:
    t: float
    ego: VehicleState
    vehicles: list[OncomingVehicle]

class OncomingLane:
    index: int
    zone_in_s: float
    zone_out_s: float
    conflict_s: float
    ego_in_s: float
    ego_out_s: float
    ego_cross_s: float

class Context:
    planning_dt_s: float
    seed: int
    hold_s: float
    stop_line_s: float
    exit_line_s: float
    path_length: float
    lanes: list[OncomingLane]
    def station(self, x: float, y: float) -> float: ...
    def curvature(self, s: float) -> float: ...
    def position(self, s: float) -> tuple[float, float]: ...

class Plan:
    decision: str
    t: list[float]
    s: list[float]
    speed: list[float]
    message: str
    def __init__(self, decision: str, t: list[float], s: list[float], speed: list[float],
                 accel: list[float] = ..., jerk: list[float] = ..., path_x: list[float] = ...,
                 path_y: list[float] = ..., message: str = "") -> None: ...

class Planner:
    def __init__(self) -> None: ...
    def setup(self, context: Context) -> None: ...
    def plan(self, snapshot: Snapshot) -> Plan: ...

class Scenario:
    name: str
    seed: int
    duration_s: float
    source: str
    planner: str
    def yaml(self) -> str: ...
    def get(self, path: str) -> object: ...

class Run:
    texts: dict[str, str]
    def write(self, dir: str) -> None: ...

class StudyPlan:
    ids: list[str]
    name: str
    text: str
    def __init__(self, text: str, source: str, base_dir: str, track: bool = False) -> None: ...
    def is_case(self, index: int) -> bool: ...
    def run(self, index: int, with_files: bool = False) -> tuple[str, dict[str, str] | None]: ...

class Stepper:
    finished: bool
    context: Context
    def __init__(self, scenario: Scenario) -> None: ...
    def reset(self, seed: int) -> Snapshot | None: ...
    def step(self, plan: Plan) -> Snapshot | None: ...
    def result(self) -> Run: ...

def load_scenario(path: str) -> Scenario: ...
def scenario_from_yaml(yaml: str, source: str) -> Scenario: ...
def overlay(base: Scenario, yaml: str, source: str) -> Scenario: ...
def check_planner(scenario: Scenario) -> None: ...
def embedded_scenarios() -> list[str]: ...
def planner_names() -> list[str]: ...
def load_planner_lib(path: str) -> str: ...
def run(scenario: Scenario) -> Run: ...
def run_python(scenario: Scenario, planner: Planner) -> Run: ...
def score(dir: str) -> str: ...
