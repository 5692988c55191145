// diffkin::Robot: an immutable serial chain, its forward kinematics and its Jacobians.
// Conventions (twist order, frames, DH, the canonical chain): spec/CONVENTIONS.md.
// The declarations and their documentation; the bodies are in detail/, included at the end:
// the compilation of DH and PoE descriptions in compile_dh.inl and compile_poe.inl, the
// batches' split over packs and threads in batch.inl, the rest in robot.inl.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "dh.hpp"
#include "joint.hpp"
#include "kernel/buffers.hpp"
#include "kernel/chain.hpp"
#include "kernel/link_frames.hpp"
#include "poe.hpp"
#include "se3.hpp"
#include "simd.hpp"
#include "types.hpp"

namespace diffkin {

/// A joint that follows another: q_follower = multiplier * q_leader + offset (URDF <mimic>).
struct Mimic {
  /// The leader: its chain index 0..chain_size()-1 for a joint of the chain, or
  /// chain_size() + j for off-chain joint j (Robot::off_chain()[j]).
  int leader = -1;
  double multiplier = 1.0;
  double offset = 0.0;  // rad or m, by the follower's type
};

/// A joint off the chain that leads followers on it (spec/CONVENTIONS.md §6.5), such as the
/// other finger of a gripper: an entry of q that moves the chain only through its followers.
/// Its name is unique among all the robot's joint names; limits in rad or m (infinite when
/// absent).
struct OffChainJoint {
  std::string name;
  JointType type = JointType::Revolute;  // Revolute or Prismatic
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};

/// What a model says about one joint of the chain besides its motion: a name, limits
/// (rad or m; infinite when absent) and, for a follower, whom it follows.
struct JointInfo {
  std::string name;
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  std::optional<Mimic> mimic;
};

/// One joint of the canonical chain (spec/CONVENTIONS.md §6.3): the fixed transform F from
/// the previous joint frame to this one, the joint's motion about its local z axis, and L
/// from this joint frame to link frame i (§6.6).
struct ChainJoint {
  Eigen::Isometry3d F = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d L = Eigen::Isometry3d::Identity();
  JointType type = JointType::Revolute;
  double pitch = 0.0;  // m/rad, Screw joints only
};

/// A link of a URDF that hangs from a chain link through fixed joints only (spec/CONVENTIONS.md
/// §6.7): its name, the link it hangs from (0 the base, i link i) and T_link_frame.
struct NamedFrame {
  std::string name;
  int link = 0;
  Eigen::Isometry3d T_link_frame = Eigen::Isometry3d::Identity();
};

/// A frame fixed on a link of one robot (spec/CONVENTIONS.md §6.7): T_w_f(q) = frames(q)[link]
/// T_link_frame. Made by Robot::frame, which checks it, and read by Robot::jacobians.
class FrameOnLink {
 public:
  /// The link it is fixed on: 0 the base, i in 1..chain_size() link i.
  int link() const { return link_; }
  /// Its pose in the link's frame.
  Eigen::Isometry3d T_link_frame() const;

 private:
  friend class Robot;
  FrameOnLink(int link, const Eigen::Isometry3d& T_link_frame) : link_(link), T_link_frame_(T_link_frame) {}
  int link_;
  kernel::Rigid T_link_frame_;
};

class Robot;

/// Per-evaluation buffers for one Robot, reused across calls so that fk and jacobian
/// allocate nothing. One Workspace belongs to one thread at a time.
class Workspace {
 public:
  explicit Workspace(const Robot& robot);

  /// The number of chain joints this workspace was made for.
  int chain_size() const { return buffers_.chain_size(); }

  /// The end-effector pose T_w_e of the latest fk or jacobian call on this workspace.
  Eigen::Matrix4d end_effector() const;

