"""revisit campaigns: which targets of a chart (or a map) can be revisited, swept over compass
errors, sonars and departure methods, on Dask distributed.

    revisit campaign --cell US5FL4DR.000 --window ... --start-lonlat LON LAT \\
        --alpha-deg 2:8:2 --sonar map,imaging --method 1,2 --workers 2 --out out/campaign
    python3 -m revisit.campaigns ...            # the same (revisit campaign runs this)
    revisit.campaign(map="maps/keywest.json", alpha_deg="2:8:2", out="out/campaign")

One task per (target, sweep point): the map with that point as its target and every other
point a landmark, the compass error alpha (motion.heading_error_deg) and the sonar of the sweep
point, planned by revisit.plan on one thread. The tasks run on an embedded LocalCluster
(`workers` processes of one thread) or on an existing cluster (`scheduler`: tcp://HOST:PORT).
Dask schedules them, retries the tasks of a worker that dies, and reports progress; revisit has
no scheduler, queue or RPC of its own.

Every finished task is written to the results store (a folder of one JSON file per task,
named by a hash of everything the task computes from, written to a temporary and renamed): a
campaign that is interrupted resumes from it, and a campaign with other inputs does not see
its results. The outputs (campaign.json, .csv, .geojson, .html) are made from the store,
sorted by task, once every task has a result: they do not depend on the number of workers or
on the order tasks finish in, and they are written together (temporaries renamed at the end).
"""
from __future__ import annotations

import argparse
import csv
import hashlib
import io
import json
import math
import os
import sys
import tempfile
import time
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

from . import _revisit

# The sonars a sweep may name: "map" is the map's own sensor.
SONAR_PRESETS: Dict[str, Optional[Dict[str, float]]] = {
    "map": None,
    # A forward-looking imaging sonar, 130 degrees wide, 120 m (maps/keywest-imaging.json's kind).
    "imaging": {"range_min_m": 1.0, "range_max_m": 120.0, "half_aperture_deg": 65.0},
    # The paper's: 40 degrees wide, 2 to 15 m (import-chart's defaults).
    "paper": {"range_min_m": 2.0, "range_max_m": 15.0, "half_aperture_deg": 20.0},
}
SENSOR_FIELDS = ("range_min_m", "range_max_m", "half_aperture_deg")
OUTPUTS = ("campaign.json", "campaign.csv", "campaign.geojson", "campaign.html")
# Bump when a task's result changes meaning: older stores are then not reused.
STORE_FORMAT = 1


class CampaignError(ValueError):
    """Bad input of a campaign (the message names the file or option and the fix)."""


# ---- parsing the sweep -------------------------------------------------------------------

def parse_numbers(text: Union[str, Sequence[float], float], option: str) -> List[float]:
    """`A:B:S` (A to B inclusive by S), `x,y,z`, or one number; also a list of numbers."""
    if isinstance(text, (int, float)):
        values = [float(text)]
    elif not isinstance(text, str):
        values = [float(v) for v in text]
    else:
        values = []
        for part in text.split(","):
            part = part.strip()
            try:
                if ":" in part:
                    pieces = part.split(":")
                    if len(pieces) != 3:
                        raise ValueError
                    a, b, s = (float(p) for p in pieces)
                    if not (s > 0 and b >= a and math.isfinite(a + b + s)):
                        raise ValueError
                    n = int(math.floor((b - a) / s + 1e-9)) + 1
                    if n > 100000:
                        raise CampaignError(f"{option} {text}: {n} values; give at most 100000")
                    values += [round(a + i * s, 9) for i in range(n)]
                else:
                    values.append(float(part))
            except CampaignError:
                raise
            except ValueError:
                raise CampaignError(
                    f"{option} {text}: {part!r} is not a number or START:STOP:STEP (STOP >= START, "
                    f"STEP > 0); give e.g. {option} 1:10:1 or {option} 2,5,8") from None
    if not values or not all(math.isfinite(v) for v in values):
        raise CampaignError(f"{option} {text}: give finite numbers, e.g. {option} 1:10:1")
    return sorted(set(values))


