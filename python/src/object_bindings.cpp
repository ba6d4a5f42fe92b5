// strata.Object: make_object, project (Object::project_each) and lift (lift_all) on NumPy arrays.
// The batch calls release the GIL for the whole library call and do no per-point Python work.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "arrays.hpp"
#include "bindings.hpp"
#include "strata/geometry/object.hpp"
#include "strata/geometry/object_batch.hpp"
#include "strata/geometry/point_io.hpp"

namespace strata::python {
namespace {

using namespace pybind11::literals;

// project() writes each answer straight into the NumPy arrays from the library's worker threads
// (Object::project_each): no vector of Projection in between, whose ~25 MB per 200k points came
// from fresh pages on every call in the Python process (1.4x the C++ call's CPU time), and no
// blocks either (blocks of 65536, with the (u, v) and the copy-out one after another, took
// 1.07-1.1x; one whole array keeps the Morton order of all points).
py::dict project(const Object& object, const DoubleArray& points, const std::string& mode_name) {
  const ProjectionMode mode = parse_projection_mode(mode_name);
  check_table(points, "points", 3, 3);
  const py::ssize_t n = points.shape(0);
  py::array_t<double> u(n), v(n), z(n), point({n, py::ssize_t(3)}), normal({n, py::ssize_t(3)});
  py::array_t<int> face(n), chart(n);
  double *pu = u.mutable_data(), *pv = v.mutable_data(), *pz = z.mutable_data(), *pp = point.mutable_data(),
         *pn = normal.mutable_data();
  int *pf = face.mutable_data(), *pc = chart.mutable_data();
  {
    py::gil_scoped_release release;
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    // The points are read in place: a C-contiguous, aligned (n, 3) float64 array (check_table and
    // DoubleArray's flags make it one) has the layout of n Vec3s.
    static_assert(sizeof(Vec3) == 3 * sizeof(double) && alignof(Vec3) == alignof(double));
    const std::span<const Vec3> xyz(reinterpret_cast<const Vec3*>(points.data()), static_cast<std::size_t>(n));
    object.project_each(xyz, mode, [&](std::size_t i, const Projection& r) {
      // Without a chart the command line leaves u, v and chart empty; NaN and -1 are their array forms.
      pu[i] = r.has_uv ? r.coords.u : nan;
      pv[i] = r.has_uv ? r.coords.v : nan;
      pz[i] = r.coords.z;
      for (int k = 0; k < 3; ++k) pp[3 * i + k] = r.point[k], pn[3 * i + k] = r.normal[k];
      pf[i] = r.face;
      pc[i] = r.has_uv ? r.coords.chart : -1;
    });
  }
  return py::dict("u"_a = u, "v"_a = v, "z"_a = z, "point"_a = point, "normal"_a = normal, "face"_a = face,
                  "chart"_a = chart);
}

py::dict lift(const Object& object, const DoubleArray& coords, const std::string& mode_name) {
  const ProjectionMode mode = parse_projection_mode(mode_name);
  check_table(coords, "coords", 3, 4);
  const py::ssize_t n = coords.shape(0), cols = coords.shape(1);
  std::vector<SurfaceCoords> rows(static_cast<std::size_t>(n));
  const double* c = coords.data();
  for (py::ssize_t i = 0; i < n; ++i) {
    const double* row = c + i * cols;
    rows[i] = {row[0], row[1], row[2], cols == 4 ? chart_id_from_number(row[3], "coords: row " + std::to_string(i + 1) + ": ") : 0};
  }
  py::array_t<double> point({n, py::ssize_t(3)}), normal({n, py::ssize_t(3)});
  double *pp = point.mutable_data(), *pn = normal.mutable_data();
  {
    py::gil_scoped_release release;
    const std::vector<Lifted> lifted = lift_all(object, rows, mode, "coords");
    for (std::size_t i = 0; i < lifted.size(); ++i)
      for (int k = 0; k < 3; ++k) pp[3 * i + k] = lifted[i].point[k], pn[3 * i + k] = lifted[i].normal[k];
  }
  return py::dict("point"_a = point, "normal"_a = normal);
}

py::dict domain_dict(const ChartDomain& d) {
  return py::dict("u_min"_a = d.u_min, "u_max"_a = d.u_max, "v_min"_a = d.v_min, "v_max"_a = d.v_max,
                  "v_periodic"_a = d.v_periodic, "u_poles"_a = d.u_poles);
}

}  // namespace

void bind_object(py::module_& m) {
  py::class_<Object>(m, "Object", R"doc(
An object fingertips are projected onto: an analytic surface or a mesh.

Object(spec, chart="auto")
  spec: the command line's SPEC: "egg", "sphere[:R]", "ellipsoid:A,B,C", "peanut", or the path
        of a mesh file (OFF, OBJ, PLY, STL).
  chart: where a mesh's (u, v) come from: "auto", "texture", "radial", "parameterization" or
         "none" (closest-mode projection only, u and v NaN). Analytic surfaces accept only "auto".
Raises strata.Error on a bad spec, a missing or broken file, or a chart the mesh cannot have.
)doc")
      .def(py::init([](const std::string& spec, const std::string& chart) {
             py::gil_scoped_release release;  // meshes take a while to load and chart
             return make_object(spec, chart);
           }),
           "spec"_a, "chart"_a = "auto")
      .def_property_readonly("name", &Object::name, "Short description, e.g. 'egg' or 'mesh armadillo.off (52000 triangles)'.")
      .def_property_readonly("has_chart", &Object::has_chart, "True if the object has a (u, v) chart.")
      .def_property_readonly("chart_count", &Object::chart_count, "Number of charts; ids are 0 .. chart_count - 1.")
      .def_property_readonly(
          "bounds",
          [](const Object& o) {
            const Box3 b = o.bounds();
            return py::make_tuple(py::make_tuple(b.lo.x(), b.lo.y(), b.lo.z()), py::make_tuple(b.hi.x(), b.hi.y(), b.hi.z()));
          },
          "Axis-aligned bounds ((xmin, ymin, zmin), (xmax, ymax, zmax)) in the object frame.")
      .def("chart_domain", [](const Object& o, int chart) { return domain_dict(o.chart_domain(chart)); }, "chart"_a = 0,
           "Domain of chart `chart` as a dict (u_min, u_max, v_min, v_max, v_periodic, u_poles).\n"
           "Raises strata.Error for an id outside [0, chart_count).")
      .def("project", &project, "points"_a, "mode"_a = "closest", R"doc(
Projects points (object frame) onto the surface, all cores, GIL released.

points: (n, 3) array of finite numbers (float64; other dtypes are converted), |x| <= 1e18.
mode: "closest" (exact closest point) or "smooth" (the shell map; meshes only differ).
Returns a dict of NumPy arrays, row i for points[i], bit-identical to `strata project`:
  u, v    (n,)   float64  surface coordinates; NaN where the object has no chart
  z       (n,)   float64  signed distance along the normal, positive outside
  point   (n, 3) float64  foot point on the surface
  normal  (n, 3) float64  outward unit normal
  face    (n,)   int32    mesh face of the foot point, -1 on analytic surfaces
  chart   (n,)   int32    chart id of (u, v); -1 where there is no chart
Raises strata.Error for a wrong shape, a non-finite entry or an unknown mode.
)doc")
      .def("lift", &lift, "coords"_a, "mode"_a = "closest", R"doc(
Lifts surface coordinates to points: p = c(u, v) + z n(u, v). The inverse of project.

coords: (n, 3) array of u, v, z, or (n, 4) with a chart id column (whole numbers; default 0).
Returns a dict: point (n, 3) and normal (n, 3) float64, bit-identical to `strata lift`.
Raises strata.Error naming the row ("coords: row 3: ...") for coordinates outside the chart,
an unknown chart id, or an object without a chart.
)doc")
      .def("__repr__", [](const Object& o) { return "strata.Object(" + o.name() + ")"; });
}

}  // namespace strata::python