 private:
  friend class Robot;
  kernel::SingleBuffers buffers_;  // the joints' values, sines and cosines, world axes and origins, columns, T_w_e
  kernel::LinkBuffers links_;      // the link walk: space columns in rows of joints, link poses (jacobians)
};

/// An immutable serial manipulator, compiled from any description into the canonical chain
/// T(q) = F_1 J_1(q_1) ... F_n J_n(q_n) F_{n+1} (spec/CONVENTIONS.md §6.3). Safe to share
/// between threads; every evaluation takes the caller's Workspace.
class Robot {
 public:
  /// A robot from DH rows (angles in radians) in the given convention, with optional base
  /// and tool: T = base A_1 ... A_n tool. Throws Error (non_finite, unknown_joint_type,
  /// not_rigid, empty_chain) naming the field, e.g. "dh.joints[2].alpha".
  static Robot from_dh(const std::vector<DHJoint>& joints, DHConvention convention,
                       const Eigen::Matrix4d& base = Eigen::Matrix4d::Identity(),
                       const Eigen::Matrix4d& tool = Eigen::Matrix4d::Identity());

  /// A robot from n screws (rows (omega, v)) and the home pose M, in space or body form
  /// (spec/CONVENTIONS.md §6.1), with optional base and tool: T = base T_poe(q) tool.
  /// Throws Error (non_finite, bad_screw_axis, bad_prismatic_axis, not_rigid, empty_chain)
  /// naming the field, e.g. "poe.screws[1]".
  static Robot from_poe(const Screws& screws, const Eigen::Matrix4d& M, PoeForm form,
                        const Eigen::Matrix4d& base = Eigen::Matrix4d::Identity(),
                        const Eigen::Matrix4d& tool = Eigen::Matrix4d::Identity());

  /// A robot from its canonical chain: T(q) = base F_1 J_1(q_1) ... F_n J_n(q_n) F_end tool.
  /// Throws Error (empty_chain, not_rigid, non_finite).
  static Robot from_chain(const std::vector<ChainJoint>& joints, const Eigen::Isometry3d& F_end,
                          const Eigen::Matrix4d& base = Eigen::Matrix4d::Identity(),
                          const Eigen::Matrix4d& tool = Eigen::Matrix4d::Identity());

  /// This robot between a further base and tool: T'(q) = base T(q) tool.
  /// Throws Error (not_rigid, non_finite) naming "base" or "tool".
  Robot with_base_tool(const Eigen::Matrix4d& base, const Eigen::Matrix4d& tool) const;

  /// The same robot with names, limits and mimic relations for its chain joints, one
  /// JointInfo per chain joint (chain_size()), and the off-chain joints that lead some of
  /// them (a Mimic's leader chain_size() + j is off_chain[j]). The joint variables (dof(),
  /// the entries of q) are then the chain's independent joints and the off-chain joints, in
  /// chain order, each off-chain joint at the place of its first follower; off_chain() keeps
  /// that order, and the leaders of the mimics are renumbered to it. An empty chain-joint
  /// name becomes "joint<i + 1>". Throws Error naming the joint, e.g. "off_chain[0]
  /// (\"finger\")": wrong_shape (not one JointInfo per chain joint), missing_field (an
  /// off-chain joint without a name), duplicate_name (over chain and off-chain joints alike),
  /// unknown_joint_type (an off-chain joint neither revolute nor prismatic), bad_limits,
  /// bad_mimic (a leader that is missing, the follower itself or itself a follower; an
  /// off-chain joint that leads no chain joint), non_finite (a mimic's multiplier or offset).
  Robot with_joint_info(std::vector<JointInfo> info, std::vector<OffChainJoint> off_chain = {}) const;

  /// The number of joint variables n: the length of q and the columns of J (spec/CONVENTIONS.md
  /// §6.5): the chain's independent joints and the off-chain joints.
  int dof() const { return static_cast<int>(variables_.size()); }

  /// The number of moving joints in the chain (chain joints i), followers (mimic joints) included.
  int chain_size() const { return static_cast<int>(links_.size()); }

  /// Whether some chain joint follows another joint (a mimic joint): then q_chain = E q + c
  /// (spec/CONVENTIONS.md §6.5) and the closed forms of J-dot and the Hessian do not apply.
  bool has_followers() const { return has_followers_; }

