// Pinocchio: FK and frame Jacobians, as a user calls them.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/model.hpp>
#include <pinocchio/parsers/urdf.hpp>

#include "peers.hpp"

namespace bench {
namespace {

struct Peer {
  pinocchio::Model model;
  std::unique_ptr<pinocchio::Data> data;
  pinocchio::FrameIndex tip = 0;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J;
  std::vector<pinocchio::FrameIndex> links;  // the frame of each moving joint's child link
  std::vector<Eigen::Matrix<double, 6, Eigen::Dynamic>> J_links;
};

std::map<std::string, Peer>& peers() {
  static std::map<std::string, Peer> all;
  return all;
}

pinocchio::SE3 se3(const std::array<double, 12>& F) {
  Eigen::Matrix3d R;
  R << F[0], F[1], F[2], F[4], F[5], F[6], F[8], F[9], F[10];
  return pinocchio::SE3(R, Eigen::Vector3d(F[3], F[7], F[11]));
}

void add(const std::string& name, pinocchio::Model model, const std::string& tip) {
  Peer& peer = peers()[name];
  peer.model = std::move(model);
  peer.data = std::make_unique<pinocchio::Data>(peer.model);
  peer.tip = peer.model.getFrameId(tip);
  peer.J.setZero(6, peer.model.nv);
}

/// The URDF's model with every joint outside base..tip locked at 0 (the Panda's fingers).
pinocchio::Model urdf_model(const std::string& file, const std::vector<std::string>& keep) {
  pinocchio::Model full;
  pinocchio::urdf::buildModel(file, full);
  std::vector<pinocchio::JointIndex> locked;
  for (pinocchio::JointIndex j = 1; j < full.joints.size(); ++j) {
    if (std::find(keep.begin(), keep.end(), full.names[j]) == keep.end()) locked.push_back(j);
  }
  return pinocchio::buildReducedModel(full, locked, pinocchio::neutral(full));
}

pinocchio::Model chain_model(const Chain& chain) {
  pinocchio::Model model;
  pinocchio::JointIndex parent = 0;
  for (std::size_t i = 0; i < chain.F.size(); ++i) {
    parent = model.addJoint(parent, pinocchio::JointModelRZ(), se3(chain.F[i]), "j" + std::to_string(i + 1));
  }
  model.addFrame(pinocchio::Frame("tip", parent, se3(chain.F_end), pinocchio::OP_FRAME));
  return model;
}

/// The frames of the links that the moving joints carry: a URDF's link frames, a chain's joint frames.
void find_links(Peer& peer) {
  peer.links.clear();
  for (pinocchio::JointIndex j = 1; j < peer.model.joints.size(); ++j) {
    pinocchio::FrameIndex found = 0;
    for (pinocchio::FrameIndex f = 0; f < peer.model.frames.size(); ++f) {
      const pinocchio::Frame& frame = peer.model.frames[f];
      if (frame.parentJoint == j && (frame.type == pinocchio::BODY || frame.type == pinocchio::JOINT) &&
          frame.placement.isIdentity()) {
        found = f;
        if (frame.type == pinocchio::BODY) break;
      }
    }
    if (found == 0) {  // a chain built joint by joint: add a frame on the joint
      found = peer.model.addFrame(
          pinocchio::Frame("link" + std::to_string(j), j, pinocchio::SE3::Identity(), pinocchio::OP_FRAME));
      peer.data = std::make_unique<pinocchio::Data>(peer.model);
    }
    peer.links.push_back(found);
  }
  peer.J_links.assign(peer.links.size(), Eigen::Matrix<double, 6, Eigen::Dynamic>::Zero(6, peer.model.nv));
}

/// Every link's hybrid Jacobian, as a user of Pinocchio asks for them.
void all_links(Peer& peer, const Eigen::VectorXd& q) {
  pinocchio::computeJointJacobians(peer.model, *peer.data, q);
  pinocchio::updateFramePlacements(peer.model, *peer.data);
  for (std::size_t k = 0; k < peer.links.size(); ++k) {
    peer.J_links[k].setZero();
    pinocchio::getFrameJacobian(peer.model, *peer.data, peer.links[k], pinocchio::LOCAL_WORLD_ALIGNED, peer.J_links[k]);
  }
}

void run(benchmark::State& state, Peer* peer, pinocchio::ReferenceFrame frame, bool jacobian) {
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(peer->model.nq, 0.2, -0.6);
  for (auto _ : state) {
    if (jacobian) {
      pinocchio::computeFrameJacobian(peer->model, *peer->data, q, peer->tip, frame, peer->J);
    } else {
      pinocchio::framesForwardKinematics(peer->model, *peer->data, q);
    }
    benchmark::DoNotOptimize(peer->J.data());
    benchmark::DoNotOptimize(peer->data->oMf[peer->tip]);
    benchmark::ClobberMemory();
  }
}

}  // namespace

void register_pinocchio(const std::string& urdf_dir, const std::vector<std::pair<std::string, Chain>>& chains) {
  add("ur5",
      urdf_model(urdf_dir + "/ur5.urdf", {"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
                                          "wrist_2_joint", "wrist_3_joint"}),
      "tool0");
  std::vector<std::string> arm;
  for (int i = 1; i <= 7; ++i) arm.push_back("panda_joint" + std::to_string(i));
  add("panda", urdf_model(urdf_dir + "/panda.urdf", arm), "panda_link8");
  for (const auto& [name, chain] : chains) add(name, chain_model(chain), "tip");
  for (auto& [name, peer] : peers()) {
    Peer* p = &peer;
    benchmark::RegisterBenchmark(("single/hybrid/" + name + "/pinocchio").c_str(),
                                 [p](benchmark::State& s) { run(s, p, pinocchio::LOCAL_WORLD_ALIGNED, true); });
    benchmark::RegisterBenchmark(("single/space/" + name + "/pinocchio").c_str(),
                                 [p](benchmark::State& s) { run(s, p, pinocchio::WORLD, true); });
    benchmark::RegisterBenchmark(("single/fk/" + name + "/pinocchio").c_str(),
                                 [p](benchmark::State& s) { run(s, p, pinocchio::WORLD, false); });
  }
}

void register_pinocchio_links(const std::vector<std::string>& models) {
  for (const std::string& name : models) {
    Peer* p = &peers().at(name);
    find_links(*p);
    benchmark::RegisterBenchmark(("links/hybrid/" + name + "/pinocchio").c_str(), [p](benchmark::State& s) {
      const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(p->model.nq, 0.2, -0.6);
      for (auto _ : s) {
        all_links(*p, q);
        benchmark::DoNotOptimize(p->J_links.back().data());
        benchmark::ClobberMemory();
      }
    });
  }
}

std::vector<double> pinocchio_links(const std::string& name, const std::vector<double>& q_in) {
  Peer& peer = peers().at(name);
  all_links(peer, Eigen::Map<const Eigen::VectorXd>(q_in.data(), q_in.size()));
  const std::size_t n = std::size_t(peer.model.nv);
  std::vector<double> out(peer.links.size() * 6 * n);
  for (std::size_t k = 0; k < peer.links.size(); ++k) {
    Eigen::Map<Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>>(out.data() + k * 6 * n, 6, n) =
        peer.J_links[k];
  }
  return out;
}

Result pinocchio_hybrid(const std::string& name, const std::vector<double>& q_in) {
  Peer& peer = peers().at(name);
  const Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(q_in.data(), q_in.size());
  pinocchio::computeFrameJacobian(peer.model, *peer.data, q, peer.tip, pinocchio::LOCAL_WORLD_ALIGNED, peer.J);
  Result result;
  Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(result.T.data()) =
      peer.data->oMf[peer.tip].toHomogeneousMatrix();
  result.J.resize(6 * peer.model.nv);
  Eigen::Map<Eigen::Matrix<double, 6, Eigen::Dynamic, Eigen::RowMajor>>(result.J.data(), 6, peer.model.nv) = peer.J;
  return result;
}

}  // namespace bench
