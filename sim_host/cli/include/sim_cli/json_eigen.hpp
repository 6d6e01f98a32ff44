// Eigen vectors and matrices through a JsonWriter: a vector is one inline
// array, a matrix an array of inline rows.
#pragma once

#include <Eigen/Core>

#include "sim_cli/json_writer.hpp"

namespace sim_cli {

template <typename Derived> JsonWriter& write_vector(JsonWriter& w, const Eigen::MatrixBase<Derived>& v) {
  w.begin_array(JsonWriter::Layout::kInline);
  for (Eigen::Index i = 0; i < v.size(); ++i) w.value(static_cast<double>(v(i)));
  return w.end_array();
}

template <typename Derived> JsonWriter& write_matrix(JsonWriter& w, const Eigen::MatrixBase<Derived>& m) {
  w.begin_array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) write_vector(w, m.row(r));
  return w.end_array();
}

}  // namespace sim_cli