def parse_methods(text: Union[str, Sequence[int], int]) -> List[int]:
    if isinstance(text, int):
        items = [text]
    elif isinstance(text, str):
        items = [p.strip() for p in text.split(",")]
    else:
        items = list(text)
    out = []
    for m in items:
        if str(m) not in ("1", "2"):
            raise CampaignError(f"--method {text}: {m!r} is not 1 (leave while seeing) or 2 (turn on the "
                                "spot); give e.g. --method 1,2")
        out.append(int(m))
    return sorted(set(out))


def read_sonar_file(path: str) -> Dict[str, float]:
    """A sonar from a JSON file: {"range_min_m", "range_max_m", "half_aperture_deg"}, or a map
    file's "sensor"."""
    try:
        with open(path, encoding="utf-8") as f:
            d = json.load(f)
    except OSError as e:
        raise CampaignError(f"--sonar {path}: cannot read it ({e.strerror}); give a preset "
                            f"({', '.join(SONAR_PRESETS)}) or a JSON file of the sensor") from None
    except ValueError as e:
        raise CampaignError(f"--sonar {path}: not JSON ({e}); give a JSON object "
                            '{"range_min_m": 1, "range_max_m": 120, "half_aperture_deg": 65}') from None
    if isinstance(d, dict) and isinstance(d.get("sensor"), dict):
        d = d["sensor"]
    if not isinstance(d, dict) or any(k not in d for k in SENSOR_FIELDS):
        raise CampaignError(f"--sonar {path}: not a sensor; give a JSON object with "
                            + ", ".join(SENSOR_FIELDS) + ' (metres, degrees: HALF the beam width), '
                            'or a map file with a "sensor"')
    extra = sorted(set(d) - set(SENSOR_FIELDS))
    if extra:
        raise CampaignError(f"--sonar {path}: unknown member(s) {', '.join(extra)}; a sensor has only "
                            + ", ".join(SENSOR_FIELDS))
    for k in SENSOR_FIELDS:
        if not isinstance(d[k], (int, float)) or isinstance(d[k], bool):
            raise CampaignError(f"--sonar {path}: {k} must be a number (got {d[k]!r})")
    return {k: float(d[k]) for k in SENSOR_FIELDS}


def parse_sonars(text: Union[str, Sequence[str]]) -> List[Tuple[str, Optional[Dict[str, float]]]]:
    """(name, sensor or None for the map's) per comma-separated preset or file."""
    items = [p.strip() for p in text.split(",")] if isinstance(text, str) else list(text)
    out: Dict[str, Optional[Dict[str, float]]] = {}
    for item in items:
        if item in SONAR_PRESETS:
            out[item] = SONAR_PRESETS[item]
        elif item:
            out[item] = read_sonar_file(item)
        else:
            raise CampaignError(f"--sonar {text}: an empty name; give presets or files, e.g. "
                                "--sonar map,imaging")
    return sorted(out.items())


# ---- one task ----------------------------------------------------------------------------

def task_map(base: Dict[str, Any], target: str, alpha_deg: float,
             sensor: Optional[Dict[str, float]]) -> Dict[str, Any]:
    """The map of one task: `target` the target, the map's other points and its old target
    landmarks, alpha the compass error, `sensor` the sonar (None: the map's)."""
    d = json.loads(json.dumps(base))
    if "targets" in d:
        raise CampaignError(f"{d.get('name', 'the map')}: a tour map (\"targets\"); a campaign needs a map "
                            'with one "target" (each point becomes the target in turn)')
    landmarks = d.get("landmarks", [])
    for i, lm in enumerate(landmarks):
        if lm.get("id") == target:
            if "polygon" in lm or "lonlat_polygon" in lm:
                raise _revisit.BadInput(f"{d.get('name', 'the map')}: target {target}: a polygon landmark; a "
                                        "campaign's targets are points: give the id of a point")
            d["target"], landmarks[i] = lm, d["target"]
            break
    else:
        if d["target"].get("id") != target:
            some = [lm["id"] for lm in landmarks[:3]]
            raise _revisit.BadInput(f"{d.get('name', 'the map')}: target {target}: no landmark of the map has "
                                    f"this id; give the id of one of its points, e.g. {', '.join(some)}")
    d["motion"]["heading_error_deg"] = alpha_deg
    if sensor is not None:
        d["sensor"] = dict(sensor)
    return d


