"""revisit: certified revisits of seabed targets by a vehicle with only a compass and a
forward-looking sonar, from Python.

    import revisit
    m = revisit.load_map("maps/keywest.json")
    p = revisit.plan(m, progress=print)
    if p.status == "found":
        for leg in p.legs:
            print(leg.from_id, "->", leg.to_id, leg.heading_deg, leg.duration_s)
    p.write("out/plan")                      # plan.json, the layers, plan.svg (atomically)

Every call is the C++ library's (revisit/revisit.h), whose command line is the `revisit`
executable: the same map gives the same plan.json bytes. Long calls release the GIL (other
threads run), deliver `progress` on the calling thread, and stop on Ctrl-C
(KeyboardInterrupt), on `time_limit_s` (revisit.Stopped) or on bad input (revisit.BadInput,
whose message names the file, the feature and the fix). revisit.InternalError is a bug of
revisit: please report it.

Sets come as GeoJSON-like dicts (MultiPolygon, local metres) and, where shapely is
installed, as shapely geometries (`*_shape`). A departure set is an inner set: every point
written lies inside the certified exact set. A timeout region is an outer set: it holds every
position the vehicle may be in.
"""
from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional, Tuple, Union

from . import _revisit
from ._revisit import BadInput, InternalError, Map, Stopped

__version__: str = _revisit.__version__
__all__ = [
    "BadInput", "Stopped", "InternalError", "Map", "Progress", "Leg", "Plan", "Launch",
    "load_map", "plan", "launch", "launch_at", "regmap", "backproject", "simulate", "simulate_dives",
    "export", "import_chart", "campaign", "viewer_available", "__version__",
]


def _shape(geojson: Dict[str, Any]):
    """A shapely geometry of a GeoJSON-like dict, or None without shapely."""
    try:
        from shapely.geometry import shape
    except ImportError:
        return None
    return shape(geojson)


@dataclass(frozen=True)
class Progress:
    """How far a long call has got: `done` of at most `total` units of `stage` ("edges" for a
    plan, "first legs" for a launch region), `found` of them successful."""
    stage: str
    done: int
    found: int
    total: int
    seconds: float


@dataclass(frozen=True)
class Leg:
    """One leg of a plan: from `from_id` ("start" for the start) at the commanded compass
    heading `heading_deg` until `to_id` is certainly detected first."""
    from_id: str
    to_id: str
    heading_deg: float
    departure: Dict[str, Any]
    """Where the leg may start: an inner MultiPolygon (empty for a point start)."""
    start_point: Optional[Tuple[float, float]]
    departure_point: Optional[Tuple[float, float]]
    """Legs after the first: where the relocation on the sonar fix brings the vehicle."""
    clearance_m: Optional[float]
    """A vehicle within this distance of the departure point flies a certified leg."""
    departure_area_m2: float
    distance_m: Tuple[float, float]
    duration_s: Tuple[float, float]
    timeout_region: Dict[str, Any]
    """Where the vehicle may be when the leg times out: an outer MultiPolygon."""
    miss_robust: bool
    miss_risk: str
    recovery: List["Leg"] = field(default_factory=list)
    no_recovery: str = ""

    @property
    def departure_shape(self):
        """The departure set as a shapely geometry (None without shapely)."""
        return _shape(self.departure)

    @property
    def timeout_shape(self):
        """The timeout region as a shapely geometry (None without shapely)."""
        return _shape(self.timeout_region)


def _leg(d: Dict[str, Any]) -> Leg:
    return Leg(
        from_id=d["from"], to_id=d["to"], heading_deg=d["heading_deg"], departure=d["departure"],
        start_point=d["start_point"], departure_point=d["departure_point"],
        clearance_m=d["clearance_m"], departure_area_m2=d["departure_area_m2"],
        distance_m=d["distance_m"], duration_s=d["duration_s"],
        timeout_region=d["timeout_region"], miss_robust=d["miss_robust"],
        miss_risk=d["miss_risk"], recovery=[_leg(r) for r in d["recovery"]],
        no_recovery=d["no_recovery"])


def _progress_adapter(progress: Optional[Callable[[Progress], Any]]):
    if progress is None:
        return None
    return lambda d: progress(Progress(**d))