  /// Names, limits and mimic relations of the chain joints, indexed by chain joint i
  /// (chain_size() entries).
  const std::vector<JointInfo>& joint_info() const { return joints_; }

  /// The off-chain joints that lead followers of the chain, in the order of their joint
  /// variables (each at its first follower's place); a Mimic's leader chain_size() + j is
  /// off_chain()[j].
  const std::vector<OffChainJoint>& off_chain() const { return off_chain_; }

  /// Chain joint i's type, i in [0, chain_size()).
  JointType chain_joint_type(int i) const { return links_.at(i).type; }
  /// Chain joint i's pitch (m/rad; 0 unless Screw), i in [0, chain_size()).
  double chain_joint_pitch(int i) const { return links_.at(i).pitch; }

  /// The chain index of joint variable k in [0, dof()), or -1 for an off-chain joint.
  int variable_chain_index(int k) const;
  /// The name of joint variable k (entry k of q).
  const std::string& variable_name(int k) const;
  /// The type of joint variable k: its chain joint's, or its off-chain joint's.
  JointType variable_type(int k) const;
  /// The pitch of joint variable k (m/rad; 0 unless a Screw chain joint, 0 off the chain).
  double variable_pitch(int k) const;
  /// The lower limit of joint variable k (rad or m; -inf when unlimited).
  double variable_lower(int k) const;
  /// The upper limit of joint variable k (rad or m; inf when unlimited).
  double variable_upper(int k) const;
  /// The name of a mimic's leader: a chain joint's or an off-chain joint's.
  const std::string& leader_name(const Mimic& mimic) const;

  /// The robot's name ("" when none was given).
  const std::string& name() const { return name_; }

  /// A copy of this robot with another name.
  Robot with_name(std::string name) const;

  /// The names of the base and the link frames (spec/CONVENTIONS.md §6.7), chain_size() + 1:
  /// link_names()[i] names frames(q)[i]. "base", "link1", ... unless a URDF named them.
  const std::vector<std::string>& link_names() const { return link_names_; }

  /// The frames a URDF hangs from the chain's links through fixed joints (none otherwise).
  const std::vector<NamedFrame>& named_frames() const { return named_frames_; }

  /// The same robot with other link names (chain_size() + 1) and named frames. Throws Error
  /// (wrong_shape, duplicate_name, out_of_range, not_rigid, non_finite) naming the entry.
  Robot with_frames(std::vector<std::string> link_names, std::vector<NamedFrame> named_frames) const;

  /// The frame of link `link` (0 the base, 1..chain_size() the links) moved by T_link_frame.
  /// Throws Error(out_of_range, not_rigid, non_finite).
  FrameOnLink frame(int link, const Eigen::Isometry3d& T_link_frame = Eigen::Isometry3d::Identity()) const;

  /// The frame of the link or named frame `name`, moved by T_frame_f: T_w_f = T_w_name T_frame_f.
  /// Throws Error(not_in_chain) listing the names, or (not_rigid, non_finite).
  FrameOnLink frame(const std::string& name, const Eigen::Isometry3d& T_frame_f = Eigen::Isometry3d::Identity()) const;

  /// A point fixed on the link or named frame `name`, given in that frame's coordinates.
  FrameOnLink point(const std::string& name, const Eigen::Vector3d& p) const;

  /// The link frames 1..chain_size(), the frames jacobians() gives by default.
  std::vector<FrameOnLink> link_frames() const;

  /// The Jacobians of several frames on links from one walk of the chain (spec/CONVENTIONS.md
  /// §6.7), row-major (count, 6, dof) at J_out, and, unless null, their poses row-major
  /// (count, 4, 4) at T_out. Allocation-free. Throws Error(q_shape, non_finite, wrong_shape,
  /// out_of_range).
  void jacobians(const Eigen::Ref<const Eigen::VectorXd>& q, Frame frame, Workspace& ws,
                 const std::vector<FrameOnLink>& frames, double* J_out, double* T_out = nullptr,
                 Order order = Order::WV) const;