def run_task(spec: Dict[str, Any]) -> Dict[str, Any]:
    """One (target, sweep point): plan it (and its launch region when asked). Never raises on
    bad input or on the time limit: they are the result."""
    t0 = time.monotonic()
    r: Dict[str, Any] = {"key": spec["key"], "status": None, "cost_m": None, "legs": None,
                         "no_plan_reason": None, "error": None}
    try:
        base = json.loads(spec["map"])
        d = task_map(base, spec["target"], spec["alpha_deg"], spec["sensor"])
        source = (f"{spec['map_source']} (target {spec['target']}, alpha {spec['alpha_deg']:g} deg, sonar "
                  f"{spec['sonar']})")
        m = _revisit.load_map_json(json.dumps(d), source)
        p = _revisit.plan(m, method=spec["method"], threads=1, time_limit_s=spec["time_limit_s"],
                          memory_mb=spec["memory_mb"], heading_cell_deg=spec["heading_cell_deg"],
                          map_file=spec["map_source"])
        r["status"] = "found" if p.found else "no_plan"
        if p.found:
            r["cost_m"] = p.cost_m
            r["legs"] = len(p.legs(m))
        else:
            r["no_plan_reason"] = p.no_plan_reason
        if spec["launch"]:
            lr = _revisit.launch(m, method=spec["method"], threads=1, time_limit_s=spec["time_limit_s"],
                                 memory_mb=spec["memory_mb"], heading_cell_deg=spec["heading_cell_deg"])
            r["launch_area_m2"] = lr.area_m2
    except _revisit.BadInput as e:
        r["status"], r["error"] = "bad_input", str(e)
    except CampaignError as e:
        r["status"], r["error"] = "bad_input", str(e)
    except _revisit.Stopped as e:
        r["status"], r["error"] = "stopped", f"{e}; give a larger --time-limit-s"
    except _revisit.InternalError as e:
        r["status"], r["error"] = "internal_error", f"a bug of revisit, please report it: {e}"
    r["seconds"] = time.monotonic() - t0
    r["worker_pid"] = os.getpid()
    return r


# ---- the store ---------------------------------------------------------------------------

def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _open_temporary(folder: str, name: str):
    """A temporary beside `name` in `folder` with the mode a new file gets (mkstemp's is 0600)."""
    fd, tmp = tempfile.mkstemp(prefix="." + name + ".", suffix=".tmp", dir=folder)
    os.fchmod(fd, 0o666 & ~_umask())
    return fd, tmp


def _atomic_write(path: str, text: str) -> None:
    folder = os.path.dirname(path) or "."
    fd, tmp = _open_temporary(folder, os.path.basename(path))
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


class Store:
    """The results store: one JSON file per task, `<hash>.json`, written atomically."""

    def __init__(self, folder: str):
        self.folder = folder
        try:
            os.makedirs(folder, exist_ok=True)
        except OSError as e:
            raise CampaignError(f"--store {folder}: cannot make the folder ({e.strerror}); give a folder "
                                "that can be written") from None
        if not os.path.isdir(folder):
            raise CampaignError(f"--store {folder}: not a folder; give a folder for the results store")

    def path(self, digest: str) -> str:
        return os.path.join(self.folder, digest + ".json")

    def get(self, digest: str, key: str) -> Optional[Dict[str, Any]]:
        try:
            with open(self.path(digest), encoding="utf-8") as f:
                r = json.load(f)
        except (OSError, ValueError):
            return None  # not computed yet (or a foreign file: computed again)
        return r if isinstance(r, dict) and r.get("key") == key else None

    def put(self, digest: str, result: Dict[str, Any]) -> None:
        _atomic_write(self.path(digest), json.dumps(result, sort_keys=True))


# ---- the campaign ------------------------------------------------------------------------

def _digest(spec: Dict[str, Any]) -> str:
    """A hash of everything a task computes from (its map text, target, sweep point, options)."""
    content = {k: spec[k] for k in sorted(spec) if k not in ("key",)}
    content["store_format"] = STORE_FORMAT
    content["revisit_version"] = _revisit.__version__
    return hashlib.sha256(json.dumps(content, sort_keys=True).encode()).hexdigest()[:32]


