# Type stubs of revisit._revisit, the C++ binding (src/python/module.cpp). Use the package
# revisit, whose functions are typed in its __init__.py.
from typing import Any, Callable, Dict, List, Optional, Tuple

__version__: str

class BadInput(ValueError): ...
class Stopped(RuntimeError): ...
class InternalError(RuntimeError): ...

class Map:
    @property
    def name(self) -> str: ...
    @property
    def source(self) -> str: ...
    @property
    def landmark_ids(self) -> List[str]: ...
    @property
    def target_ids(self) -> List[str]: ...
    @property
    def landmarks(self) -> List[Dict[str, Any]]: ...
    @property
    def start(self) -> List[Tuple[float, float]]: ...

class PlanResult:
    found: bool
    no_plan_reason: str
    json: str
    layers: str
    layers_wgs84: Optional[str]
    svg: str
    seconds: float
    warnings: List[str]
    cost_m: float
    evaluated_edges: int
    candidate_edges: int
    def legs(self, map: Map) -> List[Dict[str, Any]]: ...

class LaunchResult:
    area_m2: float
    reachable_landmarks: int
    evaluated_edges: int
    layers: str
    layers_wgs84: Optional[str]
    svg: str
    seconds: float
    warnings: List[str]
    part_count: int
    region: Dict[str, Any]
    landmarks: List[Dict[str, Any]]
    parts: List[Dict[str, Any]]

class LaunchAt:
    found: bool
    point: Tuple[float, float]
    landmark: str
    heading_deg: float
    chain_cost_m: float
    cost_m: float
    legs: int
    reason: str
    seconds: float

def load_map(path: str) -> Map: ...
def load_map_json(text: str, source: str = ...) -> Map: ...
def plan(map: Map, method: int = ..., heading_cell_deg: float = ..., k: int = ...,
         tol_m: Optional[float] = ..., margin_m: float = ..., threads: int = ...,
         memory_mb: float = ..., full_graph: bool = ..., in_order: bool = ...,
         relocation_error_m: float = ..., current_mps: Optional[float] = ...,
         miss_robust: bool = ..., recovery: bool = ..., recovery_turn_m: float = ...,
         map_file: Optional[str] = ..., time_limit_s: Optional[float] = ...,
         progress: Optional[Callable[[Dict[str, Any]], Any]] = ...) -> PlanResult: ...
def launch(map: Map, method: int = ..., heading_cell_deg: float = ..., k: int = ...,
           tol_m: Optional[float] = ..., margin_m: float = ..., threads: int = ...,
           memory_mb: float = ..., relocation_error_m: float = ...,
           current_mps: Optional[float] = ..., miss_robust: bool = ...,
           time_limit_s: Optional[float] = ...,
           progress: Optional[Callable[[Dict[str, Any]], Any]] = ...,
           parts: bool = ...) -> LaunchResult: ...
def launch_at(map: Map, x: float, y: float, method: int = ..., heading_cell_deg: float = ...,
              k: int = ..., tol_m: Optional[float] = ..., margin_m: float = ..., threads: int = ...,
              memory_mb: float = ..., relocation_error_m: float = ...,
              current_mps: Optional[float] = ..., miss_robust: bool = ...,
              time_limit_s: Optional[float] = ...,
              progress: Optional[Callable[[Dict[str, Any]], Any]] = ...) -> LaunchAt: ...
def write_plan(result: PlanResult, out: str) -> List[str]: ...
def write_launch(result: LaunchResult, out: str) -> List[str]: ...
def regmap(map: Map, landmark: str, heading_deg: float, cell_deg: float = ...,
           tol_m: Optional[float] = ..., margin_m: float = ...) -> Dict[str, Any]: ...
def backproject(map: Map, to: str, from_: Optional[str] = ..., heading_deg: float = ...,
                method: int = ..., cell_deg: float = ..., tol_m: Optional[float] = ...,
                margin_m: float = ..., relocation_error_m: float = ...) -> Dict[str, Any]: ...
def simulate(map: Map, plan_json: str, samples: int = ..., seed: int = ...,
             current_mps: Optional[float] = ...) -> Dict[str, Any]: ...
def simulate_dives(map: Map, plan_json: str, dives: int = ..., seed: int = ...,
                   current_mps: Optional[float] = ..., miss_rate: float = ...) -> Dict[str, Any]: ...
def export_mission(map: Map, plan_json: str, speed_mps: Optional[float] = ..., depth_m: float = ...,
                   turn_s: float = ..., lead_in_m: float = ..., dive_timeout_s: float = ...,
                   plan_source: str = ...) -> List[Tuple[str, str]]: ...
def import_chart(cell: str, window: List[float] = ..., position_error_m: Optional[float] = ...,
                 target: str = ..., start_lonlat: List[float] = ..., start_m: List[float] = ...,
                 start_radius_m: float = ..., name: str = ..., range_min_m: float = ...,
                 range_max_m: float = ..., half_aperture_deg: float = ..., heading_error_deg: float = ...,
                 speed_mps: float = ..., speed_error: float = ..., max_leg_length_m: Optional[float] = ...,
                 current_mps: float = ..., areas_as: str = ...) -> Dict[str, Any]: ...
def to_wgs84(map: Map, points: List[Tuple[float, float]]) -> List[Tuple[float, float]]: ...
def viewer_available() -> bool: ...
def html_page(title: str, layers: List[Tuple[str, str]]) -> str: ...