  /// The same for N configurations: Q row-major (N, dof), J_out row-major (N, count, 6, dof),
  /// T_out (N, count, 4, 4) unless null; `threads` threads (0: all of ThreadPool::shared()).
  /// Throws Error(non_finite, out_of_range) naming the configuration and joint.
  void jacobians_batch(const double* Q, std::size_t N, Frame frame, const std::vector<FrameOnLink>& frames,
                       double* J_out, double* T_out = nullptr, Order order = Order::WV, int threads = 0) const;

  /// The end-effector pose T_w_e(q) and the Jacobian in `frame` from one evaluation: J as in
  /// jacobian(), the pose returned. Allocation-free. Throws Error(q_shape, non_finite, out_of_range, wrong_shape).
  template <class Derived>
  Eigen::Matrix4d fk_jacobian(const Eigen::Ref<const Eigen::VectorXd>& q, Frame frame, Workspace& ws,
                              const Eigen::MatrixBase<Derived>& J_out, Order order = Order::WV) const;

  /// The base transform T_w_base and the tool transform (identity when none was given).
  const Eigen::Matrix4d& base() const { return base_; }
  const Eigen::Matrix4d& tool() const { return tool_; }

  /// The end-effector pose T_w_e(q), 4x4. q: dof joint values (rad, m for prismatic).
  /// Allocation-free. Throws Error(q_shape, non_finite, out_of_range, wrong_shape).
  Eigen::Matrix4d fk(const Eigen::Ref<const Eigen::VectorXd>& q, Workspace& ws) const;

  /// The base and the link frame of each chain joint in world coordinates, chain_size() + 1
  /// poses (spec/CONVENTIONS.md §6.6). Allocates the returned vector.
  std::vector<Eigen::Matrix4d> frames(const Eigen::Ref<const Eigen::VectorXd>& q, Workspace& ws) const;

  /// The 6 x n geometric Jacobian in `frame` (Space: Js, Body: Jb, Hybrid: world-aligned at
  /// the end effector; spec/CONVENTIONS.md §4), rows in `order`, written into J (6 x dof,
  /// any Eigen dense expression that can be written to, e.g. a Matrix<double, 6, Dynamic>
  /// or a row-major Map). Columns per radian (per metre for prismatic joints).
  /// Allocation-free. Throws Error(q_shape, non_finite, out_of_range, wrong_shape).
  template <class Derived>
  void jacobian(const Eigen::Ref<const Eigen::VectorXd>& q, Frame frame, Workspace& ws,
                const Eigen::MatrixBase<Derived>& J_out, Order order = Order::WV) const;

  /// FK of N configurations at once: Q row-major (N, dof), T_out row-major (N, 4, 4).
  /// SIMD across configurations (simd_level()), `threads` threads (0: all of
  /// ThreadPool::shared(), set_threads). Equals fk() to 1e-12.
  /// Throws Error(non_finite, out_of_range) naming the configuration and joint.
  void fk_batch(const double* Q, std::size_t N, double* T_out, int threads = 0) const;

  /// Jacobians of N configurations at once: Q row-major (N, dof), J_out row-major
  /// (N, 6, dof), and, unless null, T_out row-major (N, 4, 4). SIMD across configurations
  /// (simd_level()), `threads` threads (0: all of ThreadPool::shared(), set_threads). Equals
  /// jacobian() to 1e-12.
  /// Throws Error(non_finite, out_of_range) naming the configuration and joint.
  void jacobian_batch(const double* Q, std::size_t N, Frame frame, double* J_out, double* T_out = nullptr,
                      Order order = Order::WV, int threads = 0) const;

  /// The screws of the chain joints at home, one row (omega, v) each (chain_size() rows):
  /// in the base frame (Space) or in the home end-effector frame before the tool (Body).
  Screws screws(PoeForm form) const;

  /// The world poses of the chain's joint frames at q = 0, then the end-effector pose
  /// T(0): chain_size() + 1 poses. Joint values are all zero, mimic offsets not applied.
  std::vector<Eigen::Matrix4d> chain_frames_home() const;

  /// The home pose M of the PoE form: T(0) = base M tool.
  Eigen::Matrix4d home() const;

