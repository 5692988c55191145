// KDL's ChainIkSolverPos_LMA and ChainIkSolverPos_NR_JL, as a user calls them (kdl_solvers.hpp).
#include "kdl_solvers.hpp"

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>

namespace bench {
namespace {

KDL::Frame frame(const std::array<double, 12>& F) {
  return KDL::Frame(KDL::Rotation(F[0], F[1], F[2], F[4], F[5], F[6], F[8], F[9], F[10]),
                    KDL::Vector(F[3], F[7], F[11]));
}

KDL::Frame frame_of_matrix(const double* T) {
  return KDL::Frame(KDL::Rotation(T[0], T[1], T[2], T[4], T[5], T[6], T[8], T[9], T[10]),
                    KDL::Vector(T[3], T[7], T[11]));
}

KDL::Chain chain_of(const RevoluteChain& plain) {
  KDL::Chain chain;
  chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), frame(plain.F[0])));
  for (std::size_t i = 1; i < plain.F.size(); ++i)
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ), frame(plain.F[i])));
  return chain;
}

KDL::JntArray joints(const std::vector<double>& values) {
  KDL::JntArray q(values.size());
  for (std::size_t i = 0; i < values.size(); ++i) q(i) = values[i];
  return q;
}

}  // namespace

struct KdlSolvers::State {
  explicit State(const RevoluteChain& plain)
      : chain(chain_of(plain)),
        q_min(joints(plain.lower)),
        q_max(joints(plain.upper)),
        fk(chain),
        pinv(chain),
        lma(chain, Eigen::Matrix<double, 6, 1>::Ones(), 1e-12, 500),
        nr_jl(chain, q_min, q_max, fk, pinv, 100, 1e-6),
        q0(chain.getNrOfJoints()),
        q_out(chain.getNrOfJoints()) {}
  KDL::Chain chain;
  KDL::JntArray q_min, q_max;
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainIkSolverVel_pinv pinv;
  KDL::ChainIkSolverPos_LMA lma;
  KDL::ChainIkSolverPos_NR_JL nr_jl;
  KDL::JntArray q0, q_out;

  template <class Solver>
  int solve(Solver& solver, const double* start, const double* T, double* out) {
    const unsigned n = chain.getNrOfJoints();
    for (unsigned i = 0; i < n; ++i) q0(i) = start[i];
    const int code = solver.CartToJnt(q0, frame_of_matrix(T), q_out);
    for (unsigned i = 0; i < n; ++i) out[i] = q_out(i);
    return code;
  }
};

KdlSolvers::KdlSolvers(const RevoluteChain& chain) : state_(std::make_unique<State>(chain)) {}
KdlSolvers::~KdlSolvers() = default;

int KdlSolvers::lma(const double* q0, const double* T, double* q_out) {
  return state_->solve(state_->lma, q0, T, q_out);
}
int KdlSolvers::nr_jl(const double* q0, const double* T, double* q_out) {
  return state_->solve(state_->nr_jl, q0, T, q_out);
}

void KdlSolvers::fk(const double* q, double* T_out) {
  const unsigned n = state_->chain.getNrOfJoints();
  for (unsigned i = 0; i < n; ++i) state_->q0(i) = q[i];
  KDL::Frame F;
  state_->fk.JntToCart(state_->q0, F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T_out[4 * r + c] = F.M(r, c);
    T_out[4 * r + 3] = F.p(r);
  }
  T_out[12] = T_out[13] = T_out[14] = 0.0;
  T_out[15] = 1.0;
}

}  // namespace bench
