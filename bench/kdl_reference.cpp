#include "kdl_reference.hpp"

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <kdl/joint.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>
#include <kdl/segment.hpp>

namespace kdl_ref {

namespace {

KDL::Vector vec(const double* v) { return KDL::Vector(v[0], v[1], v[2]); }

// KDL's Segment(joint, f_tip, I): f_tip is the segment's root-to-tip frame at
// q = 0 (the constructor stores it relative to joint.pose(0)), and I is
// expressed in the tip frame. With every frame parallel to the base, the tip
// frame of segment i is joint i's frame: f_tip = a pure translation to the
// joint origin, and the joint's own origin is that same point.
KDL::Chain make_chain(const ChainSpec& s, bool with_rotor) {
  KDL::Chain chain;
  for (int i = 0; i < s.dof; ++i) {
    const KDL::Vector origin = vec(s.origin[i]);
    const KDL::Joint joint(origin, vec(s.axis[i]), KDL::Joint::RotAxis, 1.0, 0.0,
                           with_rotor ? s.rotor_inertia[i] : 0.0, 0.0, 0.0);
    const KDL::RigidBodyInertia inertia(
        s.mass[i], vec(s.com[i]), KDL::RotationalInertia(s.inertia[i][0], s.inertia[i][1], s.inertia[i][2], 0, 0, 0));
    chain.addSegment(KDL::Segment(joint, KDL::Frame(origin), inertia));
  }
  return chain;
}

}  // namespace

struct Solver::Impl {
  Impl(const ChainSpec& s, bool with_rotor)
      : chain(make_chain(s, with_rotor)),
        dyn(chain, vec(s.gravity)),
        q(static_cast<unsigned>(s.dof)),
        qd(static_cast<unsigned>(s.dof)),
        c(static_cast<unsigned>(s.dof)),
        g(static_cast<unsigned>(s.dof)),
        m(static_cast<unsigned>(s.dof)) {}
  KDL::Chain chain;
  KDL::ChainDynParam dyn;
  KDL::JntArray q, qd, c, g;
  KDL::JntSpaceInertiaMatrix m;
};

Solver::Solver(const ChainSpec& spec, bool with_rotor) : impl_(new Impl(spec, with_rotor)), dof_(spec.dof) {}
Solver::~Solver() = default;

int Solver::all_three(const double* q, const double* qd) {
  Impl& k = *impl_;
  for (int i = 0; i < dof_; ++i) {
    k.q(static_cast<unsigned>(i)) = q[i];
    k.qd(static_cast<unsigned>(i)) = qd[i];
  }
  int e = k.dyn.JntToMass(k.q, k.m);
  e |= k.dyn.JntToCoriolis(k.q, k.qd, k.c);
  e |= k.dyn.JntToGravity(k.q, k.g);
  return e;
}

int Solver::mass_only(const double* q) {
  Impl& k = *impl_;
  for (int i = 0; i < dof_; ++i) k.q(static_cast<unsigned>(i)) = q[i];
  return k.dyn.JntToMass(k.q, k.m);
}

int Solver::coriolis_only(const double* q, const double* qd) {
  Impl& k = *impl_;
  for (int i = 0; i < dof_; ++i) {
    k.q(static_cast<unsigned>(i)) = q[i];
    k.qd(static_cast<unsigned>(i)) = qd[i];
  }
  return k.dyn.JntToCoriolis(k.q, k.qd, k.c);
}

int Solver::gravity_only(const double* q) {
  Impl& k = *impl_;
  for (int i = 0; i < dof_; ++i) k.q(static_cast<unsigned>(i)) = q[i];
  return k.dyn.JntToGravity(k.q, k.g);
}

void Solver::mass(double* out) const {
  for (int i = 0; i < dof_; ++i)
    for (int j = 0; j < dof_; ++j) out[i * dof_ + j] = impl_->m(static_cast<unsigned>(i), static_cast<unsigned>(j));
}
void Solver::coriolis(double* out) const {
  for (int i = 0; i < dof_; ++i) out[i] = impl_->c(static_cast<unsigned>(i));
}
void Solver::gravity(double* out) const {
  for (int i = 0; i < dof_; ++i) out[i] = impl_->g(static_cast<unsigned>(i));
}
const void* Solver::result_token() const { return impl_.get(); }

}  // namespace kdl_ref