  /// The same robot described by PoE screws in the given form, with the same base and tool.
  Robot to_poe(PoeForm form) const;

 private:
  struct Link {
    Eigen::Isometry3d F;  // fixed transform from the previous joint frame to this joint frame
    Eigen::Isometry3d L;  // this joint frame to link frame i (spec/CONVENTIONS.md §6.6)
    JointType type;
    double pitch;
    int variable = 0;  // the entry of q that drives this joint
    double multiplier = 1.0;  // joint value = multiplier * q[variable] + offset
    double offset = 0.0;
  };

  Robot() = default;

  /// Every factory ends here: default names and no limits or mimics.
  Robot finish() const;

  /// A frame with z along the unit `direction` and origin at `point`.
  static Eigen::Isometry3d frame_on_axis(const Eigen::Vector3d& direction, const Eigen::Vector3d& point);

  /// Each chain joint's value from q (dof entries): multiplier * q[variable] + offset.
  void joint_values(const double* q, double* value) const;

  void check_frames(const std::vector<FrameOnLink>& frames) const;

  /// The largest joint value in magnitude (spec/CONVENTIONS.md §8.1): beyond it a pose may
  /// overflow to infinity from finite input.
  static constexpr double kMaxJointValue = 1e100;

  /// Refuses joint value q (named `where`), non-finite (non_finite) or beyond kMaxJointValue
  /// in magnitude (out_of_range).
  [[noreturn]] static void refuse_value(double q, const std::string& where);

  /// Refuses a batch with a non-finite joint value (non_finite) or one beyond 1e100 in
  /// magnitude (out_of_range), naming the configuration and the joint: one SIMD pass, then,
  /// only where it fails, a search for the first value outside.
  void check_batch(const double* Q, std::size_t N) const;

  /// One configuration's link walk and the Jacobians (and poses) of `frames`.
  void jacobians_of(const double* q, Frame frame, kernel::SingleBuffers& values, kernel::LinkBuffers& b,
                    const std::vector<FrameOnLink>& frames, double* J_out, double* T_out, Order order) const;

  void check_input(const Eigen::Ref<const Eigen::VectorXd>& q, const Workspace& ws) const;

  /// Rebuilds the compiled chain from links_ and joints_; every change of either ends here.
  void compile();

  /// The batched FK and Jacobians: packs of the active level's lanes through its kernel, the
  /// rest through its single path, split over threads.
  void batch(const double* Q, std::size_t N, Frame frame, Order order, double* J_out, double* T_out, int threads) const;

  /// This thread's buffers for the single path of batches (made again for another chain length).
  kernel::SingleBuffers& kept_single() const;

  /// Configuration k of a batch through the single path of `level`.
  void evaluate_one(const kernel::Level& level, const double* q, std::size_t k, Frame frame, Order order, double* J_out,
                    double* T_out, kernel::SingleBuffers& b) const;

  /// The Jacobian of b.columns, row-major 6 x dof at J, rows in `order`.
  void write_columns(const kernel::SingleBuffers& b, Order order, double* J) const;

  std::vector<Link> links_;
  std::vector<JointInfo> joints_;  // one per link
  std::vector<OffChainJoint> off_chain_;  // in the order of their variables
  std::vector<int> variables_;  // per joint variable: its chain index, or chain_size() + j for off_chain_[j]
  bool has_followers_ = false;
  Eigen::Isometry3d F_end_ = Eigen::Isometry3d::Identity();
  kernel::Chain chain_;  // compiled from links_ and joints_ by compile()
  std::vector<kernel::LinkStep> link_steps_;  // the link walk (frames, jacobians), by compile()
  kernel::Rigid base_rigid_;                   // base_, as the link walk reads it
  std::vector<std::string> link_names_;        // chain_size() + 1
  std::vector<NamedFrame> named_frames_;
  Eigen::Matrix4d base_ = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d tool_ = Eigen::Matrix4d::Identity();
  std::string name_;
};

}  // namespace diffkin

#include "detail/compile_dh.inl"
#include "detail/compile_poe.inl"
#include "detail/robot.inl"
#include "detail/batch.inl"
