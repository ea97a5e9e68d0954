"""The Python module revisit against the executable and against its own promises: the same
plan.json bytes, typed errors, the time limit, progress, the GIL released, Ctrl-C."""
import _thread
import json
import os
import threading
import time

import pytest

import revisit


def plan_in(source, name, **options):
    # The map as the CLI is given it (a path relative to the sources): plan.json names it.
    cwd = os.getcwd()
    os.chdir(source)
    try:
        return revisit.plan(revisit.load_map(f"maps/{name}.json"), **options)
    finally:
        os.chdir(cwd)


def cli_plan_json(cli, source, tmp_path, name, *flags):
    out = tmp_path / name
    cli("plan", f"maps/{name}.json", "--out", out, "--quiet", *flags)
    return (out / "plan.json").read_text()


def test_default_plan_is_the_cli_plan_byte_for_byte(cli, source, tmp_path):
    p = plan_in(source, "default")
    assert p.status == "found" and p.no_plan_reason is None
    assert p.to_json() == cli_plan_json(cli, source, tmp_path, "default")
    assert len(p.legs) > 1 and p.legs[0].from_id == "start" and p.legs[-1].to_id == "T"


@pytest.mark.slow
@pytest.mark.parametrize("name", ["keywest", "keywest-imaging"])
def test_key_west_plans_are_the_cli_plans_byte_for_byte(cli, source, tmp_path, name):
    assert plan_in(source, name).to_json() == cli_plan_json(cli, source, tmp_path, name)


def test_legs_chain_and_carry_their_sets(source):
    p = plan_in(source, "default")
    doc = json.loads(p.to_json())
    for k, leg in enumerate(p.legs):
        assert leg.heading_deg == pytest.approx(doc["legs"][k]["heading_deg"])
        assert leg.duration_s[0] <= leg.duration_s[1]
        assert leg.timeout_region["type"] == "MultiPolygon" and leg.timeout_region["coordinates"]
        if k > 0:
            assert leg.from_id == p.legs[k - 1].to_id
            assert leg.departure_point is not None and leg.clearance_m > 0
            shape = leg.departure_shape
            # Inner: the written polygons lie inside the exact set, so their area is at most
            # its area, and the departure point's clearance disk lies in them.
            assert shape.area <= leg.departure_area_m2 * (1 + 1e-9)
            assert shape.area >= 0.9 * leg.departure_area_m2
            from shapely.geometry import Point
            assert shape.contains(Point(leg.departure_point))
        else:
            assert leg.departure_point is None


def test_map_from_a_dict_plans_like_the_file(source):
    doc = json.loads((source / "maps/default.json").read_text())
    m = revisit.load_map(doc)
    assert m.source == "<dict>" and "T" in m.target_ids
    p = revisit.plan(m, map_file="maps/default.json")
    assert p.to_json() == plan_in(source, "default").to_json()


