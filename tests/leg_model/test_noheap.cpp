// NoHeap: every model call the observer, plant and firmware make runs inside
// untangle_test::NoHeapScope (Eigen's runtime malloc guard).
//
// Eigen's guard is an eigen_assert, and eigen_assert is assert(): in a Release
// build (NDEBUG) it would compile to nothing and this group would prove
// nothing. So this translation unit turns assertions back on for itself. The
// model code is header-only templates, instantiated and inlined here, so the
// checks land in the code under test. GuardIsLive proves that they do, in
// whatever build type, by letting a child process allocate under the guard and
// expecting it to abort.
#undef NDEBUG

#include "leg_test_support.hpp"

#include <csignal>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "no_heap.hpp"

#include <CppUTest/TestHarness.h>

using namespace legtest;

namespace {

template <typename Model> double exercise(const Model& m, const typename Model::Vector& q,
                                          const typename Model::Vector& qd) {
  using T = typename Model::Scalar;
  typename Model::Dynamics d;
  m.dynamics(q, qd, d);
  const auto mm = m.mass_matrix(q);
  const auto g = m.gravity(q);
  const auto dm = m.mass_matrix_partial(q, 1);
  const auto c = untangle::coriolis_matrix(m, q, qd);
  const auto f = m.friction(qd);
  const auto p = m.foot_position(q);
  const auto j = m.foot_jacobian(q);
  const auto k = m.knee_position(q);
  const auto pj = m.point_jacobian(q, 1, untangle::Vec3<T>(T(0.01), T(0.02), T(0.03)));
  const T e = m.kinetic_energy(q, qd) + m.potential_energy(q);
  const auto beta = d.beta();
  // A value from every result, so nothing is optimised away.
  return static_cast<double>(mm.sum() + g.sum() + dm.sum() + c.sum() + f.sum() + p.sum() + j.sum() + k.sum() +
                             pj.sum() + e + beta.sum());
}

}  // namespace

TEST_GROUP(NoHeap){};

TEST(NoHeap, GuardIsLive) {
  {
    untangle_test::NoHeapScope guard;
    CHECK_FALSE(Eigen::internal::is_malloc_allowed());
  }
  CHECK_TRUE(Eigen::internal::is_malloc_allowed());
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    // Child: a dynamic-size Eigen matrix allocates; the guard must abort.
    // Its expected assertion message would only clutter the suite's output.
    const int devnull = open("/dev/null", O_WRONLY);
    if (devnull >= 0) dup2(devnull, STDERR_FILENO);
    untangle_test::NoHeapScope guard;
    Eigen::MatrixXd heap(16, 16);
    heap.setZero();
    _exit(heap.size() == 256 ? 0 : 1);
  }
  CHECK_TRUE(pid > 0);
  int status = 0;
  CHECK_TRUE(waitpid(pid, &status, 0) == pid);
  CHECK_TEXT(WIFSIGNALED(status) && WTERMSIG(status) == SIGABRT,
             "an Eigen heap allocation inside NoHeapScope did not abort: the guard is not active");
}

TEST(NoHeap, ModelsRunWithoutHeap) {
  // Parameter sets are built inside the scope as well: set_params runs at
  // configuration time on the board.
  double sink = 0.0;
  {
    untangle_test::NoHeapScope guard;
    for (Corner c : kCorners) {
      Spirit s;
      CHECK_TRUE(s.set_params(untangle::spirit40_leg_params<double>(c)) == untangle::ParamStatus::kOk);
      Planar p;
      CHECK_TRUE(p.set_params(untangle::spirit40_planar_params<double>(c)) == untangle::ParamStatus::kOk);
      SpiritF sf;
      CHECK_TRUE(sf.set_params(untangle::spirit40_leg_params<float>(c)) == untangle::ParamStatus::kOk);
      PlanarF pf;
      CHECK_TRUE(pf.set_params(untangle::sagittal_leg_params(untangle::spirit40_leg_params<float>(c))) ==
                 untangle::ParamStatus::kOk);
      s.set_gravity(Eigen::Vector3d(0.1, 0.2, -9.8));
      pf.set_gravity(Eigen::Vector3f(0.1f, 0.2f, -9.8f));
      sink += exercise(s, Eigen::Vector3d(0.1, 0.8, 1.4), Eigen::Vector3d(1.0, -2.0, 3.0));
      sink += exercise(p, Eigen::Vector2d(0.8, 1.4), Eigen::Vector2d(-2.0, 3.0));
      sink += exercise(sf, Eigen::Vector3f(0.1f, 0.8f, 1.4f), Eigen::Vector3f(1.0f, -2.0f, 3.0f));
      sink += exercise(pf, Eigen::Vector2f(0.8f, 1.4f), Eigen::Vector2f(-2.0f, 3.0f));
      sink += untangle::sin_cos(sink * 1e-3).sin + static_cast<double>(untangle::exp_neg_unit(0.25f));
    }
  }
  CHECK_TRUE(std::isfinite(sink));
}