class Plan:
    """A certified plan, or a certified "no plan at this resolution" (`status`, and
    `no_plan_reason` says why)."""

    def __init__(self, result: "_revisit.PlanResult", map: Map):
        self._result = result
        self.map = map
        self.status: str = "found" if result.found else "no_plan"
        self.no_plan_reason: Optional[str] = None if result.found else result.no_plan_reason
        self.legs: List[Leg] = [_leg(d) for d in result.legs(map)]
        self.cost_m: float = result.cost_m
        self.seconds: float = result.seconds
        self.warnings: List[str] = list(result.warnings)
        self.svg: str = result.svg

    def to_json(self) -> str:
        """plan.json: the same bytes as `revisit plan` writes for the same map and options."""
        return self._result.json

    @property
    def layers(self) -> Dict[str, Any]:
        """layers.local.geojson, parsed (local metres)."""
        return json.loads(self._result.layers)

    @property
    def layers_wgs84(self) -> Optional[Dict[str, Any]]:
        """layers.geojson (RFC 7946), parsed: maps with an origin."""
        text = self._result.layers_wgs84
        return None if text is None else json.loads(text)

    def write(self, out: Union[str, os.PathLike]) -> List[str]:
        """Writes plan.json, the layers and plan.svg into the folder `out`, atomically (all of
        them or none). Returns the paths written, plan.json first."""
        return _revisit.write_plan(self._result, os.fspath(out))

    def __repr__(self) -> str:
        if self.status == "found":
            return f"<revisit.Plan found: {len(self.legs)} legs, {self.cost_m:.1f} m>"
        return f"<revisit.Plan no_plan: {self.no_plan_reason}>"


class Launch:
    """The certified launch region: every point from which a certified plan exists."""

    def __init__(self, result: "_revisit.LaunchResult"):
        self._result = result
        self.landmarks: List[Dict[str, Any]] = result.landmarks
        self.parts: List[Dict[str, Any]] = result.parts  # launch(..., parts=True) only
        self.area_m2: float = result.area_m2
        self.reachable_landmarks: int = result.reachable_landmarks
        self.seconds: float = result.seconds
        self.warnings: List[str] = list(result.warnings)
        self.svg: str = result.svg

    @property
    def shape(self):
        """The region (the union of every part, written inside it) as a shapely geometry (None
        without shapely)."""
        return _shape(self._result.region)

    @property
    def layers(self) -> Dict[str, Any]:
        return json.loads(self._result.layers)

    def write(self, out: Union[str, os.PathLike]) -> List[str]:
        """launch.local.geojson (+ launch.geojson), launch.svg into `out`, atomically."""
        return _revisit.write_launch(self._result, os.fspath(out))


def load_map(source: Union[str, os.PathLike, Dict[str, Any]]) -> Map:
    """A checked map from a file path, or from a dict of the map file's JSON."""
    if isinstance(source, dict):
        return _revisit.load_map_json(json.dumps(source), "<dict>")
    if isinstance(source, (str, os.PathLike)):
        return _revisit.load_map(os.fspath(source))
    raise TypeError(f"load_map: give a path or a dict, not {type(source).__name__}")


def plan(map: Map, method: int = 1, heading_cell_deg: float = 2.5, threads: int = 0,
         time_limit_s: Optional[float] = None,
         progress: Optional[Callable[[Progress], Any]] = None, **options: Any) -> Plan:
    """Plans a certified revisit of the map's target (`revisit plan`). `options` are the
    other flags of `revisit plan` with underscores: k, tol_m, margin_m, memory_mb,
    full_graph, in_order, relocation_error_m, current_mps, miss_robust, recovery,
    recovery_turn_m, map_file (plan.json's "map"; default: the path the map was loaded from)."""
    result = _revisit.plan(map, method=method, heading_cell_deg=heading_cell_deg,
                           threads=threads, time_limit_s=time_limit_s,
                           progress=_progress_adapter(progress), **options)
    return Plan(result, map)


def launch(map: Map, method: int = 1, heading_cell_deg: float = 2.5, threads: int = 0,
           time_limit_s: Optional[float] = None,
           progress: Optional[Callable[[Progress], Any]] = None, **options: Any) -> Launch:
    """The certified launch region (`revisit launch`); options as for plan."""
    return Launch(_revisit.launch(map, method=method, heading_cell_deg=heading_cell_deg,
                                  threads=threads, time_limit_s=time_limit_s,
                                  progress=_progress_adapter(progress), **options))


