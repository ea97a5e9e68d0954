"""A study in Python: plan Key West, plot the departure sets, the legs and the timeout
regions with matplotlib, save a PNG, and fly the plan in simulation.

    PYTHONPATH=build/python /usr/bin/python3 examples/notebook.py [OUT.png]

(README, "Use it from Python"; ctest python_example runs it.)"""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
from matplotlib.patches import Circle

import revisit

root = pathlib.Path(__file__).resolve().parents[1]
out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else root / "viz/figures/python-keywest.png"

m = revisit.load_map(root / "maps/keywest.json")
plan = revisit.plan(m, progress=lambda p: print(f"\r{p.done} edges evaluated", end="", file=sys.stderr))
print(file=sys.stderr)
print(plan)
if plan.status != "found":
    sys.exit(f"no plan: {plan.no_plan_reason}")

fig, ax = plt.subplots(figsize=(8, 8))
for lm in m.landmarks:
    xs, ys = zip(*lm["shape"])
    ax.plot(xs, ys, "o" if len(xs) == 1 else "-", ms=3, color="#d62728" if lm["target"] else "#2ca02c")


def fill(shape, **style):
    for poly in getattr(shape, "geoms", [shape]):
        ax.fill(*poly.exterior.xy, **style)


for leg in plan.legs:
    fill(leg.timeout_shape, fc="#1f77b4", alpha=0.08, ec="#1f77b4", lw=0.5)
    if leg.departure_point is not None:
        fill(leg.departure_shape, fc="#2ca02c", alpha=0.5, ec="#1a661a", lw=0.8)
        ax.add_patch(Circle(leg.departure_point, leg.clearance_m, fill=False, ec="#d400d4", lw=0.8))
centres = {lm["id"]: tuple(sum(c) / len(lm["shape"]) for c in zip(*lm["shape"])) for lm in m.landmarks}
centres["start"] = m.start[0]
# Each leg from where it starts (the start, or its departure point after the relocation) to
# its goal.
for leg in plan.legs:
    (x0, y0) = leg.departure_point or centres["start"]
    (x1, y1) = centres[leg.to_id]
    ax.annotate("", (x1, y1), (x0, y0), arrowprops=dict(arrowstyle="->", color="#d62728", lw=1.8))
ax.plot(*centres["start"], "^", color="#1f5fbf", ms=9)
# Framed on the plan: its timeout regions hold every position the legs may reach.
xmin, ymin = xmax, ymax = centres["start"]
for leg in plan.legs:
    b = leg.timeout_shape.bounds
    xmin, ymin, xmax, ymax = min(xmin, b[0]), min(ymin, b[1]), max(xmax, b[2]), max(ymax, b[3])
ax.set_xlim(xmin - 10, xmax + 10)
ax.set_ylim(ymin - 10, ymax + 10)
for leg in plan.legs:
    ax.annotate(leg.to_id, centres[leg.to_id], textcoords="offset points", xytext=(4, 4), fontsize=8)
ax.set_aspect("equal")
ax.set_xlabel("east (m)")
ax.set_ylabel("north (m)")
ax.set_title(f"Key West from Python: {len(plan.legs)} legs, {plan.cost_m:.0f} m\n"
             "departure sets (green), clearance disks (magenta), timeout regions (blue)")
fig.tight_layout()
fig.savefig(out, dpi=110, bbox_inches="tight")
print(f"wrote {out}")

dives = revisit.simulate_dives(m, plan, dives=200)
print(f"{dives['dives']} whole dives, {dives['failed']} failed")
if dives["failed"]:
    sys.exit("a certified plan failed in simulation: a bug")
