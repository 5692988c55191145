// MuJoCo: every link's Jacobian, as a user calls it (mj_kinematics, mj_comPos, then mj_jacSite
// of each link's site). The chain is written as MJCF: one body per joint at its joint frame,
// a hinge about local z, and a site at the link frame's origin.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include "peers.hpp"

namespace bench {
namespace {

struct Peer {
  mjModel* model = nullptr;
  mjData* data = nullptr;
  std::vector<double> jacp, jacr;  // one link's 3 x nv blocks, row-major
  std::vector<double> J_links;     // (links, 6, nv) row-major, order (v, omega)
};

std::map<std::string, Peer>& peers() {
  static std::map<std::string, Peer> all;
  return all;
}

std::string number(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", x);
  return text;
}

/// The chain as MJCF: body i at F_i from body i - 1 (its x and y axes, the first two columns of
/// F_i's rotation), a hinge about its z, a site at the link origin and a unit mass to satisfy
/// the compiler (inertia plays no part in kinematics).
std::string mjcf(const Chain& chain) {
  std::ostringstream xml;
  xml << "<mujoco model=\"chain\"><compiler angle=\"radian\" autolimits=\"true\"/><worldbody>\n";
  for (std::size_t i = 0; i < chain.F.size(); ++i) {
    const std::array<double, 12>& F = chain.F[i];
    xml << "<body name=\"b" << i + 1 << "\" pos=\"" << number(F[3]) << " " << number(F[7]) << " " << number(F[11])
        << "\" xyaxes=\"" << number(F[0]) << " " << number(F[4]) << " " << number(F[8]) << " " << number(F[1]) << " "
        << number(F[5]) << " " << number(F[9]) << "\">\n";
    xml << "<joint name=\"j" << i + 1 << "\" type=\"hinge\" axis=\"0 0 1\"/>\n";
    const std::array<double, 3> origin =
        i < chain.link_origin.size() ? chain.link_origin[i] : std::array<double, 3>{0, 0, 0};
    xml << "<site name=\"s" << i + 1 << "\" pos=\"" << number(origin[0]) << " " << number(origin[1]) << " "
        << number(origin[2]) << "\"/>\n";
    xml << "<inertial pos=\"0 0 0\" mass=\"1\" diaginertia=\"0.01 0.01 0.01\"/>\n";
  }
  for (std::size_t i = 0; i < chain.F.size(); ++i) xml << "</body>";
  xml << "\n</worldbody></mujoco>\n";
  return xml.str();
}

/// Every link's hybrid Jacobian, at its link origin and world-aligned.
void all_links(Peer& peer, const double* q) {
  const mjModel* m = peer.model;
  mjData* d = peer.data;
  mju_copy(d->qpos, q, m->nq);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  for (int s = 0; s < m->nsite; ++s)
    mj_jacSite(m, d, peer.J_links.data() + 6 * m->nv * s, peer.J_links.data() + 6 * m->nv * s + 3 * m->nv, s);
}

}  // namespace

void register_mujoco_links(const std::vector<std::pair<std::string, Chain>>& chains) {
  for (const auto& [name, chain] : chains) {
    char error[1000] = "";
    mjSpec* spec = mj_parseXMLString(mjcf(chain).c_str(), nullptr, error, sizeof error);
    mjModel* model = spec ? mj_compile(spec, nullptr) : nullptr;
    if (!model) {
      throw std::runtime_error("diffkin_bench: MuJoCo refused the chain " + name + ": " +
                               (spec ? mjs_getError(spec) : error));
    }
    mj_deleteSpec(spec);
    Peer& peer = peers()[name];
    peer.model = model;
    peer.data = mj_makeData(model);
    peer.J_links.assign(std::size_t(6 * model->nv * model->nsite), 0.0);
    Peer* p = &peer;
    benchmark::RegisterBenchmark(("links/hybrid/" + name + "/mujoco").c_str(), [p](benchmark::State& s) {
      std::vector<double> q(std::size_t(p->model->nq));
      for (std::size_t k = 0; k < q.size(); ++k)
        q[k] = 0.2 - 0.8 * double(k) / double(std::max<std::size_t>(q.size() - 1, 1));
      for (auto _ : s) {
        all_links(*p, q.data());
        benchmark::DoNotOptimize(p->J_links.data());
        benchmark::ClobberMemory();
      }
    });
  }
}

std::vector<double> mujoco_links(const std::string& name, const std::vector<double>& q) {
  Peer& peer = peers().at(name);
  all_links(peer, q.data());
  return peer.J_links;
}

}  // namespace bench
