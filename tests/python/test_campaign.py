"""Campaigns on Dask (revisit.campaigns, `revisit campaign`): the same campaign.json on 1 and 2
workers, a worker of a real scheduler killed in the middle, bad input reported per target,
an interrupted campaign resumed from its store; and revisit.import_chart against the
executable's import-chart."""
import json
import os
import signal
import subprocess
import sys
import threading
import time

import pytest

import revisit
from revisit import campaigns

# Four targets of maps/default.json, two compass errors: 8 tasks of about a second.
TARGETS = ["L3", "L7", "L12", "T"]
ALPHAS = "2,5"


def default_map(source):
    return str(source / "maps" / "default.json")


def outputs(folder):
    return {n: (folder / n).read_text() for n in ("campaign.json", "campaign.csv", "campaign.geojson")}


def run(source, out, **options):
    options.setdefault("targets", TARGETS)
    options.setdefault("alpha_deg", ALPHAS)
    return revisit.campaign(default_map(source), out=out, quiet=True, **options)


def test_sweep_syntax():
    assert campaigns.parse_numbers("1:10:1", "--alpha-deg") == [float(v) for v in range(1, 11)]
    assert campaigns.parse_numbers("2:8:2", "--alpha-deg") == [2.0, 4.0, 6.0, 8.0]
    assert campaigns.parse_numbers("0.1:0.3:0.1", "--alpha-deg") == [0.1, 0.2, 0.3]
    assert campaigns.parse_numbers("5,2,5", "--alpha-deg") == [2.0, 5.0]
    assert campaigns.parse_methods("2,1") == [1, 2]
    for bad in ("1:10", "a", "10:1:1", "1:2:0", "nan"):
        with pytest.raises(campaigns.CampaignError, match="--alpha-deg"):
            campaigns.parse_numbers(bad, "--alpha-deg")
    with pytest.raises(campaigns.CampaignError, match="--method 3"):
        campaigns.parse_methods("3")


@pytest.mark.slow  # a Dask cluster each, 15 s on 2 cores: the full suite runs it
def test_one_and_two_workers_write_the_same_campaign(source, tmp_path):
    one = run(source, tmp_path / "one", workers=1)
    two = run(source, tmp_path / "two", workers=2)
    assert one == two
    assert outputs(tmp_path / "one") == outputs(tmp_path / "two")
    table = json.loads((tmp_path / "one" / "campaign.json").read_text())
    assert [t["id"] for t in table["targets"]] == sorted(TARGETS)
    assert table["revisit_version"] == revisit.__version__
    assert table["parameters"]["alpha_deg"] == [2.0, 5.0]
    for t in table["targets"]:
        assert [r["alpha_deg"] for r in t["results"]] == [2.0, 5.0]
        for r in t["results"]:
            assert r["status"] in ("found", "no_plan")
            assert (r["cost_m"] is not None) == (r["status"] == "found")
            assert (r["no_plan_reason"] is not None) == (r["status"] == "no_plan")
    # The map's own target at its own alpha (5) is the plan of `revisit plan maps/default.json`.
    t = next(t for t in table["targets"] if t["id"] == "T")
    p = revisit.plan(revisit.load_map(default_map(source)), threads=1)
    assert t["results"][1]["status"] == p.status and t["results"][1]["cost_m"] == p.cost_m
    assert t["results"][1]["legs"] == len(p.legs)
    csv_rows = (tmp_path / "one" / "campaign.csv").read_text().splitlines()
    assert len(csv_rows) == 1 + len(TARGETS) * 2


def test_a_bad_target_is_reported_and_the_others_go_on(source, tmp_path):
    table = run(source, tmp_path / "c", targets=["L3", "NOPE", "T"], alpha_deg="5", workers=1)
    by_id = {t["id"]: t for t in table["targets"]}
    bad = by_id["NOPE"]["results"][0]
    assert bad["status"] == "bad_input"
    assert "target NOPE: no landmark of the map has this id" in bad["error"]
    assert by_id["NOPE"]["errors"] == [bad["error"]] and by_id["NOPE"]["largest_alpha_deg"] is None
    for good in ("L3", "T"):
        assert by_id[good]["results"][0]["status"] in ("found", "no_plan")
    geo = json.loads((tmp_path / "c" / "campaign.geojson").read_text())
    assert [f["properties"]["id"] for f in geo["features"]] == ["L3", "T"]  # NOPE has no position


@pytest.mark.slow  # a Dask cluster each, 15 s on 2 cores: the full suite runs it
def test_an_interrupted_campaign_resumes_from_its_store(source, tmp_path):
    store = tmp_path / "store"
    part = run(source, tmp_path / "c", store=str(store), workers=1, max_tasks=3)
    assert part == {"interrupted": True, "done": 3, "total": 8}
    assert len(list(store.glob("*.json"))) == 3
    assert not (tmp_path / "c" / "campaign.json").exists()  # nothing half-written
    first = {p.name: p.read_text() for p in store.glob("*.json")}
    resumed = run(source, tmp_path / "c", store=str(store), workers=2)
    # The three stored results were not computed again.
    assert {p.name: p.read_text() for p in store.glob("*.json") if p.name in first} == first
    assert len(list(store.glob("*.json"))) == 8
    fresh = run(source, tmp_path / "fresh", workers=1)
    assert resumed == fresh
    assert outputs(tmp_path / "c") == outputs(tmp_path / "fresh")


