// Go1Kdl: the Go1 legs as the robot-file converter builds them, against Orocos
// KDL chains built straight from urdfdom's model of the same go1.urdf.
//
// The oracle walks the URDF itself: a KDL::Joint at each revolute joint's
// origin with its axis (kdl_parser's convention: the segment's tip frame is
// the child link's frame, so a link's inertial is taken as written), the
// link's RigidBodyInertia from its <inertial>, and every link fixed to it
// (rotor, foot) as an extra Fixed segment with an identity tip whose inertia
// sits at the fixed joint's origin plus the child's COM: KDL composes them in
// its own spatial algebra, so the parallel-axis folding of the converter is
// not used. Rotor inertia is left out on both sides.
//
// Sagittal (planar) leg: exact, 1e-9 relative, at every corner. The 3-joint
// (spirit3) leg: the converter keeps only the diagonal of each folded link
// (the model's links have principal axes parallel to the joint frame) and
// folding Go1's off-axis rotors and feet creates products of inertia, so the
// spirit3 comparison is exact only for the URDF without those fixed links,
// which the test writes; with them the difference is bounded by the products.
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <sys/stat.h>

#include <Eigen/Core>
#include <console_bridge/console.h>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <kdl/rigidbodyinertia.hpp>
#include <kdl/rotationalinertia.hpp>
#include <kdl/segment.hpp>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "leg_model/planar_leg.hpp"
#include "leg_model/spirit3_leg.hpp"
#include "leg_model/spirit40_params.hpp"
#include "robots/robot_file.hpp"

#include <yaml-cpp/yaml.h>

#include <CppUTest/TestHarness.h>