def _point_ids(base: Dict[str, Any]) -> List[str]:
    ids = [lm["id"] for lm in base.get("landmarks", []) if "polygon" not in lm and "lonlat_polygon" not in lm]
    ids.append(base["target"]["id"])
    return sorted(ids)


def _bin(value: Optional[float], alphas: List[float], status_error: bool) -> str:
    if value is None:
        return "error" if status_error else "none"
    i = alphas.index(value)
    return "alpha%d" % (1 + (round(4 * i / (len(alphas) - 1)) if len(alphas) > 1 else 4))


class _LogProgress:
    """Progress for a log (a file or a pipe): one full line every 5 s at most, and the last,
    as the executable's progress (README, "Command line") — not thousands of carriage
    returns."""

    def __init__(self, total: int, initial: int):
        self.total, self.done = total, initial
        self.started = self.last = time.monotonic()

    def update(self, n: int) -> None:
        self.done += n
        now = time.monotonic()
        if now - self.last >= 5 or self.done == self.total:
            self.last = now
            elapsed = now - self.started
            print(f"campaign: {self.done} of {self.total} tasks, {elapsed:.0f} s", file=sys.stderr, flush=True)

    def close(self) -> None:
        pass


def _progress_bar(total: int, initial: int, quiet: bool):
    if quiet:
        return None
    if not sys.stderr.isatty():
        return _LogProgress(total, initial)
    try:
        from tqdm import tqdm
    except ImportError:
        return _LogProgress(total, initial)
    return tqdm(total=total, initial=initial, unit="task", file=sys.stderr, dynamic_ncols=True,
                desc="campaign", smoothing=0.1)


def _client(scheduler: Optional[str], workers: int):
    """A dask.distributed Client: on the scheduler at `scheduler`, or on an embedded LocalCluster
    of `workers` one-thread processes."""
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError as e:
        raise CampaignError(f"the campaign runs on Dask distributed, which this Python lacks ({e}); install "
                            "Debian's python3-distributed and run it with /usr/bin/python3") from None
    import logging
    if scheduler:
        try:
            return Client(scheduler, timeout="20s"), None
        except (OSError, TimeoutError) as e:
            raise CampaignError(f"--scheduler {scheduler}: no Dask scheduler answers there ({e}); start one "
                                "with `dask scheduler` and give its address tcp://HOST:PORT") from None
    if workers < 1:
        raise CampaignError(f"--workers {workers}: give at least 1")
    # The workers plan on one thread each: more threads would only share their cores.
    cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0",
                           silence_logs=logging.ERROR)
    return Client(cluster), cluster