def launch_at(map: Map, x: float, y: float, method: int = 1, heading_cell_deg: float = 2.5,
              threads: int = 0, time_limit_s: Optional[float] = None,
              progress: Optional[Callable[[Progress], Any]] = None,
              **options: Any) -> "_revisit.LaunchAt":
    """Where one point (local metres) leads (`revisit launch --at X Y`): its first landmark,
    heading and chain cost, from a plan of that point alone."""
    return _revisit.launch_at(map, x, y, method=method, heading_cell_deg=heading_cell_deg,
                              threads=threads, time_limit_s=time_limit_s,
                              progress=_progress_adapter(progress), **options)


def regmap(map: Map, landmark: str, heading_deg: float, cell_deg: float = 2.5,
           **options: Any) -> Dict[str, Any]:
    """The registration map of a landmark over a heading cell and its projection A2D:
    {"slice": {"inner", "outer", "inner_area_m2", "outer_area_m2"}, "a2d": {...}}."""
    return _revisit.regmap(map, landmark, heading_deg, cell_deg, **options)


def backproject(map: Map, to: str, heading_deg: float, from_: Optional[str] = None,
                **options: Any) -> Dict[str, Any]:
    """The sets of one leg at a commanded heading: BACK and BACKF (inner), WBACK (outer), the
    departure set (inner, from a landmark), the forbidden landmarks."""
    return _revisit.backproject(map, to, from_, heading_deg, **options)


def _plan_json(p: Union[Plan, str]) -> str:
    return p.to_json() if isinstance(p, Plan) else p


def simulate(map: Map, plan: Union[Plan, str], samples: int = 2000, seed: int = 1,
             current_mps: Optional[float] = None) -> Dict[str, Any]:
    """Random trajectories of every leg (a Plan, or plan.json text): per leg the
    trajectories and failures; a failure is a bug of revisit."""
    return _revisit.simulate(map, _plan_json(plan), samples, seed, current_mps)


def simulate_dives(map: Map, plan: Union[Plan, str], dives: int = 1000, seed: int = 1,
                   current_mps: Optional[float] = None, miss_rate: float = 0.0) -> Dict[str, Any]:
    """Whole dives, each leg after the first started by a relocation on the sonar fix."""
    return _revisit.simulate_dives(map, _plan_json(plan), dives, seed, current_mps, miss_rate)


def export(map: Map, plan: Union[Plan, str], **options: Any) -> Dict[str, str]:
    """The MOOS-IvP mission of a found plan (`revisit export --format moos-ivp`): file name ->
    text. Options: speed_mps, depth_m, turn_s, lead_in_m, dive_timeout_s, plan_source."""
    return dict(_revisit.export_mission(map, _plan_json(plan), **options))


def import_chart(cell: Union[str, os.PathLike], window: Optional[List[float]] = None, target: str = "",
                 start_lonlat: Optional[List[float]] = None, start_m: Optional[List[float]] = None,
                 position_error_m: Optional[float] = None, **options: Any) -> Dict[str, Any]:
    """The map of an S-57 ENC cell (`revisit import-chart`, the same text): {"json": the map
    file's text, "map": it parsed (a dict for load_map), "points": the ids of every point kept,
    "report": the report's lines}. `target` empty: the first point by id. Options: the other
    flags of import-chart with underscores (start_radius_m, name, range_min_m, range_max_m,
    half_aperture_deg, heading_error_deg, speed_mps, speed_error, max_leg_length_m,
    current_mps, areas_as)."""
    r = _revisit.import_chart(os.fspath(cell), window=list(window or []), position_error_m=position_error_m,
                              target=target, start_lonlat=list(start_lonlat or []),
                              start_m=list(start_m or []), **options)
    r["map"] = json.loads(r["json"])
    return r


def viewer_available() -> bool:
    """Whether this build holds the browser viewer (campaign.html, plan --html)."""
    return _revisit.viewer_available()


def campaign(map: Union[str, os.PathLike, Dict[str, Any], None] = None, **options: Any) -> Dict[str, Any]:
    """A campaign (`revisit campaign`) on Dask: which of the map's (or cell's) points can be
    revisited, swept over alpha_deg ("1:10:1"), sonar ("map,imaging" or files) and method
    ("1,2"); outputs into `out`. Returns campaign.json's table. See revisit.campaigns."""
    from .campaigns import campaign as run
    return run(map, **options)