def test_bad_options_exit_2_naming_the_fix(revisit_exe, source, tmp_path):
    r = subprocess.run([revisit_exe, "campaign", "--map", default_map(source), "--alpha-deg", "1:10",
                        "--out", str(tmp_path / "c")], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert "--alpha-deg 1:10" in r.stderr and "START:STOP:STEP" in r.stderr
    r = subprocess.run([revisit_exe, "campaign", "--map", str(tmp_path / "missing.json"), "--out",
                        str(tmp_path / "c")], capture_output=True, text=True)
    assert r.returncode == 2 and "missing.json" in r.stderr, r.stderr
    r = subprocess.run([revisit_exe, "campaign", "--map", default_map(source), "--sonar", "nosuch.json",
                        "--out", str(tmp_path / "c")], capture_output=True, text=True)
    assert r.returncode == 2 and "--sonar nosuch.json" in r.stderr, r.stderr
    assert not (tmp_path / "c" / "campaign.json").exists()
    r = subprocess.run([revisit_exe, "campaign", "--help"], capture_output=True, text=True)
    assert r.returncode == 0 and "--alpha-deg" in r.stdout and "--scheduler" in r.stdout


@pytest.mark.slow  # a Dask cluster each, 15 s on 2 cores: the full suite runs it
def test_the_command_line_campaign_is_the_python_one(revisit_exe, source, tmp_path):
    r = subprocess.run([revisit_exe, "campaign", "--map", default_map(source), "--targets", ",".join(TARGETS),
                        "--alpha-deg", ALPHAS, "--workers", "1", "--quiet", "--out", str(tmp_path / "cli")],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert "wrote" in r.stdout
    run(source, tmp_path / "py", workers=1)
    assert outputs(tmp_path / "cli") == outputs(tmp_path / "py")


KEY_WEST = ["tests/data/enc/US5FL4DR.000"]
WINDOW = [-81.814640, 24.542070, -81.785025, 24.569151]
START = [-81.814506, 24.5671287]


def test_import_chart_is_the_executable_s(cli, source, tmp_path):
    out = tmp_path / "kw.json"
    r = cli("import-chart", *KEY_WEST, "--window", *WINDOW, "--target", "WRECKS_02261104C63D1CCC",
            "--start-lonlat", *START, "--start-radius-m", 1, "--name", "keywest", "--position-error-m", 0,
            "--out", out)
    m = revisit.import_chart(source / KEY_WEST[0], window=WINDOW, target="WRECKS_02261104C63D1CCC",
                             start_lonlat=START, start_radius_m=1, name="keywest", position_error_m=0)
    assert m["json"] == out.read_text()
    assert r.stderr.splitlines() == m["report"]
    assert "WRECKS_02261104C63D1CCC" in m["points"] and m["points"] == sorted(m["points"])
    assert revisit.load_map(m["map"]).target_ids == ["WRECKS_02261104C63D1CCC"]
    # Without a target: the first point by id; bad input names the cell and the fix.
    first = revisit.import_chart(source / KEY_WEST[0], window=WINDOW, start_lonlat=START, position_error_m=0)
    assert first["map"]["target"]["id"] == first["points"][0]
    with pytest.raises(revisit.BadInput, match="no known position error"):
        revisit.import_chart(source / KEY_WEST[0], window=WINDOW, start_lonlat=START)


def test_to_wgs84_inverts_the_map_reader(source):
    m = revisit.load_map(str(source / "maps" / "keywest.json"))
    d = json.loads((source / "maps" / "keywest.json").read_text())
    lm = next(x for x in m.landmarks if x["id"] == d["landmarks"][0]["id"])
    lon, lat = revisit._revisit.to_wgs84(m, [lm["shape"][0]])[0]
    assert abs(lon - d["landmarks"][0]["lonlat"][0]) < 1e-9 and abs(lat - d["landmarks"][0]["lonlat"][1]) < 1e-9
    with pytest.raises(revisit.BadInput, match="origin"):
        revisit._revisit.to_wgs84(revisit.load_map(default_map(source)), [(0.0, 0.0)])


# ---- a real scheduler and two workers on the loopback interface, one killed --------------

def _start(args, env, log):
    return subprocess.Popen([sys.executable, "-m", *args], env=env, stdout=log, stderr=subprocess.STDOUT,
                            start_new_session=True)


@pytest.mark.slow
def test_a_campaign_survives_a_killed_worker(source, tmp_path):
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([os.path.dirname(os.path.dirname(revisit.__file__)),
                                         env.get("PYTHONPATH", "")])
    sched_file = tmp_path / "scheduler.json"
    log = open(tmp_path / "dask.log", "w")
    procs = []
    try:
        procs.append(_start(["distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port", "0",
                             "--no-dashboard", "--scheduler-file", str(sched_file)], env, log))
        for _ in range(100):
            if sched_file.exists() and sched_file.stat().st_size > 0:
                break
            time.sleep(0.1)
        address = json.loads(sched_file.read_text())["address"]
        assert address.startswith("tcp://127.0.0.1:")
        for name in ("w1", "w2"):
            procs.append(_start(["distributed.cli.dask_worker", address, "--nthreads", "1", "--no-nanny",
                                 "--name", name, "--no-dashboard", "--host", "127.0.0.1"], env, log))
        from dask.distributed import Client
        with Client(address, timeout="30s") as c:
            c.wait_for_workers(2, timeout=60)
        store = tmp_path / "store"
        result = {}
        t = threading.Thread(target=lambda: result.update(
            table=run(source, tmp_path / "killed", scheduler=address, store=str(store),
                      alpha_deg="2,3,5")))
        t.start()
        # Mid-way: once the worker to be killed has a result in (waiting for any two results
        # let the other worker deliver both, and the killed one was then never seen working),
        # it dies (SIGKILL: no goodbye).
        def pids_in_store():
            pids = set()
            for p in store.glob("*.json"):
                try:
                    pids.add(json.loads(p.read_text())["worker_pid"])
                except (OSError, ValueError, KeyError):
                    pass  # being written
            return pids
        deadline = time.monotonic() + 120
        while procs[1].pid not in pids_in_store() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert len(list(store.glob("*.json"))) < 12, "the campaign ended before the kill"
        os.killpg(procs[1].pid, signal.SIGKILL)
        procs[1].wait()
        t.join(timeout=300)
        assert not t.is_alive() and "table" in result
    finally:
        for p in procs:
            if p.poll() is None:
                os.killpg(p.pid, signal.SIGTERM)
        for p in procs:
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
        log.close()
    # Both workers worked (the killed one before its death), and every task has one result.
    pids = {json.loads(p.read_text())["worker_pid"] for p in store.glob("*.json")}
    assert {procs[1].pid, procs[2].pid} <= pids
    assert len(list(store.glob("*.json"))) == 12
    one = run(source, tmp_path / "one", workers=1, alpha_deg="2,3,5")
    assert result["table"] == one
    assert outputs(tmp_path / "killed") == outputs(tmp_path / "one")


@pytest.mark.slow
def test_the_campaign_page_opens_in_chromium(source, tmp_path):
    import shutil
    if not revisit.viewer_available() or not shutil.which("node") or not os.path.exists("/usr/bin/chromium"):
        pytest.skip("no viewer, Node.js or Chromium")
    ids = ["WRECKS_02261104C63D1CCC", "WRECKS_02260AE8EB411CCC", "UWTROC_02263789D94F1CCC"]
    revisit.campaign(str(source / "maps" / "keywest.json"), targets=ids, alpha_deg="3,5", workers=1,
                     out=tmp_path / "c", quiet=True)
    r = subprocess.run(["node", str(source / "tests" / "viewer" / "test_campaign_page.js"), "--page",
                        str(tmp_path / "c" / "campaign.html"), "--source", str(source), "--png",
                        str(tmp_path / "campaign.png")], capture_output=True, text=True)
    if r.returncode == 77:
        pytest.skip(r.stdout)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "3 targets drawn" in r.stdout


@pytest.mark.slow
def test_a_whole_cell_campaign_finishes_and_its_page_opens(source, tmp_path):
    # Every charted point of US5FL4DQ as the target in turn, alpha in 2:8:2, on two workers,
    # through the executable as a user runs it; then campaign.html in Chromium.
    import shutil
    out = tmp_path / "dq"
    r = subprocess.run([os.environ.get("REVISIT_EXE", "revisit"), "campaign", "--cell",
                        str(source / "tests" / "data" / "enc" / "US5FL4DQ.000"), "--start-lonlat", "-81.8270",
                        "24.5900", "--position-error-m", "3", "--alpha-deg", "2:8:2", "--workers", "2",
                        "--time-limit-s", "120", "--out", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    table = json.loads((out / "campaign.json").read_text())
    assert len(table["targets"]) == 40
    assert all(len(t["results"]) == 4 for t in table["targets"])
    assert all(res["status"] in ("found", "no_plan") for t in table["targets"] for res in t["results"])
    # A log gets whole lines, not a bar of carriage returns.
    assert "\r" not in r.stderr and "campaign: 160 of 160 tasks" in r.stderr
    if not revisit.viewer_available() or not shutil.which("node") or not os.path.exists("/usr/bin/chromium"):
        pytest.skip("no viewer, Node.js or Chromium")
    page = subprocess.run(["node", str(source / "tests" / "viewer" / "test_campaign_page.js"), "--page",
                           str(out / "campaign.html"), "--source", str(source), "--png",
                           str(tmp_path / "dq.png")], capture_output=True, text=True)
    if page.returncode == 77:
        pytest.skip(page.stdout)
    assert page.returncode == 0, page.stdout + page.stderr
    assert "40 targets drawn" in page.stdout
