// One leg of a plan (DESIGN.md §2.5–§2.6, paper §IV-C, IV-D-1): from a departure landmark
// (or the start) at a commanded heading, every trajectory is certain to detect the goal
// landmark before any other. BACKF = ⋂_j G_j over the cells of the heading cone, departure
// sets for both methods, and the link set D = Dep ∩ BACKF — computed two ways: leg_link, the
// link alone, as the planner needs it (and fast); leg_layers, every intermediate set of the
// leg, for figures and the cross-check.
#pragma once

#include <array>
#include <optional>
#include <vector>

#include "revisit/core/kernel.h"
#include "revisit/motion/scene.h"

namespace revisit::motion {

/// What to compute for one leg.
struct LegQuery {
  std::optional<int> from;  ///< departure landmark; nothing = the start
  int to = 0;               ///< goal landmark
  long cell = 0;            ///< the commanded heading of this grid cell (HeadingGrid::commanded_deg)
  DepartureMethod method = DepartureMethod::SeeWhileLeaving;
  double relocation_error_m = 0;  ///< D = Dep ∩ (BACKF ⊖ disk(r))
  /// From the start only: BACKF over this box (xmin, ymin, xmax, ymax) instead of around the
  /// map's start — where a launch point may be (Bounds::launch_box).
  std::optional<Box> launch_box;
};

/// The link of a leg. Guarantees come from `backf` and `departure` (inner sets).
struct LegLink {
  InnerSet backf;                        ///< from the start: ⋂_j G_j around the start set; else empty
  InnerSet departure;                    ///< the link set (Dep ∩ BACKF) ⊖ margin; empty when no link
  std::vector<int> forbidden_landmarks;  ///< indices of the landmarks taken as forbidden
  bool start_inside = false;             ///< from = start: the start set ⊕ margin lies in BACKF
};

/// Every set of a leg, for figures: `backf` is ⋂_j G_j over the whole leg box.
struct LegLayers : LegLink {
  InnerSet dep;        ///< Dep alone (method 1: ⋂_j P_in; method 2: A2D_in)
  InnerSet back;       ///< ⋂_j BACK(goal) without forbidden areas
  OuterSet wback;      ///< ⋃_j WBACK(O_front_j): what the forbidden areas remove
  OuterSet forbidden;  ///< ⋃_j O_out_j used
};

/// The link of a leg, computed inside the departure set (or around the start) only; stops
/// early once D is empty. `area_to_beat` (from a landmark): only a departure set larger than
/// this is wanted (the search for the largest link); once it is certainly no larger, the
/// departure comes back empty.
LegLink leg_link(const Scene& scene, const LegQuery& query, const std::optional<FT>& area_to_beat = {});

/// G_j of a first leg into `to` over a launch box (Bounds::launch_box) for one course cell:
/// the box within BACK_j, less the starts in a forbidden area of cell j and the weak
/// backprojections of those in front of the goal. The BACKF of a first leg over that box (what
/// leg_link computes with `launch_box`) is the intersection of the G_j of its cone's cells,
/// so one G_j serves every commanded heading whose cone holds the cell. Inner.
InnerSet launch_cell_link(const Scene& scene, int to, const CourseCell& cell, const Box& launch_box);

/// From the map's start: true if its point lies in the starts-seen set O ⊕ Q (Q the margin
/// square) of a forbidden landmark over a cell of the cone — seen at t = 0, so the start guard
/// cannot lie in BACKF and the leg has no link. One exact point location per (landmark, cell):
/// leg_link asks it before any overlay.
bool start_sees_a_forbidden_landmark(const Scene& scene, const LegQuery& query);

/// Every set of a leg within its whole leg box (slower): the same link, and the layers.
LegLayers leg_layers(const Scene& scene, const LegQuery& query);

}  // namespace revisit::motion
