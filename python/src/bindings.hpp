#pragma once
// What the binding files share: the array conversions (numpy in, numpy out without a
// copy), the library's errors as Python exceptions, and one bind_* function per file.
#include <cstddef>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

namespace hexplorer::python {

namespace nb = nanobind;

/// Read-only C-contiguous arrays of doubles, (N, k) and (N,) (numpy converts other layouts
/// and dtypes on the way in: nb::ndarray's implicit conversion).
using Rows = nb::ndarray<const double, nb::ndim<2>, nb::c_contig, nb::device::cpu>;
using Column = nb::ndarray<const double, nb::ndim<1>, nb::c_contig, nb::device::cpu>;

/// An array that owns `v` (moved in, no copy), shaped `shape`.
template <class T>
nb::ndarray<nb::numpy, T> owned(std::vector<T>&& v, std::initializer_list<std::size_t> shape) {
  auto* held = new std::vector<T>(std::move(v));
  nb::capsule owner(held, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nb::ndarray<nb::numpy, T>(held->data(), shape, owner);
}

/// A bool array over the bytes of `v` (0 or 1 each; moved in, no copy).
inline nb::ndarray<nb::numpy, bool> owned_bools(std::vector<unsigned char>&& v, std::initializer_list<std::size_t> shape) {
  auto* held = new std::vector<unsigned char>(std::move(v));
  nb::capsule owner(held, [](void* p) noexcept { delete static_cast<std::vector<unsigned char>*>(p); });
  return nb::ndarray<nb::numpy, bool>(held->data(), shape, owner);
}

/// The rows of an (N, cols) array, or a ValueError naming `what` and the shape wanted.
std::size_t rows_of(const Rows& a, std::size_t cols, const char* what);

/// The library's rejection of bad input (a description, an option, a file): raised in
/// Python as hexplorer.Error (a ValueError) with the library's message, which names the
/// file:line, field or option and the accepted range.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void bind_model(nb::module_& m);
void bind_kinematics(nb::module_& m);
void bind_gait(nb::module_& m);
void bind_sim(nb::module_& m);
void bind_calib(nb::module_& m);
void bind_campaign(nb::module_& m);

}  // namespace hexplorer::python
