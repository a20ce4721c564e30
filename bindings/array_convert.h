#pragma once
// numpy <-> core array conversion shared by every bind_<area>.cpp. Inputs are expected C-contiguous
// with the right dtype (pygamer/_validate.py checks and converts first, with messages for users);
// these functions still check shapes so a direct _core call cannot read out of bounds.
#include <pybind11/numpy.h>

#include <cstring>
#include <string>
#include <vector>

#include "gamer/error.h"
#include "gamer/types.h"

namespace gamer::bindings {

namespace detail {
template <class T>
void require_columns(const pybind11::array_t<T, pybind11::array::c_style>& a, pybind11::ssize_t cols,
                     const char* what) {
  if (a.ndim() != 2 || a.shape(1) != cols)
    throw MeshError(std::string(what) + " must have shape (n, " + std::to_string(cols) + ")");
}

template <std::size_t N>
std::vector<std::array<Index, N>> index_rows(const pybind11::array_t<std::int64_t, pybind11::array::c_style>& a,
                                             const char* what) {
  require_columns(a, N, what);
  std::vector<std::array<Index, N>> out(static_cast<std::size_t>(a.shape(0)));
  const std::int64_t* p = a.data();
  for (std::size_t i = 0; i < out.size(); ++i)
    for (std::size_t j = 0; j < N; ++j, ++p) {
      if (*p < 0 || *p >= std::int64_t(kInvalidIndex))
        throw MeshError(std::string(what) + " row " + std::to_string(i) + ": index " + std::to_string(*p) +
                        " is out of range");
      out[i][j] = static_cast<Index>(*p);
    }
  return out;
}

}  // namespace detail

// (n, N) int32 rows of indices: edges (N = 2), triangles, tetrahedra, 10-node edge nodes (N = 6), ...
template <std::size_t N>
pybind11::array_t<std::int32_t> index_rows_array(const std::vector<std::array<Index, N>>& rows) {
  pybind11::array_t<std::int32_t> out({static_cast<pybind11::ssize_t>(rows.size()), pybind11::ssize_t(N)});
  std::int32_t* p = out.mutable_data();
  for (const auto& r : rows)
    for (Index v : r) *p++ = static_cast<std::int32_t>(v);
  return out;
}

inline std::vector<Vec3> vec3_vector(const pybind11::array_t<double, pybind11::array::c_style>& a) {
  detail::require_columns(a, 3, "vertices");
  std::vector<Vec3> out(static_cast<std::size_t>(a.shape(0)));
  if (!out.empty()) std::memcpy(static_cast<void*>(out.data()), a.data(), out.size() * sizeof(Vec3));
  return out;
}
inline std::vector<Triangle> triangle_vector(const pybind11::array_t<std::int64_t, pybind11::array::c_style>& a) {
  return detail::index_rows<3>(a, "faces");
}
inline std::vector<Tetrahedron> tet_vector(const pybind11::array_t<std::int64_t, pybind11::array::c_style>& a) {
  return detail::index_rows<4>(a, "cells");
}

// Arguments of _core functions that are called without pygamer/_validate.py in front (tetrahedralize
// domains, writers, molecule and enclosing-domain inputs): any array-like is converted, and a ValueError
// names the argument (`what`) and the row at fault.
inline std::vector<Vec3> vec3_arg(const pybind11::handle& obj, const std::string& what) {
  using Array = pybind11::array_t<double, pybind11::array::c_style | pybind11::array::forcecast>;
  Array a = Array::ensure(obj);
  if (!a || a.ndim() != 2 || a.shape(1) != 3)
    throw pybind11::value_error(what + " must be an (n, 3) array of float64");
  return vec3_vector(a);
}

// (m, K) rows of vertex indices in [0, num_vertices).
template <std::size_t K>
std::vector<std::array<Index, K>> index_rows_arg(const pybind11::handle& obj, std::size_t num_vertices,
                                                 const std::string& what) {
  using Array = pybind11::array_t<std::int64_t, pybind11::array::c_style | pybind11::array::forcecast>;
  Array a = Array::ensure(obj);
  if (!a || a.ndim() != 2 || a.shape(1) != pybind11::ssize_t(K))
    throw pybind11::value_error(what + " must be an (m, " + std::to_string(K) + ") array of integers");
  std::vector<std::array<Index, K>> rows(static_cast<std::size_t>(a.shape(0)));
  const std::int64_t* p = a.data();
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t k = 0; k < K; ++k, ++p) {
      if (*p < 0 || std::uint64_t(*p) >= num_vertices)
        throw pybind11::value_error(what + "[" + std::to_string(i) + "] refers to vertex " + std::to_string(*p) +
                                    " of " + std::to_string(num_vertices) + " (out of range)");
      rows[i][k] = static_cast<Index>(*p);
    }
  return rows;
}

// (n,) integer markers, or empty for None.
inline std::vector<int> markers_arg(const pybind11::handle& obj, std::size_t n, const std::string& what) {
  if (obj.is_none()) return {};
  using Array = pybind11::array_t<std::int32_t, pybind11::array::c_style | pybind11::array::forcecast>;
  Array a = Array::ensure(obj);
  if (!a || a.ndim() != 1 || std::size_t(a.shape(0)) != n)
    throw pybind11::value_error(what + " must be a (" + std::to_string(n) + ",) array of integers");
  return std::vector<int>(a.data(), a.data() + n);
}

inline pybind11::array_t<double> vec3_array(const std::vector<Vec3>& v) {
  pybind11::array_t<double> out({static_cast<pybind11::ssize_t>(v.size()), pybind11::ssize_t(3)});
  if (!v.empty()) std::memcpy(out.mutable_data(), static_cast<const void*>(v.data()), v.size() * sizeof(Vec3));
  return out;
}
inline pybind11::array_t<std::int32_t> triangle_array(const std::vector<Triangle>& f) {
  return index_rows_array(f);
}
inline pybind11::array_t<std::int32_t> tet_array(const std::vector<Tetrahedron>& t) {
  return index_rows_array(t);
}
inline pybind11::array_t<std::int32_t> int_array(const std::vector<int>& v) {
  pybind11::array_t<std::int32_t> out(static_cast<pybind11::ssize_t>(v.size()));
  std::int32_t* p = out.mutable_data();
  for (int x : v) *p++ = static_cast<std::int32_t>(x);
  return out;
}
inline pybind11::array_t<std::int32_t> index_array(const std::vector<Index>& v) {
  pybind11::array_t<std::int32_t> out(static_cast<pybind11::ssize_t>(v.size()));
  std::int32_t* p = out.mutable_data();
  for (Index x : v) *p++ = static_cast<std::int32_t>(x);
  return out;
}

}  // namespace gamer::bindings