def campaign(map: Union[str, os.PathLike, Dict[str, Any], None] = None, *, cell: Optional[str] = None,
             window: Optional[Sequence[float]] = None, start_lonlat: Optional[Sequence[float]] = None,
             start_m: Optional[Sequence[float]] = None, start_radius_m: float = 0.0,
             position_error_m: Optional[float] = None, areas_as: str = "obstacles",
             targets: Optional[Sequence[str]] = None, alpha_deg: Union[str, Sequence[float], None] = None,
             sonar: Union[str, Sequence[str]] = "map", method: Union[str, Sequence[int], int] = "1",
             launch: bool = False, time_limit_s: Optional[float] = None, heading_cell_deg: float = 2.5,
             memory_mb: float = 1024, workers: int = 1, scheduler: Optional[str] = None,
             out: Union[str, os.PathLike] = "campaign", store: Optional[str] = None, quiet: bool = False,
             max_tasks: Optional[int] = None, chart_options: Optional[Dict[str, Any]] = None) -> Dict[str, Any]:
    """Runs a campaign and writes its outputs into `out` (see the module's doc). Give a `map`
    (a path or a dict) or a `cell` (an S-57 ENC cell, with `window` and a start). Returns the
    table written to campaign.json. `max_tasks` stops after computing that many new tasks
    (for tests: an interrupted campaign), writing no outputs."""
    out = os.fspath(out)
    parameters: Dict[str, Any] = {}
    if (map is None) == (cell is None):
        raise CampaignError("give exactly one of --map MAP.json and --cell CELL.000")
    if cell is not None:
        if (start_lonlat is None) == (start_m is None):
            raise CampaignError("--cell: give exactly one start: --start-lonlat LON LAT or --start-m X Y")
        opts = dict(chart_options or {})
        imported = _revisit.import_chart(
            os.fspath(cell), window=list(window or []), position_error_m=position_error_m,
            start_lonlat=list(start_lonlat or []), start_m=list(start_m or []), start_radius_m=start_radius_m,
            areas_as=areas_as, **opts)
        for line in imported["report"]:
            if not quiet:
                print(line, file=sys.stderr)
        base = json.loads(imported["json"])
        map_source = os.path.basename(os.fspath(cell))
        parameters.update({"cell": map_source, "window": list(window) if window else None,
                           "start_lonlat": list(start_lonlat) if start_lonlat else None,
                           "start_m": list(start_m) if start_m else None, "start_radius_m": start_radius_m,
                           "position_error_m": position_error_m, "areas_as": areas_as, "chart_options": opts})
    elif isinstance(map, dict):
        base = json.loads(json.dumps(map))
        map_source = str(base.get("name", "<dict>"))
        parameters["map"] = map_source
    else:
        path = os.fspath(map)
        _revisit.load_map(path)  # the map reader's judgement first: exit 2 naming the file
        with open(path, encoding="utf-8") as f:
            base = json.load(f)
        map_source = os.path.basename(path)
        parameters["map"] = map_source
    if "targets" in base:
        raise CampaignError(f"{map_source}: a tour map (\"targets\"); a campaign needs a map with one "
                            '"target" (each point becomes the target in turn)')
    base_map = _revisit.load_map_json(json.dumps(base), map_source)
    alphas = parse_numbers(alpha_deg if alpha_deg is not None else [base["motion"]["heading_error_deg"]],
                           "--alpha-deg")
    sonars = parse_sonars(sonar)
    methods = parse_methods(method)
    all_points = _point_ids(base)
    target_ids = sorted(set(targets)) if targets else all_points
    if time_limit_s is not None and not (time_limit_s > 0):
        raise CampaignError(f"--time-limit-s {time_limit_s}: give a number of seconds > 0")
    parameters.update({
        "targets": list(targets) if targets else "all points", "alpha_deg": alphas,
        "sonars": {name: s if s is not None else {"map": dict(base["sensor"])} for name, s in sonars},
        "methods": methods, "launch": launch, "time_limit_s": time_limit_s,
        "heading_cell_deg": heading_cell_deg, "memory_mb": memory_mb, "threads_per_task": 1})

    map_text = json.dumps(base, sort_keys=True)
    specs = []
    for t in target_ids:
        for sname, sensor in sonars:
            for m in methods:
                for a in alphas:
                    spec = {"map": map_text, "map_source": map_source, "target": t, "alpha_deg": a,
                            "sonar": sname, "sensor": sensor, "method": m, "launch": launch,
                            "time_limit_s": time_limit_s, "heading_cell_deg": heading_cell_deg,
                            "memory_mb": memory_mb}
                    spec["key"] = f"{t}|sonar={sname}|method={m}|alpha={a:g}"
                    specs.append((_digest(spec), spec))
    st = Store(store if store is not None else os.path.join(out, "store"))
    results: Dict[str, Dict[str, Any]] = {}
    pending = []
    for digest, spec in specs:
        r = st.get(digest, spec["key"])
        if r is None:
            pending.append((digest, spec))
        else:
            results[spec["key"]] = r
    if max_tasks is not None:
        pending = pending[:max_tasks]
    t0 = time.monotonic()
    failed: Dict[str, str] = {}
    if pending:
        _run_on_dask(pending, st, results, failed, len(specs), scheduler, workers, quiet)
    wall = time.monotonic() - t0
    if not quiet:
        computed = [results[s["key"]] for _, s in pending if s["key"] in results]
        task_s = sum(r["seconds"] for r in computed)
        print(f"campaign: {len(specs)} tasks ({len(specs) - len(pending)} from the store), {len(computed)} "
              f"computed in {wall:.1f} s wall, {task_s:.1f} s in tasks", file=sys.stderr)
    if failed:
        raise RuntimeError(f"{len(failed)} task(s) did not finish (e.g. {next(iter(failed))}: "
                           f"{next(iter(failed.values()))}); run the campaign again: it resumes from the store "
                           f"{st.folder}")
    if max_tasks is not None and len(results) < len(specs):
        return {"interrupted": True, "done": len(results), "total": len(specs)}
    table = _table(base, base_map, target_ids, [s for _, s in specs], results, parameters, alphas)
    _write_outputs(out, table, base, base_map, alphas)
    return table


