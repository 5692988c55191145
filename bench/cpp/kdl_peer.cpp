// Orocos KDL: ChainFkSolverPos_recursive and ChainJntToJacSolver, as a user calls them.
#include <benchmark/benchmark.h>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <map>
#include <memory>

#include "peers.hpp"

namespace bench {
namespace {

struct Peer {
  KDL::Chain chain;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
  std::unique_ptr<KDL::ChainJntToJacSolver> jac;
  KDL::JntArray q;
  KDL::Jacobian J;
  KDL::Frame T;
};

std::map<std::string, Peer>& peers() {
  static std::map<std::string, Peer> all;
  return all;
}

KDL::Frame frame(const std::array<double, 12>& F) {
  return KDL::Frame(KDL::Rotation(F[0], F[1], F[2], F[4], F[5], F[6], F[8], F[9], F[10]),
                    KDL::Vector(F[3], F[7], F[11]));
}

/// ChainJntToJacSolver's reference point is the tip and its axes the base's: the hybrid Jacobian.
void run(benchmark::State& state, Peer* peer) {
  for (unsigned i = 0; i < peer->q.rows(); ++i) peer->q(i) = 0.2 - 0.8 * i / std::max(1u, peer->q.rows() - 1);
  for (auto _ : state) {
    peer->fk->JntToCart(peer->q, peer->T);
    peer->jac->JntToJac(peer->q, peer->J);
    benchmark::DoNotOptimize(peer->J.data.data());
    benchmark::DoNotOptimize(peer->T);
    benchmark::ClobberMemory();
  }
}

}  // namespace

void register_kdl(const std::vector<std::pair<std::string, Chain>>& chains) {
  for (const auto& [name, chain] : chains) {
    Peer& peer = peers()[name];
    peer.chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::Fixed), frame(chain.F[0])));
    for (std::size_t i = 0; i < chain.F.size(); ++i) {
      peer.chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                                         i + 1 < chain.F.size() ? frame(chain.F[i + 1]) : frame(chain.F_end)));
    }
    peer.fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(peer.chain);
    peer.jac = std::make_unique<KDL::ChainJntToJacSolver>(peer.chain);
    peer.q = KDL::JntArray(peer.chain.getNrOfJoints());
    peer.J = KDL::Jacobian(peer.chain.getNrOfJoints());
    Peer* p = &peer;
    benchmark::RegisterBenchmark(("single/hybrid/" + name + "/kdl").c_str(), [p](benchmark::State& s) { run(s, p); });
  }
}

Result kdl_hybrid(const std::string& name, const std::vector<double>& q) {
  Peer& peer = peers().at(name);
  for (std::size_t i = 0; i < q.size(); ++i) peer.q(i) = q[i];
  peer.fk->JntToCart(peer.q, peer.T);
  peer.jac->JntToJac(peer.q, peer.J);
  Result result;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) result.T[4 * r + c] = peer.T.M(r, c);
    result.T[4 * r + 3] = peer.T.p(r);
  }
  result.T[12] = result.T[13] = result.T[14] = 0.0;
  result.T[15] = 1.0;
  const int n = static_cast<int>(q.size());
  result.J.resize(6 * n);
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < n; ++c) result.J[r * n + c] = peer.J(r, c);
  }
  return result;
}

}  // namespace bench
