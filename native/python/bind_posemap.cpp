// Python bindings of the native 'posemap' module (submodule
// midimotion._core.posemap): posture preparation, Isomap/LLE embeddings and
// the pose map's query. Conversion only; every heavy call releases the GIL.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "bind_util.h"
#include "midimotion/core/error.h"
#include "midimotion/posemap/embed.h"
#include "midimotion/posemap/pose_map.h"
#include "midimotion/posemap/postures.h"

namespace py = pybind11;

namespace midimotion::python {

namespace {

using namespace convert;

// N x B x 4 (or N x 4B) quaternions as the native N x 4B matrix.
core::RowMatrix postures_of(const Array& a) {
  return blocks_of(a, "postures", 4, "expected N x bones x 4 quaternions (w, x, y, z)");
}

// N x 4B quaternions as N x B x 4.
py::array_t<double> postures_out(const core::RowMatrix& m) {
  return shaped(m, {static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols() / 4),
                    static_cast<py::ssize_t>(4)});
}

// EmbedParams from a dict of its fields; `method` also by name ("isomap", "lle").
posemap::EmbedParams params_of(const py::dict& d) {
  posemap::EmbedParams p;
  for (auto item : d) {
    const std::string key = py::cast<std::string>(item.first);
    if (key == "method" && py::isinstance<py::str>(item.second)) {
      p.method = static_cast<int>(posemap::method_from_name(py::cast<std::string>(item.second)));
      continue;
    }
    const Assigned r = assign_field(p, key, item.second);
    if (r == Assigned::kWrongType) bad("EmbedParams." + key, "has the wrong type");
    if (r == Assigned::kUnknownField) bad("EmbedParams." + key, "is not a pose map parameter");
  }
  return p;
}

// Posture preparation and distance, and the two embeddings.
void bind_embedding(py::module_& m) {
  m.def("default_params", []() { return fields_dict(posemap::EmbedParams{}); },
        "The embedding parameters (EmbedParams) with their defaults, as a dict.");
  m.def(
      "prepare_postures",
      [](const Array& quats, std::vector<long> sequence_starts) {
        core::RowMatrix q = postures_of(quats);
        {
          py::gil_scoped_release release;
          posemap::prepare_postures(q, sequence_starts);
        }
        return postures_out(q);
      },
      py::arg("postures"), py::arg("sequence_starts") = std::vector<long>{},
      "Normalised postures (N x bones x 4) with consistent signs; sequence_starts = first frame "
      "of each Action.");
  m.def(
      "posture_distance",
      [](const Array& a, const Array& b, std::vector<double> weights) {
        const core::RowMatrix qa = postures_of(a), qb = postures_of(b);
        return posemap::posture_distance(qa, qb, weights);
      },
      py::arg("a"), py::arg("b"), py::arg("weights") = std::vector<double>{},
      "Sum over bones of weight * rotation angle (radians) between two postures (bones x 4).");
  m.def(
      "embed_postures",
      [](const Array& quats, std::vector<double> bone_weights, py::object progress, const py::dict& params) {
        const core::RowMatrix q = postures_of(quats);
        const posemap::EmbedParams p = params_of(params);
        const core::ProgressFn fn = wrap_progress(std::move(progress));
        py::gil_scoped_release release;
        return posemap::embed_postures(q, bone_weights, p, fn);
      },
      py::arg("postures"), py::arg("bone_weights") = std::vector<double>{}, py::arg("progress") = py::none(),
      py::arg("params") = py::dict(),
      "N x 2 map of prepared postures (Isomap or LLE); params: see default_params().");
  m.def(
      "embed_points",
      [](const Array& points, py::object progress, const py::dict& params) {
        const core::RowMatrix x = matrix_of(points, "points");
        const posemap::EmbedParams p = params_of(params);
        const core::ProgressFn fn = wrap_progress(std::move(progress));
        py::gil_scoped_release release;
        return posemap::embed_points(x, p, fn);
      },
      py::arg("points"), py::arg("progress") = py::none(), py::arg("params") = py::dict(),
      "N x 2 map of N x D points under the Euclidean distance (Isomap or LLE).");
}

// The built map and its k-nearest query.
void bind_pose_map(py::module_& m) {
  m.def("to_map_units", [](const Array& points) { return to_array(posemap::to_map_units(matrix_of(points, "points"))); },
        py::arg("points"),
        "Embedded points (N x 2) centred and scaled so the larger side of their box spans 1 (pose_map.h).");
  py::class_<posemap::PoseMap>(m, "PoseMap", "Map points and postures, with the k-nearest query.")
      .def(py::init([](const Array& points, const Array& quats) {
             core::RowMatrix p = matrix_of(points, "points"), q = postures_of(quats);
             py::gil_scoped_release release;
             return posemap::PoseMap(std::move(p), std::move(q));
           }),
           py::arg("points"), py::arg("postures"))
      .def_property_readonly("points", &posemap::PoseMap::points)
      .def_property_readonly("postures", [](const posemap::PoseMap& pm) { return postures_out(pm.postures()); })
      .def_property_readonly("bones", &posemap::PoseMap::bones)
      .def_property_readonly("frames", &posemap::PoseMap::frames)
      .def(
          "query",
          [](const posemap::PoseMap& pm, double x, double y, int k, double power) {
            posemap::QueryResult r;
            {
              py::gil_scoped_release release;
              r = pm.query(x, y, k, power);
            }
            return py::make_tuple(to_numpy(r.frames), to_numpy(r.distance), to_numpy(r.weight));
          },
          py::arg("x"), py::arg("y"), py::arg("k"), py::arg("power") = 1.0,
          "(frames, distances, weights) of the k nearest map points, nearest first.")
      .def(
          "blend",
          [](const posemap::PoseMap& pm, double x, double y, int k, double power) {
            std::vector<double> q;
            {
              py::gil_scoped_release release;
              q = pm.blend(x, y, k, power);
            }
            return shaped(q, {static_cast<py::ssize_t>(q.size() / 4), static_cast<py::ssize_t>(4)});
          },
          py::arg("x"), py::arg("y"), py::arg("k"), py::arg("power") = 1.0,
          "The blended posture (bones x 4) at (x, y) from the k nearest frames.");
}

}  // namespace

void bind_posemap(py::module_& m) {
  bind_embedding(m);
  bind_pose_map(m);
}

}  // namespace midimotion::python
