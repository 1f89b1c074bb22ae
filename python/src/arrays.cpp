// Array checks shared by the bindings (bindings.hpp).
#include "bindings.hpp"

namespace hexplorer::python {

std::size_t rows_of(const Rows& a, std::size_t cols, const char* what) {
  if (a.shape(1) != cols)
    throw nb::value_error((std::string(what) + ": wants an array of shape (N, " + std::to_string(cols) +
                           "), got (" + std::to_string(a.shape(0)) + ", " + std::to_string(a.shape(1)) + ")")
                              .c_str());
  return a.shape(0);
}

}  // namespace hexplorer::python
