// Eigen's runtime guard: inside a NoHeapScope any Eigen heap allocation
// asserts. Suites wrap calls into the core with it (EIGEN_RUNTIME_NO_MALLOC is
// defined for every suite).
#pragma once

#include <Eigen/Core>

namespace untangle_test {

class NoHeapScope {
 public:
  NoHeapScope() { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoHeapScope() { Eigen::internal::set_is_malloc_allowed(true); }
  NoHeapScope(const NoHeapScope&) = delete;
  NoHeapScope& operator=(const NoHeapScope&) = delete;
};

}  // namespace untangle_test
