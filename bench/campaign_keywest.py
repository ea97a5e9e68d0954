#!/usr/bin/python3
"""The Key West campaign, measured: every charted point of maps/keywest.json's window of the cell
tests/data/enc/US5FL4DR.000 as the target, alpha in 2:8:2, on 1 and 2 workers of an embedded
LocalCluster (fresh stores). Checks that campaign.json is the same bytes, and prints the wall
times, the speed-up, the time inside the tasks, and `revisit plan` alone on a sample of the
tasks' maps (the per-task overhead of the campaign against the executable).

    PYTHONPATH=build/python nice -n 19 /usr/bin/python3 bench/campaign_keywest.py build/revisit OUT
"""
import json
import os
import statistics
import subprocess
import sys
import time

import revisit
from revisit import campaigns

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CELL = os.path.join(ROOT, "tests/data/enc/US5FL4DR.000")
WINDOW = [-81.814640, 24.542070, -81.785025, 24.569151]
START = [-81.814506, 24.5671287]


def main() -> int:
    exe, out = sys.argv[1], sys.argv[2]
    os.makedirs(out, exist_ok=True)
    walls = {}
    for w in (1, 2):
        folder = os.path.join(out, f"workers{w}")
        t = time.monotonic()
        revisit.campaign(cell=CELL, window=WINDOW, start_lonlat=START, start_radius_m=1,
                                 position_error_m=0, alpha_deg="2:8:2", workers=w, out=folder,
                                 store=os.path.join(folder, "store"), quiet=True)
        walls[w] = time.monotonic() - t
        print(f"{w} worker(s): {walls[w]:.1f} s wall", file=sys.stderr)
    same = all(open(os.path.join(out, "workers1", n), "rb").read() == open(os.path.join(out, "workers2", n), "rb").read()
               for n in ("campaign.json", "campaign.csv", "campaign.geojson"))
    records = [json.load(open(os.path.join(out, "workers1", "store", f)))
               for f in sorted(os.listdir(os.path.join(out, "workers1", "store")))]
    n = len(records)
    task_s = sum(r["seconds"] for r in records)
    # `revisit plan` alone on every 17th task (one thread, as the tasks), its map written out.
    imported = revisit.import_chart(CELL, window=WINDOW, start_lonlat=START, start_radius_m=1, position_error_m=0)
    base = imported["map"]
    sample = [r for i, r in enumerate(sorted(records, key=lambda r: r["key"])) if i % 17 == 0]
    cli, inside = [], []
    for r in sample:
        target, _, _, alpha = r["key"].split("|")
        d = campaigns.task_map(base, target, float(alpha.split("=")[1]), None)
        path = os.path.join(out, "task-map.json")
        with open(path, "w") as f:
            json.dump(d, f)
        t = time.monotonic()
        subprocess.run([exe, "plan", path, "--threads", "1", "--quiet", "--out", os.path.join(out, "task-plan")],
                       check=False, capture_output=True)
        cli.append(time.monotonic() - t)
        inside.append(r["seconds"])
    summary = {
        "tasks": n, "targets": len(imported["points"]), "same_campaign_json": same,
        "wall_s": {str(k): round(v, 1) for k, v in walls.items()},
        "speed_up": round(walls[1] / walls[2], 2),
        "task_s_total": round(task_s, 1), "task_s_mean": round(task_s / n, 3),
        "overhead_per_task_1_worker_s": round((walls[1] - task_s) / n, 3),
        "overhead_per_task_2_workers_s": round((2 * walls[2] - task_s) / n, 3),
        "sample": len(sample), "revisit_plan_alone_mean_s": round(statistics.mean(cli), 3),
        "same_tasks_inside_campaign_mean_s": round(statistics.mean(inside), 3),
        "found": sum(r["status"] == "found" for r in records),
    }
    print(json.dumps(summary, indent=1))
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
