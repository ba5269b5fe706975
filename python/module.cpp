// The graspmap Python module (pybind11): exceptions, version and the numpy helpers; the bindings
// themselves are in bind_*.cpp. docs/python.md describes the API.
#include <cmath>
#include <string>

#include "common.hpp"
#include "graspmap/error.hpp"
#include "graspmap/version.hpp"

namespace graspmap::python {

py::array_t<double> vectors_to_array(const std::vector<Eigen::Vector3d>& v) {
  py::array_t<double> out({py::ssize_t(v.size()), py::ssize_t(3)});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < v.size(); ++i)
    for (int j = 0; j < 3; ++j) a(py::ssize_t(i), j) = v[i][j];
  return out;
}

std::vector<Eigen::Vector3d> array_to_vectors(const DoubleArray& a, const char* what) {
  std::vector<Eigen::Vector3d> v;
  if (a.size() == 0) return v;
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw py::value_error(
        std::string(what) + ": expected an (N, 3) array, got shape " +
        py::str(py::tuple(py::cast(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()))))
            .cast<std::string>());
  auto r = a.unchecked<2>();
  v.resize(std::size_t(a.shape(0)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) v[std::size_t(i)] = {r(i, 0), r(i, 1), r(i, 2)};
  return v;
}

namespace {
void require_length(const DoubleArray& a, py::ssize_t n, const char* what) {
  if (a.ndim() != 1 || a.shape(0) != n)
    throw py::value_error(
        std::string(what) + ": expected " + std::to_string(n) + " numbers, got an array of shape " +
        py::str(py::tuple(py::cast(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()))))
            .cast<std::string>());
}
}  // namespace

Eigen::Vector3d to_vector3(const DoubleArray& a, const char* what) {
  require_length(a, 3, what);
  return {a.at(0), a.at(1), a.at(2)};
}

Eigen::Quaterniond to_quaternion(const DoubleArray& a, const char* what) {
  require_length(a, 4, what);
  return Eigen::Quaterniond(a.at(0), a.at(1), a.at(2), a.at(3));  // (w, x, y, z)
}

py::array_t<double> quaternion_to_array(const Eigen::Quaterniond& q) {
  py::array_t<double> out(4);
  auto a = out.mutable_unchecked<1>();
  a(0) = q.w();
  a(1) = q.x();
  a(2) = q.y();
  a(3) = q.z();
  return out;
}

py::array_t<double> isometry_to_array(const Eigen::Isometry3d& t) {
  py::array_t<double> out({py::ssize_t(4), py::ssize_t(4)});
  auto a = out.mutable_unchecked<2>();
  const Eigen::Matrix4d& m = t.matrix();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) a(i, j) = m(i, j);
  return out;
}

Eigen::Isometry3d to_isometry(const DoubleArray& a, const char* what) {
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
    throw py::value_error(std::string(what) + ": expected a 4x4 homogeneous matrix");
  auto r = a.unchecked<2>();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) t.matrix()(i, j) = r(i, j);
  if (t.matrix().row(3) != Eigen::RowVector4d(0, 0, 0, 1))
    throw py::value_error(std::string(what) + ": the last row of a homogeneous matrix must be 0 0 0 1");
  return t;
}

py::exception<graspmap::Error>* error_type = nullptr;
py::exception<graspmap::Cancelled>* cancelled_type = nullptr;

}  // namespace graspmap::python

namespace graspmap::python {
void bind_simulation(py::module_& m);  // bind_simulation.cpp
}

PYBIND11_MODULE(graspmap, m) {
  namespace py = pybind11;
  using namespace graspmap::python;
  m.doc() =
      "graspmap: graspability maps from object point clouds (docs/python.md).\n\n"
      "Units are metres and radians; poses are object_from_wrist (the wrist frame in the object\n"
      "frame); quaternions are (w, x, y, z), scalar first; docs/conventions.md.";
  m.attr("__version__") = graspmap::version();

  // graspmap::Error -> graspmap.Error (a RuntimeError), graspmap::Cancelled -> graspmap.Cancelled
  // (a graspmap.Error). pybind11 tries the most recently registered translator first, so the
  // subclass comes second.
  // (Leaked on purpose: they live as long as the interpreter, and must not be released after it.)
  // NOLINTNEXTLINE(bugprone-throw-keyword-missing): registers the Python type, not an exception to throw
  error_type = new py::exception<graspmap::Error>(m, "Error", PyExc_RuntimeError);
  // NOLINTNEXTLINE(bugprone-throw-keyword-missing): as above
  cancelled_type = new py::exception<graspmap::Cancelled>(m, "Cancelled", error_type->ptr());
  auto& error = *error_type;
  auto& cancelled = *cancelled_type;
  error.doc() =
      "Bad input or a runtime failure in graspmap (C++ graspmap::Error). A RuntimeError; the\n"
      "message is one line naming the file and/or field, then the problem.";
  cancelled.doc() =
      "Map building was cancelled: the progress callback returned False (C++ graspmap::Cancelled).";
  // NOLINTNEXTLINE(performance-unnecessary-value-param): pybind11 takes void(*)(std::exception_ptr)
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const graspmap::Cancelled& e) {
      PyErr_SetString(cancelled_type->ptr(), e.what());
    } catch (const graspmap::Error& e) {
      PyErr_SetString(error_type->ptr(), e.what());
    }
  });

  bind_params(m);
  bind_inputs(m);
  bind_maps(m);
  bind_building(m);
  bind_regions(m);
  bind_planning(m);
  bind_design(m);
  bind_report(m);
  bind_simulation(m);
}
