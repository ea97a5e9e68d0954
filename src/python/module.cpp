// revisit._revisit — the Python binding of the front door (revisit/revisit.h) and nothing
// else: the package revisit (src/python/revisit/__init__.py) gives it its Python shape.
//
// Long calls run on a thread of their own while the calling thread waits with the GIL
// released: other Python threads keep running, the calling thread delivers the progress
// callbacks, and Ctrl-C (checked every 0.1 s) raises the call's stop flag, waits for the work
// to stop and raises KeyboardInterrupt. Nothing is written by these calls: files are written
// only by write_plan / write_launch, atomically.
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "revisit/revisit.h"

namespace py = pybind11;
using namespace revisit;

namespace {

/// A GeoJSON-like MultiPolygon: closed rings, the outer ring counter-clockwise.
py::dict multipolygon(const PlainPolygonSet& set) {
  py::list polygons;
  for (const PlainPolygon& p : set) {
    py::list rings;
    auto ring = [](const std::vector<Vec2>& r) {
      py::list points;
      for (const Vec2& v : r) points.append(py::make_tuple(v.x, v.y));
      if (!r.empty()) points.append(py::make_tuple(r.front().x, r.front().y));
      return points;
    };
    rings.append(ring(p.outer));
    for (const auto& h : p.holes) rings.append(ring(h));
    polygons.append(rings);
  }
  py::dict d;
  d["type"] = "MultiPolygon";
  d["coordinates"] = polygons;
  return d;
}

py::dict leg_dict(const Map& map, const PlanLeg& leg) {
  py::dict d;
  d["from"] = io::plan::node_name(map, leg.from);
  d["to"] = io::plan::node_name(map, leg.to);
  d["heading_deg"] = leg.heading_deg;
  d["departure"] = multipolygon(leg.departure);
  d["start_point"] = leg.start_point ? py::object(py::make_tuple(leg.start_point->x, leg.start_point->y))
                                     : py::object(py::none());
  if (leg.relocation) {
    d["departure_point"] = py::make_tuple(leg.relocation->point.x, leg.relocation->point.y);
    d["clearance_m"] = leg.relocation->clearance_m;
  } else {
    d["departure_point"] = py::none();
    d["clearance_m"] = py::none();
  }
  d["departure_area_m2"] = leg.departure_area_m2;
  d["distance_m"] = py::make_tuple(leg.distance_m[0], leg.distance_m[1]);
  d["duration_s"] = py::make_tuple(leg.duration_s[0], leg.duration_s[1]);
  d["timeout_region"] = multipolygon(leg.timeout_region);
  d["miss_robust"] = leg.miss_robust.value_or(false);
  d["miss_risk"] = leg.miss_risk;
  py::list recovery;
  for (const PlanLeg& r : leg.recovery) recovery.append(leg_dict(map, r));
  d["recovery"] = recovery;
  d["no_recovery"] = leg.no_recovery;
  return d;
}

/// Runs `work(control)` on a thread of its own (see the file comment). `progress`: a Python
/// callable taking a dict, or None.
template <class Result, class Work>
Result interruptible(Control control, const py::object& progress, Work work) {
  struct Channel {
    std::mutex mutex;
    std::condition_variable changed;
    std::deque<Progress> pending;
    bool done = false;
  };
  auto channel = std::make_shared<Channel>();
  std::atomic<bool> stop{false};
  control.stop = &stop;
  if (!progress.is_none())
    control.progress = [channel](const Progress& p) {
      std::lock_guard<std::mutex> lock(channel->mutex);
      channel->pending.push_back(p);
      channel->changed.notify_all();
    };
  std::optional<Result> result;
  std::exception_ptr failure;
  std::thread worker([&] {
    try {
      result.emplace(work(control));
    } catch (...) {
      failure = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(channel->mutex);
    channel->done = true;
    channel->changed.notify_all();
  });
  std::optional<py::error_already_set> python_error;  // Ctrl-C, or the callback's exception
  for (bool done = false; !done;) {
    std::deque<Progress> batch;
    {
      py::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(channel->mutex);
      channel->changed.wait_for(lock, std::chrono::milliseconds(100),
                                [&] { return channel->done || !channel->pending.empty(); });
      batch.swap(channel->pending);
      done = channel->done;
    }
    if (python_error) continue;  // stopping: wait for the work to end
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      for (const Progress& p : batch) {
        py::dict d;
        d["stage"] = p.stage;
        d["done"] = p.done;
        d["found"] = p.found;
        d["total"] = p.total;
        d["seconds"] = p.seconds;
        progress(d);
      }
    } catch (py::error_already_set& e) {
      python_error.emplace(std::move(e));
      stop = true;
    }
  }
  {
    py::gil_scoped_release release;
    worker.join();
  }
  if (python_error) throw *python_error;
  if (failure) std::rethrow_exception(failure);
  return std::move(*result);
}

Control control_of(std::optional<double> time_limit_s) {
  Control c;
  c.time_limit_s = time_limit_s.value_or(0);
  return c;
}

/// The options plan and launch share (revisit plan's flags).
PlanRequest search_request(int method, double heading_cell_deg, int k, std::optional<double> tol_m,
                           double margin_m, int threads, double memory_mb, double relocation_error_m,
                           std::optional<double> current_mps, bool miss_robust) {
  PlanRequest r;
  r.method = method;
  r.heading_cell_deg = heading_cell_deg;
  r.k = k;
  r.tol_m = tol_m;
  r.margin_m = margin_m;
  r.threads = threads;
  r.memory_mb = memory_mb;
  r.relocation_error_m = relocation_error_m;
  r.current_mps = current_mps;
  r.miss_robust = miss_robust;
  return r;
}

/// `call(request)` interruptibly (see the file comment), the request with the call's control.
template <class Result, class Call>
Result run_search(const PlanRequest& request, std::optional<double> time_limit_s, const py::object& progress,
                  Call call) {
  return interruptible<Result>(control_of(time_limit_s), progress, [&](const Control& c) {
    PlanRequest with = request;
    with.control = c;
    return call(with);
  });
}

}  // namespace