namespace {

const std::string kSource = UNTANGLE_SOURCE_DIR;
const char* const kUrdfPrefixes[] = {"FL_", "RL_", "FR_", "RR_"};  // Corner order FL, BL, FR, BR
constexpr std::uint32_t kSeed = 20261217u;

KDL::Vector kv(const urdf::Vector3& v) { return KDL::Vector(v.x, v.y, v.z); }

/// The link's <inertial> as KDL's, with its COM shifted by `offset` (the fixed joint's origin).
KDL::RigidBodyInertia inertia_of(const urdf::Link& link, const urdf::Vector3& offset) {
  if (!link.inertial) return KDL::RigidBodyInertia::Zero();
  const urdf::Inertial& i = *link.inertial;
  const KDL::Vector com = kv(i.origin.position) + kv(offset);
  return KDL::RigidBodyInertia(i.mass, com, KDL::RotationalInertia(i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz));
}

/// Appends `link`'s fixed children (recursively) as Fixed segments that keep the frame.
void add_fixed_children(KDL::Chain& ch, const urdf::Link& link, urdf::Vector3 at) {
  for (const urdf::JointSharedPtr& j : link.child_joints) {
    if (j->type != urdf::Joint::FIXED) continue;
    urdf::Vector3 child_at = at;
    child_at.x += j->parent_to_joint_origin_transform.position.x;
    child_at.y += j->parent_to_joint_origin_transform.position.y;
    child_at.z += j->parent_to_joint_origin_transform.position.z;
    for (const urdf::LinkSharedPtr& l : link.child_links) {
      if (l->name != j->child_link_name) continue;
      ch.addSegment(
          KDL::Segment(l->name, KDL::Joint(KDL::Joint::Fixed), KDL::Frame::Identity(), inertia_of(*l, child_at)));
      add_fixed_children(ch, *l, child_at);
    }
  }
}

/// The corner's chain from the trunk: ab/ad, hip, knee, each link with its
/// fixed children. `abad_moves` false: the ab/ad joint is Fixed (the sagittal leg).
KDL::Chain chain_from_urdf(const urdf::ModelInterface& model, const std::string& prefix, bool abad_moves) {
  KDL::Chain ch;
  for (const char* name : {"hip_joint", "thigh_joint", "calf_joint"}) {
    const urdf::JointConstSharedPtr j = model.getJoint(prefix + name);
    CHECK_TRUE(j != nullptr);
    const KDL::Vector origin = kv(j->parent_to_joint_origin_transform.position);
    const bool fixed = !abad_moves && std::string(name) == "hip_joint";
    const KDL::Joint joint =
        fixed ? KDL::Joint(j->name, KDL::Joint::Fixed) : KDL::Joint(j->name, origin, kv(j->axis), KDL::Joint::RotAxis);
    // A Fixed KDL joint sits at the segment's root: the origin goes in the tip frame either way.
    const urdf::LinkConstSharedPtr link = model.getLink(j->child_link_name);
    ch.addSegment(KDL::Segment(link->name, joint, KDL::Frame(origin), inertia_of(*link, urdf::Vector3())));
    add_fixed_children(ch, *link, urdf::Vector3());
  }
  return ch;
}

template <int N> struct Terms {
  Eigen::Matrix<double, N, N> mass;
  Eigen::Matrix<double, N, 1> gravity, coriolis;
};

template <int N>
Terms<N> kdl_terms(const KDL::Chain& chain, const Eigen::Vector3d& g, const Eigen::Matrix<double, N, 1>& q,
                   const Eigen::Matrix<double, N, 1>& qd) {
  KDL::ChainDynParam dyn(chain, KDL::Vector(g.x(), g.y(), g.z()));
  KDL::JntArray kq(N), kqd(N), kg(N), kc(N);
  kq.data = q;
  kqd.data = qd;
  KDL::JntSpaceInertiaMatrix h(N);
  CHECK_TRUE(dyn.JntToMass(kq, h) >= 0);
  CHECK_TRUE(dyn.JntToGravity(kq, kg) >= 0);
  CHECK_TRUE(dyn.JntToCoriolis(kq, kqd, kc) >= 0);
  return Terms<N>{h.data, kg.data, kc.data};
}

template <typename Model> Model without_rotors(typename Model::Params p) {
  for (int i = 0; i < Model::kDof; ++i) p.joints[i].rotor_inertia_kgm2 = 0.0;
  Model m;
  CHECK_TRUE(m.set_params(p) == untangle::ParamStatus::kOk);
  return m;
}

template <typename Model> typename Model::Vector random_q(const Model& m, std::mt19937& rng) {
  typename Model::Vector q;
  for (int i = 0; i < Model::kDof; ++i) {
    const auto& j = m.params().joints[i];
    q(i) = std::uniform_real_distribution<double>(j.q_min_rad, j.q_max_rad)(rng);
  }
  return q;
}

template <typename Model> typename Model::Vector random_qd(std::mt19937& rng) {
  typename Model::Vector qd;
  for (int i = 0; i < Model::kDof; ++i) qd(i) = std::uniform_real_distribution<double>(-15.0, 15.0)(rng);
  return qd;
}

/// max |a - b| / max(|b|, floor), over the entries.
template <typename A, typename B> double relative_diff(const A& a, const B& b, double floor) {
  return (a - b).cwiseAbs().maxCoeff() / std::fmax(b.cwiseAbs().maxCoeff(), floor);
}

struct Worst {
  double mass = 0, gravity = 0, coriolis = 0;
};

/// The model against KDL at `samples` random states within the joint limits.
template <typename Model> Worst compare(const Model& m, const KDL::Chain& chain, std::uint32_t seed, int samples) {
  std::mt19937 rng(seed);
  Worst w;
  for (int s = 0; s < samples; ++s) {
    const typename Model::Vector q = random_q(m, rng);
    const typename Model::Vector qd = random_qd<Model>(rng);
    const Terms<Model::kDof> k = kdl_terms<Model::kDof>(chain, m.params().gravity_mps2, q, qd);
    typename Model::Dynamics d;
    m.dynamics(q, qd, d);
    w.mass = std::fmax(w.mass, relative_diff(d.mass, k.mass, 1e-6));
    w.gravity = std::fmax(w.gravity, relative_diff(d.gravity, k.gravity, 1e-3));
    w.coriolis = std::fmax(w.coriolis, relative_diff(d.coriolis, k.coriolis, 1e-3));
  }
  return w;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// go1.urdf without its rotor links and with massless feet: no off-axis fixed child anywhere on a leg.
std::string urdf_without_offaxis_children(std::string text) {
  for (const char* corner : {"FL", "FR", "RL", "RR"}) {
    for (const char* part : {"thigh_rotor", "calf_rotor"}) {
      const std::string name = std::string(corner) + "_" + part;
      const std::size_t j = text.find("  <joint name=\"" + name + "_joint\"");
      const std::size_t l_end = text.find("</link>", text.find("<link name=\"" + name + "\"")) + 8;
      CHECK_TRUE(j != std::string::npos);
      text.erase(j, l_end - j);
    }
  }
  std::size_t at = 0;
  while ((at = text.find("<mass value=\"0.06\"/>", at)) != std::string::npos)
    text.replace(at, 20, "<mass value=\"1e-12\"/>");
  return text;
}

}  // namespace

TEST_GROUP(Go1Kdl){};

// The leg the plant simulates: hip and knee about y, ab/ad held at 0. Exact.
TEST(Go1Kdl, SagittalLegEveryCorner) {
  const untangle::robots::RobotDescription d = untangle::robots::load_robot_file(kSource + "/robots/go1/go1.yaml");
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(kSource + "/robots/go1/go1.urdf");
  CHECK_TRUE(model != nullptr);
  for (std::size_t c = 0; c < 4; ++c) {
    const auto m = without_rotors<untangle::PlanarLeg<double>>(untangle::sagittal_leg_params(d.legs[c]));
    const Worst w =
        compare(m, chain_from_urdf(*model, kUrdfPrefixes[c], false), kSeed + static_cast<std::uint32_t>(c), 24);
    std::printf("\n  Go1 %s sagittal vs KDL, max relative |dM| %.2g |dG| %.2g |dCqd| %.2g", kUrdfPrefixes[c], w.mass,
                w.gravity, w.coriolis);
    CHECK_TRUE(w.mass <= 1e-9);
    CHECK_TRUE(w.gravity <= 1e-9);
    CHECK_TRUE(w.coriolis <= 1e-9);
  }
}

// All three joints, on the URDF whose legs carry no off-axis fixed links:
// exact (1e-9 relative) at every corner: axes, origins, frames, mirroring.
TEST(Go1Kdl, Spirit3LegWithoutOffAxisChildren) {
  ::mkdir(ROBOTS_TEST_TMP, 0755);
  const std::string dir = std::string(ROBOTS_TEST_TMP) + "/";
  std::ofstream(dir + "go1_bare.urdf") << urdf_without_offaxis_children(read_text(kSource + "/robots/go1/go1.urdf"));
  std::string sidecar = read_text(kSource + "/robots/go1/go1.yaml");
  sidecar.replace(sidecar.find("file: go1.urdf"), 14, "file: go1_bare.urdf");
  std::ofstream(dir + "go1_bare.yaml") << sidecar;
  const untangle::robots::RobotDescription d = untangle::robots::load_robot_file(dir + "go1_bare.yaml");
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(dir + "go1_bare.urdf");
  CHECK_TRUE(model != nullptr);
  for (std::size_t c = 0; c < 4; ++c) {
    const auto m = without_rotors<untangle::Spirit3Leg<double>>(d.legs[c]);
    const Worst w =
        compare(m, chain_from_urdf(*model, kUrdfPrefixes[c], true), kSeed + 10 + static_cast<std::uint32_t>(c), 24);
    std::printf("\n  Go1 (bare) %s spirit3 vs KDL, max relative |dM| %.2g |dG| %.2g |dCqd| %.2g", kUrdfPrefixes[c],
                w.mass, w.gravity, w.coriolis);
    CHECK_TRUE(w.mass <= 1e-9);
    CHECK_TRUE(w.gravity <= 1e-9);
    CHECK_TRUE(w.coriolis <= 1e-9);
  }
}

// The full Go1 in 3D: gravity is exact (it sees masses and COMs only, which
// folding keeps); M and C differ by the dropped products of inertia of the
// folded links, a few per cent of the smallest link inertia at most.
TEST(Go1Kdl, Spirit3LegFull) {
  const untangle::robots::RobotDescription d = untangle::robots::load_robot_file(kSource + "/robots/go1/go1.yaml");
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(kSource + "/robots/go1/go1.urdf");
  CHECK_TRUE(model != nullptr);
  for (std::size_t c = 0; c < 4; ++c) {
    const auto m = without_rotors<untangle::Spirit3Leg<double>>(d.legs[c]);
    const Worst w =
        compare(m, chain_from_urdf(*model, kUrdfPrefixes[c], true), kSeed + 20 + static_cast<std::uint32_t>(c), 24);
    std::printf("\n  Go1 %s spirit3 vs KDL, max relative |dM| %.2g |dG| %.2g |dCqd| %.2g", kUrdfPrefixes[c], w.mass,
                w.gravity, w.coriolis);
    CHECK_TRUE(w.gravity <= 1e-9);
    CHECK_TRUE(w.mass <= 0.05);
    CHECK_TRUE(w.coriolis <= 0.05);
  }
}

/// The first use of yaml-cpp, urdfdom and console_bridge builds lasting
/// statics; run it before the tests so the leak detector does not blame the first test.
void untangle_test_warmup() {
  (void)untangle::robots::load_robot_file(kSource + "/robots/go1/go1.yaml");
  (void)untangle::robots::load_robot_file(kSource + "/robots/spirit40.yaml");
  console_bridge::noOutputHandler();
  (void)urdf::parseURDF("<robot>");  // a parse failure: console_bridge's log path
  console_bridge::restorePreviousOutputHandler();
  try {
    (void)YAML::Load("a: !!float 12\nb: !foo 2\n");  // yaml-cpp's tag handling
  } catch (const YAML::Exception&) {
  }
}