def _run_on_dask(pending, st, results, failed, total, scheduler, workers, quiet):
    from dask.distributed import as_completed
    client, cluster = _client(scheduler, workers)
    bar = _progress_bar(total, total - len(pending), quiet)
    try:
        futures = {}
        for digest, spec in pending:
            f = client.submit(run_task, spec, key="revisit-task-" + digest, pure=False, retries=2)
            futures[f] = (digest, spec)
        for f in as_completed(list(futures)):
            digest, spec = futures.pop(f)
            try:
                r = f.result()
            except Exception as e:  # a worker lost too often (KilledWorker), or a crash: not stored
                failed[spec["key"]] = f"{type(e).__name__}: {e}"
            else:
                st.put(digest, r)
                results[spec["key"]] = r
            f.release()  # stored: the cluster may forget it (a lost worker then recomputes nothing)
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
        client.close()
        if cluster is not None:
            cluster.close()


def _table(base, base_map, target_ids, specs, results, parameters, alphas) -> Dict[str, Any]:
    positions: Dict[str, Tuple[float, float]] = {}
    for lm in base_map.landmarks:
        if len(lm["shape"]) == 1:
            positions[lm["id"]] = tuple(lm["shape"][0])
    has_origin = "origin" in base
    ids = [t for t in target_ids if t in positions]
    lonlat = dict(zip(ids, _revisit.to_wgs84(base_map, [positions[t] for t in ids]))) if has_origin else {}
    by_target: Dict[str, List[Dict[str, Any]]] = {t: [] for t in target_ids}
    for spec in specs:
        r = results[spec["key"]]
        row = {"alpha_deg": spec["alpha_deg"], "sonar": spec["sonar"], "method": spec["method"],
               "status": r["status"], "cost_m": r["cost_m"], "legs": r["legs"],
               "no_plan_reason": r["no_plan_reason"], "error": r["error"]}
        if "launch_area_m2" in r:
            row["launch_area_m2"] = r["launch_area_m2"]
        by_target[spec["target"]].append(row)
    entries = []
    for t in target_ids:
        rows = sorted(by_target[t], key=lambda x: (x["sonar"], x["method"], x["alpha_deg"]))
        found = [x["alpha_deg"] for x in rows if x["status"] == "found"]
        by: Dict[str, Optional[float]] = {}
        for x in rows:
            k = f"sonar={x['sonar']},method={x['method']}"
            by.setdefault(k, None)
            if x["status"] == "found":
                by[k] = max(by[k] or x["alpha_deg"], x["alpha_deg"])
        e: Dict[str, Any] = {"id": t, "position_m": list(positions[t]) if t in positions else None}
        if t in lonlat:
            e["lonlat"] = list(lonlat[t])
        e["largest_alpha_deg"] = max(found) if found else None
        e["largest_alpha_deg_by"] = by
        e["errors"] = sorted({x["error"] for x in rows if x["status"] != "found" and x["error"]})
        e["results"] = rows
        entries.append(e)
    return {"revisit_version": _revisit.__version__, "parameters": parameters,
            "origin": base.get("origin"), "targets": entries}


def _csv(table) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    cols = ["target", "lon", "lat", "x_m", "y_m", "sonar", "method", "alpha_deg", "status", "cost_m", "legs",
            "launch_area_m2", "largest_alpha_deg", "no_plan_reason", "error"]
    w.writerow(cols)
    num = lambda v: "" if v is None else (f"{v:.9g}" if isinstance(v, float) else str(v))
    for e in table["targets"]:
        lon, lat = e.get("lonlat", (None, None))
        x, y = e["position_m"] or (None, None)
        for r in e["results"]:
            w.writerow([e["id"], num(lon), num(lat), num(x), num(y), r["sonar"], r["method"], num(r["alpha_deg"]),
                        r["status"], num(r["cost_m"]), num(r["legs"]), num(r.get("launch_area_m2")),
                        num(e["largest_alpha_deg"]), r["no_plan_reason"] or "", r["error"] or ""])
    return buf.getvalue()