def test_bad_input_is_badinput_naming_the_file_and_the_fix(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"name": "x"')
    with pytest.raises(revisit.BadInput) as e:
        revisit.load_map(bad)
    assert str(bad) in str(e.value)
    with pytest.raises(revisit.BadInput):
        revisit.load_map(tmp_path / "missing.json")
    with pytest.raises(TypeError):
        revisit.load_map(42)


def test_bad_options_name_the_parameter(source):
    m = revisit.load_map(source / "maps/default.json")
    with pytest.raises(revisit.BadInput, match=r"^method: must be 1"):
        revisit.plan(m, method=3)
    with pytest.raises(revisit.BadInput, match=r"^heading_cell_deg: "):
        revisit.plan(m, heading_cell_deg=7)
    with pytest.raises(revisit.BadInput, match=r"^time_limit_s: "):
        revisit.plan(m, time_limit_s=-1)
    assert issubclass(revisit.BadInput, ValueError)
    assert issubclass(revisit.InternalError, RuntimeError) and not issubclass(revisit.InternalError, revisit.BadInput)


def test_the_time_limit_stops_the_call(source):
    m = revisit.load_map(source / "maps/default.json")
    with pytest.raises(revisit.Stopped, match="time limit of 0.001 s"):
        revisit.plan(m, heading_cell_deg=1, full_graph=True, time_limit_s=0.001)
    # The limit was the call's, not the process's: the next call runs to its end.
    assert revisit.plan(m).status == "found"


def test_progress_is_delivered_on_the_calling_thread(source):
    m = revisit.load_map(source / "maps/default.json")
    seen = []
    me = threading.get_ident()
    revisit.plan(m, full_graph=True, progress=lambda p: seen.append((p, threading.get_ident())))
    assert seen, "no progress reported"
    assert all(t == me for _, t in seen)
    assert all(p.stage == "edges" and 0 <= p.found <= p.done <= p.total for p, _ in seen)
    assert [p.done for p, _ in seen] == sorted(p.done for p, _ in seen)


def test_an_exception_in_the_callback_stops_the_call(source):
    m = revisit.load_map(source / "maps/default.json")

    def fail(_):
        raise ZeroDivisionError("from the callback")
    with pytest.raises(ZeroDivisionError):
        revisit.plan(m, full_graph=True, progress=fail)


def test_other_python_threads_run_during_a_plan(source):
    m = revisit.load_map(source / "maps/default.json")
    ticks = 0
    running = True

    def count():
        nonlocal ticks
        while running:
            ticks += 1
            time.sleep(0.001)
    t = threading.Thread(target=count)
    t.start()
    try:
        before = ticks
        p = revisit.plan(m, full_graph=True, threads=1)
        during = ticks - before
    finally:
        running = False
        t.join()
    # With the GIL held for the whole plan the counter would stand still.
    assert p.seconds > 0.1 and during > 10


def test_ctrl_c_raises_keyboardinterrupt_and_stops_the_work(source):
    m = revisit.load_map(source / "maps/default.json")
    timer = threading.Timer(0.3, _thread.interrupt_main)
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        revisit.plan(m, heading_cell_deg=1, full_graph=True)
    timer.join()
    assert revisit.plan(m).status == "found"


def test_write_is_the_cli_folder(cli, source, tmp_path):
    p = plan_in(source, "default")
    written = p.write(tmp_path / "py")
    assert written[0].endswith("plan.json")
    out = tmp_path / "cli"
    cli("plan", "maps/default.json", "--out", out, "--quiet")
    for name in ("plan.json", "layers.local.geojson", "plan.svg"):
        assert (tmp_path / "py" / name).read_bytes() == (out / name).read_bytes(), name
    assert p.layers["type"] == "FeatureCollection"


def test_no_plan_is_a_status_with_a_reason(source):
    doc = json.loads((source / "maps/default.json").read_text())
    doc["target"]["point"] = [400, -300]  # far from every landmark
    p = revisit.plan(revisit.load_map(doc))
    assert p.status == "no_plan" and p.legs == []
    assert p.no_plan_reason.startswith("the target T is out of reach")


def test_regmap_and_backproject(source):
    m = revisit.load_map(source / "maps/default.json")
    r = revisit.regmap(m, "L1", 180)
    inner, outer = r["slice"]["inner_area_m2"], r["slice"]["outer_area_m2"]
    assert 0 < inner <= outer
    from shapely.geometry import shape
    assert shape(r["slice"]["inner"]).area <= inner * (1 + 1e-9)
    assert shape(r["slice"]["outer"]).area >= outer * (1 - 1e-9)
    p = plan_in(source, "default")
    leg = p.legs[1]
    b = revisit.backproject(m, leg.to_id, leg.heading_deg, from_=leg.from_id)
    assert b["heading_deg"] == pytest.approx(leg.heading_deg)
    assert b["departure_area_m2"] == pytest.approx(leg.departure_area_m2, rel=1e-9)


@pytest.mark.slow
def test_launch_is_the_cli_launch(cli, source, tmp_path):
    m = revisit.load_map(source / "maps/default.json")
    launch = revisit.launch(m, threads=2)
    assert launch.area_m2 > 0 and launch.landmarks and launch.shape.area <= launch.area_m2 * (1 + 1e-9)
    launch.write(tmp_path / "py")
    cli("launch", "maps/default.json", "--out", tmp_path / "cli", "--quiet", "--threads", "2")
    for name in ("launch.local.geojson", "launch.svg"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes(), name


def test_simulate_and_export(cli, source, tmp_path):
    p = plan_in(source, "default")
    m = p.map
    s = revisit.simulate(m, p, samples=200)
    assert s["failures"] == 0 and len(s["legs"]) == len(p.legs)
    d = revisit.simulate_dives(m, p, dives=100)
    assert d["dives"] == 100 and d["failed"] == 0
    plan_dir = tmp_path / "plan"
    plan_dir.mkdir()
    (plan_dir / "plan.json").write_text(p.to_json())
    cli("export", plan_dir / "plan.json", "--format", "moos-ivp", "--map", "maps/default.json", "--out", tmp_path / "mission")
    files = revisit.export(m, p, plan_source=str(plan_dir / "plan.json"))
    assert set(files) == {f.name for f in (tmp_path / "mission").iterdir()}
    for name, text in files.items():
        assert (tmp_path / "mission" / name).read_text() == text, name


def test_version_is_the_executables(cli):
    assert cli("--version").stdout.strip().endswith(revisit.__version__)
