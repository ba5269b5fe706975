#pragma once
// Shared helpers of the Python bindings: numpy <-> Eigen/std::vector conversions, the keyword
// constructor and repr of the parameter structs, and the per-file binding functions.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "graspmap/measures.hpp"

namespace graspmap::python {

namespace py = pybind11;

/// Float arrays the bindings accept: anything numpy can turn into C-contiguous float64.
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// An (N, 3) float64 array holding copies of the vectors.
py::array_t<double> vectors_to_array(const std::vector<Eigen::Vector3d>& v);

/// Vectors from an (N, 3) array (an empty array for none). Raises ValueError naming `what` for
/// any other shape.
std::vector<Eigen::Vector3d> array_to_vectors(const DoubleArray& a, const char* what);

/// A 3-vector from any length-3 sequence; ValueError naming `what` otherwise.
Eigen::Vector3d to_vector3(const DoubleArray& a, const char* what);

/// A quaternion from (w, x, y, z); ValueError naming `what` for another length.
Eigen::Quaterniond to_quaternion(const DoubleArray& a, const char* what);

/// (w, x, y, z) as a float64 array of 4.
py::array_t<double> quaternion_to_array(const Eigen::Quaterniond& q);

/// An (n, 4) float64 array of quaternions in (w, x, y, z) order; quaternion(i) gives the i-th.
template <class Get>
py::array_t<double> quaternions_to_array(std::size_t n, const Get& quaternion) {
  py::array_t<double> out({py::ssize_t(n), py::ssize_t(4)});
  auto a = out.mutable_unchecked<2>();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Quaterniond& q = quaternion(i);
    a(py::ssize_t(i), 0) = q.w();
    a(py::ssize_t(i), 1) = q.x();
    a(py::ssize_t(i), 2) = q.y();
    a(py::ssize_t(i), 3) = q.z();
  }
  return out;
}

/// A 4x4 float64 array of a rigid transform.
py::array_t<double> isometry_to_array(const Eigen::Isometry3d& t);

/// A rigid transform from a 4x4 array (ValueError for another shape or a last row other than
/// 0 0 0 1).
Eigen::Isometry3d to_isometry(const DoubleArray& a, const char* what);

/// Column of the measure called `name`; KeyError listing the names otherwise.
int measure_index(const std::string& name);

/// A row of measures as a float64 array of MEASURE_COUNT.
py::array_t<double> measures_array(const MeasureValues& v);

/// Keyword constructor and __repr__ for a plain struct bound with def_readwrite: the struct's
/// default, then setattr for each keyword (so unknown names raise AttributeError and values go
/// through the attributes' own conversions). `fields` lists the attributes __repr__ shows.
template <class T, class... Options>
void add_struct_protocol(py::class_<T, Options...>& cls, std::vector<std::string> fields) {
  cls.def(py::init([](const py::kwargs& kwargs) {
            py::object self = py::cast(T{});
            for (const auto& item : kwargs) py::setattr(self, item.first, item.second);
            return self.cast<T>();
          }),
          "Default values, then each keyword argument assigned to the attribute of that name.");
  cls.def("__repr__", [fields](const py::object& self) {
    std::string text = py::str(self.get_type().attr("__name__")).cast<std::string>() + "(";
    for (std::size_t i = 0; i < fields.size(); ++i) {
      if (i) text += ", ";
      text += fields[i] + "=" + py::repr(self.attr(fields[i].c_str())).cast<std::string>();
    }
    return text + ")";
  });
  cls.def("__copy__", [](const T& self) { return T(self); });
  cls.def(
      "__deepcopy__", [](const T& self, const py::dict&) { return T(self); }, py::arg("memo"));
}

/// GRASPMAP_GRIPPER_DIR, else the shipped grippers' folder relative to this module, or none.
std::optional<std::string> gripper_dir();

void bind_params(py::module_& m);
void bind_inputs(py::module_& m);
void bind_maps(py::module_& m);
void bind_building(py::module_& m);
void bind_planning(py::module_& m);
void bind_regions(py::module_& m);
void bind_design(py::module_& m);
void bind_report(py::module_& m);

}  // namespace graspmap::python