def _summary(e, alphas) -> Dict[str, Any]:
    rows = e["results"]
    p: Dict[str, Any] = {"id": e["id"], "largest_alpha_deg": e["largest_alpha_deg"],
                         "largest_alpha_deg_by": e["largest_alpha_deg_by"]}
    for r in rows:
        k = f"sonar={r['sonar']},method={r['method']},alpha={r['alpha_deg']:g}"
        p[k] = r["status"] if r["status"] != "found" else f"found: {r['cost_m']:.1f} m, {r['legs']} legs"
    reasons = sorted({r["no_plan_reason"] for r in rows if r["no_plan_reason"]})
    if reasons:
        p["no_plan_reasons"] = reasons
    if e["errors"]:
        p["errors"] = e["errors"]
    if any("launch_area_m2" in r for r in rows):
        p["launch_area_m2"] = {f"sonar={r['sonar']},method={r['method']},alpha={r['alpha_deg']:g}":
                               r.get("launch_area_m2") for r in rows}
    return p


def _geojson(table, alphas, local: bool) -> str:
    feats = []
    for e in table["targets"]:
        pos = e["position_m"] if local else e.get("lonlat")
        if pos is None:
            continue
        props = _summary(e, alphas)
        if local:
            props = {"layer": "campaign",
                     "label": _bin(e["largest_alpha_deg"], alphas, bool(e["errors"]) and
                                   all(r["status"] == "bad_input" for r in e["results"])),
                     "landmark_id": e["id"], **props}
        feats.append({"type": "Feature", "geometry": {"type": "Point", "coordinates": list(pos)},
                      "properties": props})
    fc: Dict[str, Any] = {"type": "FeatureCollection"}
    if local:
        fc["revisit:frame"] = "local-enu-metres"
        if table["origin"]:
            fc["revisit:origin"] = table["origin"]
    fc["features"] = feats
    return json.dumps(fc, indent=1, sort_keys=False) + "\n"


def _write_outputs(out: str, table, base, base_map, alphas) -> List[str]:
    try:
        os.makedirs(out, exist_ok=True)
    except OSError as e:
        raise CampaignError(f"--out {out}: cannot make the folder ({e.strerror}); give a folder that can be "
                            "written") from None
    files = {"campaign.json": json.dumps(table, indent=1) + "\n", "campaign.csv": _csv(table)}
    has_origin = bool(table["origin"])
    # RFC 7946 (WGS-84) when the map has an origin; else local metres, marked as such.
    files["campaign.geojson"] = _geojson(table, alphas, local=not has_origin)
    if _revisit.viewer_available():
        local = _geojson(table, alphas, local=True)
        files["campaign.html"] = _revisit.html_page(f"campaign {base.get('name', '')}",
                                                    [("campaign.local.geojson", local)])
    elif not table.get("quiet"):
        print("campaign: campaign.html not written: this revisit was built without the browser viewer "
              "(viz/node_modules); run `bash scripts/install-deps`, then `bash scripts/build`", file=sys.stderr)
    # All or none: every file to a temporary first, then the renames; an earlier run's
    # campaign.html that this one does not write is removed.
    tmps = []
    try:
        for name, text in files.items():
            fd, tmp = _open_temporary(out, name)
            tmps.append((tmp, os.path.join(out, name)))
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                f.write(text)
                f.flush()
                os.fsync(f.fileno())
    except BaseException:
        for tmp, _ in tmps:
            if os.path.exists(tmp):
                os.unlink(tmp)
        raise
    for tmp, final in tmps:
        os.replace(tmp, final)
    for name in OUTPUTS:
        if name not in files and os.path.exists(os.path.join(out, name)):
            os.unlink(os.path.join(out, name))
    return [final for _, final in tmps]


# ---- the command line --------------------------------------------------------------------

