// strata.plan and strata.Plan: prepare_plan / run_plan / write_plan_files (planner/plan_job.hpp),
// the same calls `strata plan` makes, so a Python plan is the command line's plan.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>
#include <sstream>

#include "arrays.hpp"
#include "bindings.hpp"
#include "strata/geometry/error.hpp"
#include "strata/planner/plan_io.hpp"
#include "strata/planner/plan_job.hpp"

namespace strata::python {
namespace {

using namespace pybind11::literals;

// A run and its Python views, built once: plan.json parsed (segments, summary, ...) and the
// trajectory as arrays.
struct PyPlan {
  PlanRun run;
  py::object document, trajectory;
};

std::string plan_json(const PlanRun& run) {
  std::ostringstream out;
  write_plan_json(out, run.plan, &run.trajectory);
  return out.str();
}

// Column for column the numbers of trajectory.csv, as arrays (sample-major).
py::dict trajectory_arrays(const Trajectory& traj) {
  const py::ssize_t m = static_cast<py::ssize_t>(traj.samples.size()), n = traj.fingers;
  py::array_t<double> t(m), p({m, py::ssize_t(3)}), phi({m, py::ssize_t(3)}), R({m, py::ssize_t(3), py::ssize_t(3)}),
      u({m, n}), v({m, n}), z({m, n}), tip({m, n, py::ssize_t(3)}), q({m, n, py::ssize_t(3)});
  py::array_t<bool> contact({m, n});
  py::array_t<int> chart({m, n});
  int* pchart = chart.mutable_data();
  double *pt = t.mutable_data(), *pp = p.mutable_data(), *pphi = phi.mutable_data(), *pR = R.mutable_data(),
         *pu = u.mutable_data(), *pv = v.mutable_data(), *pz = z.mutable_data(), *ptip = tip.mutable_data(),
         *pq = q.mutable_data();
  bool* pc = contact.mutable_data();
  for (py::ssize_t k = 0; k < m; ++k) {
    const TrajectorySample& s = traj.samples[k];
    pt[k] = s.t;
    for (int a = 0; a < 3; ++a) {
      pp[3 * k + a] = s.p[a], pphi[3 * k + a] = s.phi[a];
      for (int c = 0; c < 3; ++c) pR[9 * k + 3 * a + c] = s.R(a, c);
    }
    for (py::ssize_t i = 0; i < n; ++i) {
      const FingerSample& f = s.fingers[i];
      const py::ssize_t ki = k * n + i;
      pu[ki] = f.u, pv[ki] = f.v, pz[ki] = f.z, pc[ki] = f.contact, pchart[ki] = f.chart;
      for (int a = 0; a < 3; ++a) ptip[3 * ki + a] = f.tip[a], pq[3 * ki + a] = f.q[a];
    }
  }
  return py::dict("t"_a = t, "p"_a = p, "phi"_a = phi, "R"_a = R, "u"_a = u, "v"_a = v, "z"_a = z,
                  "contact"_a = contact, "chart"_a = chart, "tip"_a = tip, "q"_a = q);
}

// Any sequence of three numbers; the planner checks them as it checks the command line's.
Vec3 to_vector(const py::handle& value, const std::string& option) {
  const DoubleArray a = DoubleArray::ensure(value);  // null if not convertible
  if (!a || a.ndim() != 1 || a.shape(0) != 3)
    throw Error(option + " expects X,Y,Z (three finite numbers of magnitude at most 1e18), got '" +
                py::str(value).cast<std::string>() + "'");
  return Vec3(a.at(0), a.at(1), a.at(2));
}

std::unique_ptr<PyPlan> plan(const std::string& object, const std::string& hand, const py::object& axis,
                             double angle_deg, const py::object& translate, std::optional<double> height,
                             double friction, double dt, double time_limit, const std::string& timing,
                             const std::string& fit, const std::string& chart, double max_samples) {
  PlanJob job;
  job.object = object, job.hand = hand, job.angle_deg = angle_deg, job.height = height;
  job.axis = to_vector(axis, "--axis");
  job.translation = to_vector(translate, "--translate");
  job.friction = friction, job.dt = dt, job.time_limit = time_limit, job.timing = timing, job.fit = fit;
  job.chart = chart, job.max_samples = max_samples;
  auto result = std::make_unique<PyPlan>();
  {
    py::gil_scoped_release release;
    result->run = run_plan(prepare_plan(job));
  }
  result->document = py::module_::import("json").attr("loads")(plan_json(result->run));
  result->trajectory = trajectory_arrays(result->run.trajectory);
  return result;
}

}  // namespace

void bind_plan(py::module_& m) {
  const PlanJob defaults;
  py::class_<PyPlan>(m, "Plan", R"doc(
A planned and realised reorientation, as `strata plan` makes it.

segments     list of dicts, plan.json's "segments": t0, t1, contacts (1-based fingers), input, delta
relocations  list of dicts, plan.json's "relocations"
summary      dict, plan.json's "summary" (planning_time is wall clock and differs between runs)
inputs       dict, plan.json's "inputs"
trajectory   dict of NumPy arrays, trajectory.csv's columns (m samples, n fingers):
             t (m,), p (m, 3), phi (m, 3), R (m, 3, 3); per finger u, v, z (m, n), contact (m, n)
             bool, tip (m, n, 3) fingertip targets (palm frame), q (m, n, 3) joint angles
)doc")
      .def_property_readonly("segments", [](const PyPlan& p) { return py::object(p.document["segments"]); })
      .def_property_readonly("relocations", [](const PyPlan& p) { return py::object(p.document["relocations"]); })
      .def_property_readonly("summary", [](const PyPlan& p) { return py::object(p.document["summary"]); })
      .def_property_readonly("inputs", [](const PyPlan& p) { return py::object(p.document["inputs"]); })
      .def_property_readonly("first_try_failure", [](const PyPlan& p) { return p.run.first_try_failure; },
                             "Why the atlas found no plan when this plan is the disk parameterisation's "
                             "(chart \"auto\" on a mesh); else \"\"")
      .def_property_readonly("trajectory", [](const PyPlan& p) { return p.trajectory; },
                             "trajectory.csv as NumPy arrays: t (m), p, phi (m, 3), R (m, 3, 3), u, v, z, contact "
                             "and chart (m, fingers; chart: the chart of (u, v), 0 on one-chart objects, -1 in the space chart), tip, q "
                             "(m, fingers, 3)")
      .def("to_json", [](const PyPlan& p) { return plan_json(p.run); }, "The text of plan.json.")
      .def(
          "save",
          [](const PyPlan& p, const std::filesystem::path& directory) {
            py::gil_scoped_release release;
            std::error_code ec;
            std::filesystem::create_directories(directory, ec);
            if (ec) throw Error("cannot create " + directory.string() + ": " + ec.message());
            write_plan_files(p.run, directory);
          },
          "directory"_a, R"doc(
Writes plan.json, trajectory.csv, hand.json, states.dat and states.gp into `directory`
(created if needed, files overwritten), byte for byte what `strata plan --no-pictures`
writes. The pictures are the command line's: `gnuplot states.gp` in the directory draws
states.png, and `strata view DIR` makes viewer.html. Raises strata.Error if a file cannot be
written; unlike the command line, which stages its directory, a failure may leave some files written.
)doc");

  m.def("plan", &plan, "object"_a = defaults.object, "hand"_a = defaults.hand,
        "axis"_a = py::make_tuple(1.0, 1.0, 1.0), "angle_deg"_a = defaults.angle_deg,
        "translate"_a = py::make_tuple(0.0, 0.0, 0.0), "height"_a = py::none(), "friction"_a = defaults.friction,
        "dt"_a = defaults.dt, "time_limit"_a = defaults.time_limit, "timing"_a = defaults.timing,
        "fit"_a = defaults.fit, "chart"_a = defaults.chart, "max_samples"_a = defaults.max_samples, R"doc(
Plans a reorientation by finger relocation (the paper's Algorithm 1) and realises it; the
keywords are the options of `strata plan`:

object      SPEC as for strata.Object (egg, sphere[:R], ellipsoid:A,B,C, peanut, mesh file)
hand        hand JSON file; "" for data/hands/default.json
axis        rotation axis (x, y, z), palm frame, non-zero
angle_deg   rotation angle in degrees
translate   object translation (x, y, z)
height      lift height h of relocating fingertips; None: 0.2, or 2 % of the bounding-box diagonal if more
friction    Coulomb friction coefficient mu (> 0)
dt          sampling period of the trajectory (s)
time_limit  seconds the planner may search before it gives up
timing      "quintic" or "cubic" time scaling of every flow
fit         "auto" (meshes only), "on" or "off": scale the object to the hand
chart       where a mesh's (u, v) come from: "auto" (texture, radial, else the atlas, then the disk parameterization if the atlas finds no plan), "texture", "radial", "spherical", "parameterization", "atlas"
max_samples most samples the trajectory may hold; a longer plan is refused with the dt that fits

The GIL is released while planning. Returns a strata.Plan. Raises strata.Error with the
command line's message (which names the option, e.g. "--axis must not be the zero vector")
for bad options, a bad hand file, a missing mesh, or a goal the hand cannot reach.
)doc");
}

}  // namespace strata::python
