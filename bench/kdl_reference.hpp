// Orocos KDL's generic ChainDynParam behind a plain interface, so that the KDL
// headers (and their Eigen) are compiled in their own translation unit, with
// Eigen configured as KDL itself was built, and the observer code in
// observer_bench.cpp keeps the project's determinism flags.
#pragma once

#include <memory>

namespace kdl_ref {

constexpr int kMaxDof = 3;

/// One serial chain of revolute joints, every frame parallel to the base at
/// q = 0 (as in a URDF with rpy = 0): joint i sits at origin[i] in joint
/// i-1's frame (the base for i = 0) and rotates about axis[i]; link i has its
/// COM at com[i] in joint i's frame and principal inertia inertia[i] about
/// the COM, axes parallel to that frame.
struct ChainSpec {
  int dof = 0;
  double origin[kMaxDof][3] = {};
  double axis[kMaxDof][3] = {};
  double rotor_inertia[kMaxDof] = {};  ///< given to KDL's Joint as its "inertia" (used if with_rotor)
  double mass[kMaxDof] = {};
  double com[kMaxDof][3] = {};
  double inertia[kMaxDof][3] = {};
  double gravity[3] = {0.0, 0.0, -9.81};
};

/// KDL::ChainDynParam with its JntArrays and inertia matrix allocated once.
class Solver {
 public:
  Solver(const ChainSpec& spec, bool with_rotor);
  ~Solver();
  Solver(const Solver&) = delete;
  Solver& operator=(const Solver&) = delete;

  int dof() const { return dof_; }

  /// q, qd: dof values each. JntToMass + JntToCoriolis + JntToGravity.
  /// Returns the OR of KDL's error codes (0 is success).
  int all_three(const double* q, const double* qd);
  int mass_only(const double* q);
  int coriolis_only(const double* q, const double* qd);
  int gravity_only(const double* q);

  /// Results of the last calls: M row-major (dof x dof), C qd, G.
  void mass(double* out) const;
  void coriolis(double* out) const;
  void gravity(double* out) const;
  /// A pointer into the results, to hand to benchmark::DoNotOptimize.
  const void* result_token() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int dof_ = 0;
};

}  // namespace kdl_ref