def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="revisit campaign",
        description="Which targets of a chart or map can be revisited: one certified plan per (target, "
                    "sweep point), on Dask distributed. Writes campaign.json, .csv, .geojson, .html into --out.")
    src = p.add_argument_group("input (one of)")
    src.add_argument("--map", help="map file (JSON): its points are the targets")
    src.add_argument("--cell", help="S-57 ENC cell (.000), imported as by revisit import-chart")
    p.add_argument("--window", nargs=4, type=float, metavar=("LON0", "LAT0", "LON1", "LAT1"),
                   help="--cell: the window (degrees)")
    p.add_argument("--start-lonlat", nargs=2, type=float, metavar=("LON", "LAT"), help="--cell: the start")
    p.add_argument("--start-m", nargs=2, type=float, metavar=("X", "Y"), help="--cell: the start, local metres")
    p.add_argument("--start-radius-m", type=float, default=0.0)
    p.add_argument("--position-error-m", type=float, help="--cell: every point's position error (default: CATZOC)")
    p.add_argument("--areas-as", default="obstacles", choices=["obstacles", "landmarks"])
    for flag, default in (("--range-min-m", 2.0), ("--range-max-m", 15.0), ("--half-aperture-deg", 20.0),
                          ("--speed-mps", 1.0), ("--speed-error", 0.1), ("--current-mps", 0.0)):
        p.add_argument(flag, type=float, default=default, help=f"--cell: the map's (default {default})")
    p.add_argument("--max-leg-length-m", type=float, help="--cell: the map's longest leg")
    p.add_argument("--targets", help="comma-separated ids (default: every point of the map)")
    p.add_argument("--alpha-deg", help="compass errors: START:STOP:STEP or a,b,c (default: the map's)")
    p.add_argument("--sonar", default="map",
                   help=f"sonars: presets ({', '.join(SONAR_PRESETS)}) or sensor JSON files, comma-separated")
    p.add_argument("--method", default="1", help="departure methods: 1, 2 or 1,2")
    p.add_argument("--launch", action="store_true", help="also the launch region's area")
    p.add_argument("--time-limit-s", type=float, help="per task (a stopped task is reported as such)")
    p.add_argument("--heading-cell-deg", type=float, default=2.5)
    p.add_argument("--memory-mb", type=float, default=1024, help="per task's caches")
    p.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                   help="the embedded LocalCluster's one-thread worker processes (default: the cores)")
    p.add_argument("--scheduler", help="tcp://HOST:PORT of a running Dask scheduler (instead of --workers)")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--store", help="results store folder (default: OUT/store)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    return p


def main(argv: Optional[Sequence[str]] = None) -> int:
    a = _parser().parse_args(argv)
    chart_options = {"range_min_m": a.range_min_m, "range_max_m": a.range_max_m,
                     "half_aperture_deg": a.half_aperture_deg, "speed_mps": a.speed_mps,
                     "speed_error": a.speed_error, "current_mps": a.current_mps,
                     "max_leg_length_m": a.max_leg_length_m}
    try:
        table = campaign(
            a.map, cell=a.cell, window=a.window, start_lonlat=a.start_lonlat, start_m=a.start_m,
            start_radius_m=a.start_radius_m, position_error_m=a.position_error_m, areas_as=a.areas_as,
            targets=[t for t in a.targets.split(",") if t] if a.targets else None, alpha_deg=a.alpha_deg,
            sonar=a.sonar, method=a.method, launch=a.launch, time_limit_s=a.time_limit_s,
            heading_cell_deg=a.heading_cell_deg, memory_mb=a.memory_mb, workers=a.workers,
            scheduler=a.scheduler, out=a.out, store=a.store, quiet=a.quiet,
            chart_options=chart_options if a.cell else None)
    except (CampaignError, _revisit.BadInput) as e:
        for line in str(e).split("\n"):
            print(f"revisit: error: {line}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("revisit: stopped (Ctrl-C); the results so far are in the store: run the campaign again to "
              "resume", file=sys.stderr)
        return 130
    except RuntimeError as e:
        print(f"revisit: campaign not finished: {e}", file=sys.stderr)
        return 1
    n = len(table["targets"])
    ok = sum(1 for e in table["targets"] if e["largest_alpha_deg"] is not None)
    bad = sum(1 for e in table["targets"] if e["errors"])
    print(f"wrote {a.out}: {n} targets, {ok} with a plan at some swept point"
          + (f", {bad} with bad input (see their errors)" if bad else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