PYBIND11_MODULE(_revisit, m) {
  m.doc() = "revisit's C++ front door (revisit/revisit.h); use the package revisit.";
  m.attr("__version__") = version();

  py::register_exception<Error>(m, "BadInput", PyExc_ValueError);
  py::register_exception<Stopped>(m, "Stopped", PyExc_RuntimeError);
  py::register_exception<InternalError>(m, "InternalError", PyExc_RuntimeError);

  py::class_<Map>(m, "Map", "A checked map (DESIGN.md §6), in local metres.")
      .def_readonly("name", &Map::name)
      .def_readonly("source", &Map::source)
      .def_property_readonly("landmark_ids",
                             [](const Map& map) {
                               std::vector<std::string> ids;
                               for (int i = 0; i < io::plan::landmark_count(map); ++i)
                                 ids.push_back(io::plan::landmark_at(map, i).id);
                               return ids;
                             })
      .def_property_readonly("target_ids",
                             [](const Map& map) {
                               std::vector<std::string> ids;
                               for (const Landmark& t : map.targets) ids.push_back(t.id);
                               return ids;
                             })
      .def_property_readonly("landmarks",
                             [](const Map& map) {
                               py::list out;
                               for (int i = 0; i < io::plan::landmark_count(map); ++i) {
                                 const Landmark& l = io::plan::landmark_at(map, i);
                                 py::list shape;
                                 for (const Vec2& v : l.shape) shape.append(py::make_tuple(v.x, v.y));
                                 py::dict d;
                                 d["id"] = l.id;
                                 d["shape"] = shape;
                                 d["position_error_m"] = l.position_error_m;
                                 d["target"] = i >= static_cast<int>(map.landmarks.size());
                                 out.append(d);
                               }
                               return out;
                             })
      .def_property_readonly("start", [](const Map& map) {
        py::list shape;
        for (const Vec2& v : map.start.shape) shape.append(py::make_tuple(v.x, v.y));
        return shape;
      });

  m.def("load_map", &load_map, py::arg("path"), py::call_guard<py::gil_scoped_release>());
  m.def("load_map_json", &load_map_json, py::arg("text"), py::arg("source") = "<json>",
        py::call_guard<py::gil_scoped_release>());

  py::class_<PlanResult>(m, "PlanResult")
      .def_property_readonly("found", &PlanResult::found)
      .def_property_readonly("no_plan_reason", &PlanResult::no_plan_reason)
      .def_readonly("json", &PlanResult::json)
      .def_readonly("layers", &PlanResult::layers)
      .def_readonly("layers_wgs84", &PlanResult::layers_wgs84)
      .def_readonly("svg", &PlanResult::svg)
      .def_readonly("seconds", &PlanResult::seconds)
      .def_readonly("warnings", &PlanResult::warnings)
      .def_property_readonly("cost_m", [](const PlanResult& r) { return r.file.cost_m; })
      .def_property_readonly("evaluated_edges", [](const PlanResult& r) { return r.file.evaluated_edges; })
      .def_property_readonly("candidate_edges", [](const PlanResult& r) { return r.file.candidate_edges; })
      .def("legs", [](const PlanResult& r, const Map& map) {
        py::list legs;
        for (const PlanLeg& leg : r.file.legs) legs.append(leg_dict(map, leg));
        return legs;
      });

  py::class_<LaunchResult>(m, "LaunchResult")
      .def_readonly("area_m2", &LaunchResult::area_m2)
      .def_readonly("reachable_landmarks", &LaunchResult::reachable_landmarks)
      .def_readonly("evaluated_edges", &LaunchResult::evaluated_edges)
      .def_readonly("layers", &LaunchResult::layers)
      .def_readonly("layers_wgs84", &LaunchResult::layers_wgs84)
      .def_readonly("svg", &LaunchResult::svg)
      .def_readonly("seconds", &LaunchResult::seconds)
      .def_readonly("warnings", &LaunchResult::warnings)
      .def_readonly("part_count", &LaunchResult::part_count)
      .def_property_readonly("region", [](const LaunchResult& r) { return multipolygon(r.region); })
      .def_property_readonly("landmarks",
                             [](const LaunchResult& r) {
                               py::list out;
                               for (const LaunchLandmark& l : r.landmarks) {
                                 py::dict d;
                                 d["landmark"] = l.id;
                                 d["headings_deg"] = l.headings_deg;
                                 d["cost_m"] = l.cost_m;
                                 d["area_m2"] = l.area_m2;
                                 d["region"] = multipolygon(l.region);
                                 out.append(d);
                               }
                               return out;
                             })
      .def_property_readonly("parts", [](const LaunchResult& r) {
        py::list parts;
        for (const LaunchPart& p : r.parts) {
          py::dict d;
          d["landmark"] = p.landmark_id;
          d["heading_deg"] = p.heading_deg;
          d["cost_m"] = p.cost_m;
          d["region"] = multipolygon(p.region);
          parts.append(d);
        }
        return parts;
      });

  py::class_<LaunchAt>(m, "LaunchAt")
      .def_readonly("found", &LaunchAt::found)
      .def_property_readonly("point", [](const LaunchAt& a) { return py::make_tuple(a.point.x, a.point.y); })
      .def_readonly("landmark", &LaunchAt::landmark_id)
      .def_readonly("heading_deg", &LaunchAt::heading_deg)
      .def_readonly("chain_cost_m", &LaunchAt::chain_cost_m)
      .def_readonly("cost_m", &LaunchAt::cost_m)
      .def_readonly("legs", &LaunchAt::legs)
      .def_readonly("reason", &LaunchAt::reason)
      .def_readonly("seconds", &LaunchAt::seconds);

  m.def(
      "plan",
      [](const Map& map, int method, double heading_cell_deg, int k, std::optional<double> tol_m,
         double margin_m, int threads, double memory_mb, bool full_graph, bool in_order,
         double relocation_error_m, std::optional<double> current_mps, bool miss_robust, bool recovery,
         double recovery_turn_m, std::optional<std::string> map_file, std::optional<double> time_limit_s,
         const py::object& progress) {
        PlanRequest r = search_request(method, heading_cell_deg, k, tol_m, margin_m, threads, memory_mb,
                                       relocation_error_m, current_mps, miss_robust);
        r.full_graph = full_graph;
        r.in_order = in_order;
        r.recovery = recovery;
        r.recovery_turn_m = recovery_turn_m;
        r.map_file = map_file;
        return run_search<PlanResult>(r, time_limit_s, progress,
                                      [&](const PlanRequest& with) { return plan(map, with); });
      },
      py::arg("map"), py::arg("method") = 1, py::arg("heading_cell_deg") = 2.5, py::arg("k") = 8,
      py::arg("tol_m") = py::none(), py::arg("margin_m") = kDefaultMargin_m, py::arg("threads") = 0,
      py::arg("memory_mb") = 2048.0, py::arg("full_graph") = false, py::arg("in_order") = false,
      py::arg("relocation_error_m") = 0.0, py::arg("current_mps") = py::none(),
      py::arg("miss_robust") = false, py::arg("recovery") = false, py::arg("recovery_turn_m") = 0.0,
      py::arg("map_file") = py::none(), py::arg("time_limit_s") = py::none(),
      py::arg("progress") = py::none());

  m.def(
      "launch",
      [](const Map& map, int method, double heading_cell_deg, int k, std::optional<double> tol_m,
         double margin_m, int threads, double memory_mb, double relocation_error_m,
         std::optional<double> current_mps, bool miss_robust, std::optional<double> time_limit_s,
         const py::object& progress, bool parts) {
        PlanRequest r = search_request(method, heading_cell_deg, k, tol_m, margin_m, threads, memory_mb,
                                       relocation_error_m, current_mps, miss_robust);
        r.launch_parts = parts;
        return run_search<LaunchResult>(r, time_limit_s, progress,
                                        [&](const PlanRequest& with) { return launch(map, with); });
      },
      py::arg("map"), py::arg("method") = 1, py::arg("heading_cell_deg") = 2.5, py::arg("k") = 8,
      py::arg("tol_m") = py::none(), py::arg("margin_m") = kDefaultMargin_m, py::arg("threads") = 0,
      py::arg("memory_mb") = 2048.0, py::arg("relocation_error_m") = 0.0, py::arg("current_mps") = py::none(),
      py::arg("miss_robust") = false, py::arg("time_limit_s") = py::none(), py::arg("progress") = py::none(),
      py::arg("parts") = false);

  m.def(
      "launch_at",
      [](const Map& map, double x, double y, int method, double heading_cell_deg, int k,
         std::optional<double> tol_m, double margin_m, int threads, double memory_mb,
         double relocation_error_m, std::optional<double> current_mps, bool miss_robust,
         std::optional<double> time_limit_s, const py::object& progress) {
        const PlanRequest r = search_request(method, heading_cell_deg, k, tol_m, margin_m, threads, memory_mb,
                                             relocation_error_m, current_mps, miss_robust);
        return run_search<LaunchAt>(r, time_limit_s, progress, [&](const PlanRequest& with) {
          return launch_at(map, {x, y}, with);
        });
      },
      py::arg("map"), py::arg("x"), py::arg("y"), py::arg("method") = 1, py::arg("heading_cell_deg") = 2.5,
      py::arg("k") = 8, py::arg("tol_m") = py::none(), py::arg("margin_m") = kDefaultMargin_m,
      py::arg("threads") = 0, py::arg("memory_mb") = 2048.0, py::arg("relocation_error_m") = 0.0,
      py::arg("current_mps") = py::none(), py::arg("miss_robust") = false,
      py::arg("time_limit_s") = py::none(), py::arg("progress") = py::none());

  m.def(
      "import_chart",
      [](const std::string& cell, std::vector<double> window, std::optional<double> position_error_m,
         const std::string& target, std::vector<double> start_lonlat, std::vector<double> start_m,
         double start_radius_m, const std::string& name, double range_min_m, double range_max_m,
         double half_aperture_deg, double heading_error_deg, double speed_mps, double speed_error,
         std::optional<double> max_leg_length_m, double current_mps, const std::string& areas_as) {
        ChartRequest r;
        r.cell = cell;
        r.window = std::move(window);
        r.position_error_m = position_error_m;
        r.map.target = target;
        r.map.start_lonlat = std::move(start_lonlat);
        r.map.start_m = std::move(start_m);
        r.map.start_radius_m = start_radius_m;
        r.map.name = name;
        r.map.range_min_m = range_min_m;
        r.map.range_max_m = range_max_m;
        r.map.half_aperture_deg = half_aperture_deg;
        r.map.heading_error_deg = heading_error_deg;
        r.map.speed_mps = speed_mps;
        r.map.speed_error = speed_error;
        r.map.max_leg_length_m = max_leg_length_m;
        r.map.current_mps = current_mps;
        r.map.areas_as = areas_as;
        r.map_file = cell;
        ChartResult result;
        {
          py::gil_scoped_release release;
          result = import_chart(r);
        }
        py::dict d;
        d["json"] = result.json;
        d["points"] = result.points;
        d["report"] = result.report;
        return d;
      },
      py::arg("cell"), py::arg("window") = std::vector<double>{}, py::arg("position_error_m") = py::none(),
      py::arg("target") = "", py::arg("start_lonlat") = std::vector<double>{},
      py::arg("start_m") = std::vector<double>{}, py::arg("start_radius_m") = 0.0, py::arg("name") = "",
      py::arg("range_min_m") = 2.0, py::arg("range_max_m") = 15.0, py::arg("half_aperture_deg") = 20.0,
      py::arg("heading_error_deg") = 5.0, py::arg("speed_mps") = 1.0, py::arg("speed_error") = 0.1,
      py::arg("max_leg_length_m") = py::none(), py::arg("current_mps") = 0.0,
      py::arg("areas_as") = "obstacles");

  m.def(
      "to_wgs84",
      [](const Map& map, const std::vector<std::pair<double, double>>& points) {
        std::vector<Vec2> local;
        for (const auto& [x, y] : points) local.push_back(Vec2{x, y});
        return to_wgs84(map, local);
      },
      py::arg("map"), py::arg("points"));
  m.def("viewer_available", &viewer_available);
  m.def("html_page", &html_page, py::arg("title"), py::arg("layers"),
        py::call_guard<py::gil_scoped_release>());

  m.def(
      "write_plan", [](const PlanResult& r, const std::string& out) { return write_plan(r, out); },
      py::arg("result"), py::arg("out"), py::call_guard<py::gil_scoped_release>());
  m.def("write_launch", &write_launch, py::arg("result"), py::arg("out"),
        py::call_guard<py::gil_scoped_release>());

  m.def(
      "regmap",
      [](const Map& map, const std::string& landmark, double heading_deg, double cell_deg,
         std::optional<double> tol_m, double margin_m) {
        RegmapResult r;
        {
          py::gil_scoped_release release;
          r = regmap(map, {landmark, heading_deg, cell_deg, tol_m, margin_m});
        }
        auto pair = [](const InnerOuter& s) {
          py::dict d;
          d["inner"] = multipolygon(s.inner);
          d["outer"] = multipolygon(s.outer);
          d["inner_area_m2"] = s.inner_area_m2;
          d["outer_area_m2"] = s.outer_area_m2;
          return d;
        };
        py::dict d;
        d["slice"] = pair(r.slice);
        d["a2d"] = pair(r.a2d);
        return d;
      },
      py::arg("map"), py::arg("landmark"), py::arg("heading_deg"), py::arg("cell_deg") = 2.5,
      py::arg("tol_m") = py::none(), py::arg("margin_m") = kDefaultMargin_m);

  m.def(
      "backproject",
      [](const Map& map, const std::string& to, std::optional<std::string> from, double heading_deg,
         int method, double cell_deg, std::optional<double> tol_m, double margin_m,
         double relocation_error_m) {
        BackprojectResult b;
        {
          py::gil_scoped_release release;
          b = backproject(map,
                          {to, from, heading_deg, method, cell_deg, tol_m, margin_m, relocation_error_m});
        }
        py::dict d;
        d["heading_deg"] = b.heading_deg;
        d["back"] = multipolygon(b.back);
        d["wback"] = multipolygon(b.wback);
        d["backf"] = multipolygon(b.backf);
        d["departure"] = multipolygon(b.departure);
        d["backf_area_m2"] = b.backf_area_m2;
        d["departure_area_m2"] = b.departure_area_m2;
        d["start_inside"] = b.start_inside;
        d["forbidden_landmarks"] = b.forbidden_landmarks;
        return d;
      },
      py::arg("map"), py::arg("to"), py::arg("from_") = py::none(), py::arg("heading_deg") = 0.0,
      py::arg("method") = 1, py::arg("cell_deg") = 2.5, py::arg("tol_m") = py::none(),
      py::arg("margin_m") = kDefaultMargin_m, py::arg("relocation_error_m") = 0.0);

  m.def(
      "simulate",
      [](const Map& map, const std::string& plan_json, int samples, std::uint64_t seed,
         std::optional<double> current_mps) {
        SimulateResult r;
        {
          py::gil_scoped_release release;
          r = simulate(map, read_plan_json(plan_json, map), {samples, seed, current_mps});
        }
        py::list legs;
        for (const SimulatedLeg& l : r.legs) {
          py::dict d;
          d["from"] = l.from;
          d["to"] = l.to;
          d["heading_deg"] = l.heading_deg;
          d["trajectories"] = l.trajectories;
          d["failures"] = l.failures;
          d["detection_m"] = py::make_tuple(l.min_detection_m, l.max_detection_m);
          legs.append(d);
        }
        py::dict d;
        d["legs"] = legs;
        d["failures"] = r.failures;
        return d;
      },
      py::arg("map"), py::arg("plan_json"), py::arg("samples") = 2000, py::arg("seed") = 1,
      py::arg("current_mps") = py::none());

  m.def(
      "simulate_dives",
      [](const Map& map, const std::string& plan_json, long dives, std::uint64_t seed,
         std::optional<double> current_mps, double miss_rate) {
        DiveResult r;
        {
          py::gil_scoped_release release;
          r = simulate_dives(map, read_plan_json(plan_json, map), {dives, seed, current_mps, miss_rate});
        }
        py::dict d;
        d["dives"] = r.dives;
        d["failed"] = r.failed;
        d["misses"] = r.misses;
        return d;
      },
      py::arg("map"), py::arg("plan_json"), py::arg("dives") = 1000, py::arg("seed") = 1,
      py::arg("current_mps") = py::none(), py::arg("miss_rate") = 0.0);

  m.def(
      "export_mission",
      [](const Map& map, const std::string& plan_json, std::optional<double> speed_mps, double depth_m,
         double turn_s, double lead_in_m, double dive_timeout_s, const std::string& plan_source) {
        py::gil_scoped_release release;
        return export_mission(map, read_plan_json(plan_json, map),
                              {speed_mps, depth_m, turn_s, lead_in_m, dive_timeout_s, plan_source});
      },
      py::arg("map"), py::arg("plan_json"), py::arg("speed_mps") = py::none(), py::arg("depth_m") = 0.0,
      py::arg("turn_s") = 0.0, py::arg("lead_in_m") = 15.0, py::arg("dive_timeout_s") = 0.0,
      py::arg("plan_source") = "plan.json");
}
