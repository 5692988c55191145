// diffkin_mex: the compiled part of the MATLAB/Octave package (matlab/+diffkin), over the
// C++ library's public API (diffkin::Robot, diffkin::urdf::from_urdf). It reads URDF, which
// Octave has no XML reader for, and is the fast path of diffkin.Robot's fk and jacobian.
// Built by scripts/setup octave with `mkoctfile --mex` into build/octave; MATLAB builds it
// with `mex` (docs/getting-started/matlab.md). Conventions: spec/CONVENTIONS.md.
//
//   id = diffkin_mex('register', chain [, id])     keep a robot (diffkin.Robot's mexChain)
//   diffkin_mex('release', id)
//   T = diffkin_mex('fk', id, q [, keeper])        4x4, or 4x4xN for an N-by-dof q
//   [J, T] = diffkin_mex('jacobian', id, q, frame, order [, keeper])
//                                                  (keeper, ignored: what keeps id registered
//                                                  in the handles of robot.jacobianFunction)
//   chain = diffkin_mex('urdf', text, base, tip, source)   with link_names, named_frames, off_chain
//   n = diffkin_mex('count')                       how many robots it holds (for the tests)
//
// Errors are MATLAB errors 'diffkin:<code>' with the codes of section 9, or of spec/names.json's
// other_codes: 'diffkin:out_of_memory', 'diffkin:internal_error' (an exception that is no
// diffkin error), and 'diffkin:unregistered' for an id that this load of the file does not know
// (after `clear mex`, or from a saved robot), on which diffkin.Robot registers its chain again.

#include "mex.h"

#include <diffkin/io.hpp>
#include <diffkin/robot.hpp>
#include <diffkin/urdf.hpp>

#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <unordered_map>
#include <vector>

namespace {

/// A registered robot, its workspace (the interpreter calls in one thread) and the names of
/// its joint variables (the entries of q) for messages.
struct Entry {
  std::unique_ptr<diffkin::Robot> robot;
  std::unique_ptr<diffkin::Workspace> ws;
  std::vector<std::string> names;
};

std::unordered_map<std::uint64_t, Entry>& registry() {
  static std::unordered_map<std::uint64_t, Entry> robots;
  return robots;
}

/// An error to raise once the C++ stack is left: mexErrMsgIdAndTxt does not return.
struct Failure {
  std::string code;
  std::string message;
};

[[noreturn]] void fail(const std::string& code, const std::string& message) { throw Failure{code, message}; }

/// "a 3-by-5 double", as diffkin.internal.describe writes it.
std::string describe(const mxArray* a) {
  if (mxIsChar(a) && mxGetM(a) == 1) {
    char* chars = mxArrayToString(a);
    std::string s = std::string("the text '") + (chars ? chars : "") + "'";
    mxFree(chars);
    return s;
  }
  std::ostringstream out;
  out << "a ";
  const mwSize* dims = mxGetDimensions(a);
  for (mwSize k = 0; k < mxGetNumberOfDimensions(a); ++k) out << (k ? "-by-" : "") << dims[k];
  out << ' ' << mxGetClassName(a);
  return out.str();
}

std::string text(const mxArray* a, const char* what) {
  if (!mxIsChar(a) || (mxGetM(a) > 1)) fail("wrong_type", std::string(what) + ": expected text, got " + describe(a));
  char* chars = mxArrayToString(a);
  if (!chars) fail("wrong_type", std::string(what) + ": expected text");
  std::string s(chars);
  mxFree(chars);
  return s;
}

double scalar(const mxArray* a, const char* what) {
  if (!mxIsDouble(a) || mxIsComplex(a) || mxGetNumberOfElements(a) != 1) {
    fail("wrong_type", std::string(what) + ": expected a real number, got " + describe(a));
  }
  return mxGetScalar(a);
}

const mxArray* member(const mxArray* s, const char* name, std::size_t count) {
  const mxArray* f = mxIsStruct(s) ? mxGetField(s, 0, name) : nullptr;
  if (!f || !mxIsDouble(f) || mxIsComplex(f) || mxGetNumberOfElements(f) != count) {
    fail("wrong_shape", std::string("chain.") + name + ": expected " + std::to_string(count) + " real numbers");
  }
  return f;
}

/// A cell array of count texts in the struct s.
std::vector<std::string> texts(const mxArray* s, const char* name, std::size_t count) {
  const mxArray* f = mxIsStruct(s) ? mxGetField(s, 0, name) : nullptr;
  if (!f || !mxIsCell(f) || mxGetNumberOfElements(f) != count) {
    fail("wrong_shape", std::string("chain.") + name + ": expected " + std::to_string(count) + " texts");
  }
  std::vector<std::string> out;
  for (std::size_t k = 0; k < count; ++k) {
    const mxArray* item = mxGetCell(f, k);
    if (!item) fail("wrong_type", std::string("chain.") + name + ": expected texts");
    out.push_back(text(item, name));
  }
  return out;
}

/// The number of entries of a field of the struct s (0 when it is missing).
std::size_t count_of(const mxArray* s, const char* name) {
  const mxArray* f = mxIsStruct(s) ? mxGetField(s, 0, name) : nullptr;
  return f ? mxGetNumberOfElements(f) : 0;
}

Eigen::Isometry3d pose(const double* column_major) {
  Eigen::Isometry3d T;
  T.matrix() = Eigen::Map<const Eigen::Matrix4d>(column_major);
  return T;
}

std::uint64_t robot_id(const mxArray* a) {
  const double id = scalar(a, "id");
  if (!(id >= 1 && id < 9007199254740992.0) || id != std::floor(id)) fail("wrong_type", "id: expected a robot number");
  return static_cast<std::uint64_t>(id);
}

Entry& entry(const mxArray* a) {
  const auto it = registry().find(robot_id(a));
  if (it == registry().end()) fail("unregistered", "this diffkin_mex does not hold that robot");
  return it->second;
}

/// A robot from diffkin.Robot's mexChain: per chain joint (n), F (4x4x(n+1)), L (4x4xn),
/// kind (0 revolute, 1 prismatic, 2 screw), pitch, names, leader (the 1-based leader index:
/// chain joint 1..n, or n + j for off-chain leader j; 0 for none), multiplier, offset; per
/// off-chain leader (m, spec/CONVENTIONS.md 6.5), off_chain_names and off_chain_kind (0
/// revolute, 1 prismatic).
std::uint64_t register_chain(const mxArray* chain, std::uint64_t wanted) {
  if (!mxIsStruct(chain)) fail("wrong_type", "chain: expected a struct");
  const mxArray* kind = mxGetField(chain, 0, "kind");
  if (!kind || !mxIsDouble(kind) || mxGetNumberOfElements(kind) == 0)
    fail("wrong_shape", "chain.kind: expected joint kinds");
  const std::size_t n = mxGetNumberOfElements(kind);
  const double* F = mxGetPr(member(chain, "F", 16 * (n + 1)));
  const double* L = mxGetPr(member(chain, "L", 16 * n));
  const double* pitch = mxGetPr(member(chain, "pitch", n));
  const double* leader = mxGetPr(member(chain, "leader", n));
  const double* multiplier = mxGetPr(member(chain, "multiplier", n));
  const double* offset = mxGetPr(member(chain, "offset", n));
  const double* kinds = mxGetPr(kind);
  const std::vector<std::string> names = texts(chain, "names", n);
  const std::size_t m = count_of(chain, "off_chain_names");
  const std::vector<std::string> off_names = texts(chain, "off_chain_names", m);
  const double* off_kinds = m ? mxGetPr(member(chain, "off_chain_kind", m)) : nullptr;
  std::vector<diffkin::ChainJoint> joints(n);
  std::vector<diffkin::JointInfo> info(n);
  std::vector<diffkin::OffChainJoint> off_chain(m);
  for (std::size_t j = 0; j < m; ++j) {
    off_chain[j].name = off_names[j];
    off_chain[j].type = off_kinds[j] == 1 ? diffkin::JointType::Prismatic : diffkin::JointType::Revolute;
  }
  for (std::size_t i = 0; i < n; ++i) {
    joints[i].F = pose(F + 16 * i);
    joints[i].L = pose(L + 16 * i);
    joints[i].type = kinds[i] == 1   ? diffkin::JointType::Prismatic
                     : kinds[i] == 2 ? diffkin::JointType::Screw
                                     : diffkin::JointType::Revolute;
    joints[i].pitch = pitch[i];
    info[i].name = names[i];
    if (leader[i] > 0) info[i].mimic = diffkin::Mimic{static_cast<int>(leader[i]) - 1, multiplier[i], offset[i]};
  }
  Entry e;
  e.robot = std::make_unique<diffkin::Robot>(
      diffkin::Robot::from_chain(joints, pose(F + 16 * n)).with_joint_info(info, off_chain));
  e.ws = std::make_unique<diffkin::Workspace>(*e.robot);
  for (int k = 0; k < e.robot->dof(); ++k) e.names.push_back(e.robot->variable_name(k));
  static std::mt19937_64 random{std::random_device{}()};
  std::uint64_t id = wanted;
  while (id == 0 || (wanted == 0 && registry().count(id))) id = (random() >> 11) + 1;  // exact in a double
  registry()[id] = std::move(e);
  return id;
}

diffkin::Frame frame_of(const mxArray* a) {
  const std::string id = text(a, "frame");
  if (id == "space") return diffkin::Frame::Space;
  if (id == "body") return diffkin::Frame::Body;
  if (id == "hybrid") return diffkin::Frame::Hybrid;
  fail("unknown_frame", "frame: expected 'space', 'body' or 'hybrid', got the text '" + id + "'");
}

diffkin::Order order_of(const mxArray* a) {
  const std::string id = text(a, "order");
  if (id == "wv") return diffkin::Order::WV;
  if (id == "vw") return diffkin::Order::VW;
  fail("unknown_order", "order: expected 'wv' or 'vw', got the text '" + id + "'");
}

/// How many configurations q holds, as diffkin.internal.checkQ reads it: kOne for a vector
/// of dof values, else N for an N-by-dof matrix (N may be 0); its values finite, checked
/// with the same messages.
constexpr std::size_t kOne = static_cast<std::size_t>(-1);

std::size_t configurations(const mxArray* q, const Entry& e) {
  const int dof = e.robot->dof();
  if (!mxIsDouble(q) || mxIsComplex(q) || mxIsSparse(q))
    fail("wrong_type", "q: expected real joint values, got " + describe(q));
  const std::size_t rows = mxGetM(q), cols = mxGetN(q);
  std::size_t N = kOne;
  if (mxGetNumberOfDimensions(q) == 2 && (rows == 1 || cols == 1) && rows * cols == static_cast<std::size_t>(dof)) {
    N = kOne;
  } else if (mxGetNumberOfDimensions(q) == 2 && cols == static_cast<std::size_t>(dof)) {
    N = rows;
  } else {
    fail("q_shape", "q: expected " + std::to_string(dof) + " joint values (a vector), or an N-by-" +
                        std::to_string(dof) + " matrix of N configurations, got " + describe(q));
  }
  const double* values = mxGetPr(q);
  const std::size_t count = rows * cols;
  for (std::size_t k = 0; k < count; ++k) {
    if (std::isfinite(values[k])) continue;
    std::ostringstream msg;
    const std::size_t row = k % rows, joint = N == kOne ? k : k / rows;
    if (N == kOne) {
      msg << "q(" << joint + 1 << ") (joint " << joint + 1 << ", \"" << e.names[joint] << "\")";
    } else {
      msg << "q(" << row + 1 << ", " << joint + 1 << ") (configuration " << row + 1 << ", joint " << joint + 1 << ", \""
          << e.names[joint] << "\")";
    }
    msg << ": expected a finite joint value, got " << (std::isnan(values[k]) ? "NaN" : values[k] > 0 ? "Inf" : "-Inf");
    fail("non_finite", msg.str());
  }
  return N;
}

/// Row-major (N, dof) joint values from a column-major N-by-dof matrix.
std::vector<double> row_major(const mxArray* q, std::size_t N, int dof) {
  const double* values = mxGetPr(q);
  std::vector<double> Q(N * dof);
  for (std::size_t k = 0; k < N; ++k) {
    for (int j = 0; j < dof; ++j) Q[k * dof + j] = values[k + N * j];
  }
  return Q;
}

/// 4x4xN from the row-major (N, 4, 4) poses of the batch.
mxArray* poses_out(const std::vector<double>& T, std::size_t N) {
  const mwSize dims[3] = {4, 4, static_cast<mwSize>(N)};
  mxArray* out = mxCreateNumericArray(3, dims, mxDOUBLE_CLASS, mxREAL);
  double* o = mxGetPr(out);
  for (std::size_t k = 0; k < N; ++k) {
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) o[r + 4 * c + 16 * k] = T[16 * k + 4 * r + c];
    }
  }
  return out;
}

/// Raises non_finite unless every result is finite: finite inputs give non-finite results
/// only when they overflow a double (parameters or q near 1e308).
void check_finite(const mxArray* out, const char* what) {
  const double* v = mxGetPr(out);
  const std::size_t n = mxGetNumberOfElements(out);
  for (std::size_t k = 0; k < n; ++k) {
    if (!std::isfinite(v[k])) fail("non_finite", std::string(what) + ": the result overflows a double");
  }
}

mxArray* pose_out(const Eigen::Matrix4d& T) {
  mxArray* out = mxCreateDoubleMatrix(4, 4, mxREAL);
  Eigen::Map<Eigen::Matrix4d>(mxGetPr(out)) = T;
  return out;
}

void fk(int nlhs, mxArray* plhs[], int nrhs, const mxArray* prhs[]) {
  if (nrhs != 3 && nrhs != 4) fail("wrong_shape", "fk: expected (id, q)");  // a 4th: jacobianFunction's keeper
  Entry& e = entry(prhs[1]);
  const std::size_t N = configurations(prhs[2], e);
  const int dof = e.robot->dof();
  if (N == kOne) {
    plhs[0] = pose_out(e.robot->fk(Eigen::Map<const Eigen::VectorXd>(mxGetPr(prhs[2]), dof), *e.ws));
  } else {
    const std::vector<double> Q = row_major(prhs[2], N, dof);
    std::vector<double> T(16 * N);
    e.robot->fk_batch(Q.data(), N, T.data());
    plhs[0] = poses_out(T, N);
  }
  check_finite(plhs[0], "fk");
  (void)nlhs;
}

void jacobian(int nlhs, mxArray* plhs[], int nrhs, const mxArray* prhs[]) {
  if (nrhs != 5 && nrhs != 6) fail("wrong_shape", "jacobian: expected (id, q, frame, order)");  // a 6th: the keeper
  Entry& e = entry(prhs[1]);
  const diffkin::Frame frame = frame_of(prhs[3]);
  const diffkin::Order order = order_of(prhs[4]);
  const std::size_t N = configurations(prhs[2], e);
  const int dof = e.robot->dof();
  if (N == kOne) {
    plhs[0] = mxCreateDoubleMatrix(6, dof, mxREAL);
    Eigen::Map<Eigen::Matrix<double, 6, Eigen::Dynamic>> J(mxGetPr(plhs[0]), 6, dof);
    e.robot->jacobian(Eigen::Map<const Eigen::VectorXd>(mxGetPr(prhs[2]), dof), frame, *e.ws, J, order);
    check_finite(plhs[0], "jacobian");
    if (nlhs > 1) plhs[1] = pose_out(e.ws->end_effector());
    return;
  }
  const std::vector<double> Q = row_major(prhs[2], N, dof);
  std::vector<double> J(6 * dof * N), T(nlhs > 1 ? 16 * N : 0);
  e.robot->jacobian_batch(Q.data(), N, frame, J.data(), nlhs > 1 ? T.data() : nullptr, order);
  const mwSize dims[3] = {6, static_cast<mwSize>(dof), static_cast<mwSize>(N)};
  plhs[0] = mxCreateNumericArray(3, dims, mxDOUBLE_CLASS, mxREAL);
  double* o = mxGetPr(plhs[0]);
  for (std::size_t k = 0; k < N; ++k) {  // row-major (N, 6, dof) to 6-by-dof-by-N
    const double* Jk = J.data() + 6 * dof * k;
    double* ok = o + 6 * dof * k;
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < dof; ++c) ok[r + 6 * c] = Jk[r * dof + c];
    }
  }
  check_finite(plhs[0], "jacobian");
  if (nlhs > 1) plhs[1] = poses_out(T, N);
}

mxArray* row(const std::vector<double>& values) {
  mxArray* out = mxCreateDoubleMatrix(1, values.size(), mxREAL);
  std::copy(values.begin(), values.end(), mxGetPr(out));
  return out;
}

mxArray* strings(const std::vector<std::string>& values) {
  mxArray* out = mxCreateCellMatrix(1, values.size());
  for (std::size_t i = 0; i < values.size(); ++i) mxSetCell(out, i, mxCreateString(values[i].c_str()));
  return out;
}

/// The named frames of a robot as a 1-by-K struct array: name, link (0 the base, i link i)
/// and T_link_frame (4x4), as diffkin.Robot's NamedFrames holds them.
mxArray* named_frames(const std::vector<diffkin::NamedFrame>& frames) {
  const char* fields[] = {"name", "link", "T_link_frame"};
  mxArray* out = mxCreateStructMatrix(1, frames.size(), 3, fields);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    mxSetField(out, f, "name", mxCreateString(frames[f].name.c_str()));
    mxSetField(out, f, "link", mxCreateDoubleScalar(frames[f].link));
    mxSetField(out, f, "T_link_frame", pose_out(frames[f].T_link_frame.matrix()));
  }
  return out;
}

/// The off-chain leaders of a robot as a 1-by-M struct array: name, type ('revolute' or
/// 'prismatic'), lower and upper, as diffkin.internal.newSpec's offChain holds them.
mxArray* off_chain_out(const std::vector<diffkin::OffChainJoint>& leaders) {
  const char* fields[] = {"name", "type", "lower", "upper"};
  mxArray* out = mxCreateStructMatrix(1, leaders.size(), 4, fields);
  for (std::size_t j = 0; j < leaders.size(); ++j) {
    mxSetField(out, j, "name", mxCreateString(leaders[j].name.c_str()));
    mxSetField(out, j, "type", mxCreateString(diffkin::to_string(leaders[j].type)));
    mxSetField(out, j, "lower", mxCreateDoubleScalar(leaders[j].lower));
    mxSetField(out, j, "upper", mxCreateDoubleScalar(leaders[j].upper));
  }
  return out;
}

/// The chain of a URDF between two links, for diffkin.internal.readUrdf: the fixed
/// transforms F_i from the joint frames at home, the link offsets L_i from frames(q = 0),
/// the chain joints' types, pitches, names, limits and mimics (leader: the 1-based leader
/// index, chain joint 1..n or n + j for off-chain leader j), the off-chain leaders
/// (spec/CONVENTIONS.md 6.5), the link names (chain_size + 1) and the named frames (6.7).
void urdf(int nlhs, mxArray* plhs[], int nrhs, const mxArray* prhs[]) {
  if (nrhs != 5) fail("wrong_shape", "urdf: expected (text, base, tip, source)");
  const diffkin::Robot robot = diffkin::urdf::from_urdf(text(prhs[1], "urdf text"), text(prhs[2], "base"),
                                                        text(prhs[3], "tip"), text(prhs[4], "source"));
  const int n = robot.chain_size();
  const std::vector<Eigen::Matrix4d> home = robot.chain_frames_home();  // joint frames at zero, then T(0)
  diffkin::Workspace ws(robot);
  const std::vector<Eigen::Matrix4d> links = robot.frames(Eigen::VectorXd::Zero(robot.dof()), ws);
  const mwSize dimsF[3] = {4, 4, static_cast<mwSize>(n + 1)}, dimsL[3] = {4, 4, static_cast<mwSize>(n)};
  mxArray* F = mxCreateNumericArray(3, dimsF, mxDOUBLE_CLASS, mxREAL);
  mxArray* L = mxCreateNumericArray(3, dimsL, mxDOUBLE_CLASS, mxREAL);
  std::vector<std::string> types, names;
  std::vector<double> pitch, lower, upper, leader, multiplier, offset;
  Eigen::Matrix4d previous = Eigen::Matrix4d::Identity(), T_w_j = Eigen::Matrix4d::Identity();
  const std::vector<diffkin::JointInfo>& info = robot.joint_info();
  for (int i = 0; i <= n; ++i) {
    Eigen::Map<Eigen::Matrix4d>(mxGetPr(F) + 16 * i) = diffkin::se3::inverse(previous) * home[i];
    previous = home[i];
    if (i == n) break;
    // Joint frame i at q = 0, mimic offsets applied as frames() applies them.
    const Eigen::Matrix4d F_i = Eigen::Map<Eigen::Matrix4d>(mxGetPr(F) + 16 * i);
    const double value = info[i].mimic ? info[i].mimic->offset : 0.0;
    Eigen::Matrix4d motion = Eigen::Matrix4d::Identity();
    if (robot.chain_joint_type(i) == diffkin::JointType::Prismatic) {
      motion(2, 3) = value;
    } else {
      motion.topLeftCorner<2, 2>() << std::cos(value), -std::sin(value), std::sin(value), std::cos(value);
      motion(2, 3) = robot.chain_joint_pitch(i) * value;
    }
    T_w_j = T_w_j * F_i * motion;
    Eigen::Map<Eigen::Matrix4d>(mxGetPr(L) + 16 * i) = diffkin::se3::inverse(T_w_j) * links[i + 1];
    types.push_back(diffkin::to_string(robot.chain_joint_type(i)));
    pitch.push_back(robot.chain_joint_pitch(i));
    names.push_back(info[i].name);
    lower.push_back(info[i].lower);
    upper.push_back(info[i].upper);
    leader.push_back(info[i].mimic ? info[i].mimic->leader + 1 : 0);
    multiplier.push_back(info[i].mimic ? info[i].mimic->multiplier : 1.0);
    offset.push_back(info[i].mimic ? info[i].mimic->offset : 0.0);
  }
  const char* fields[] = {"F",      "L",          "types",  "pitch", "names",      "lower",        "upper",
                          "leader", "multiplier", "offset", "name",  "link_names", "named_frames", "off_chain"};
  plhs[0] = mxCreateStructMatrix(1, 1, 14, fields);
  mxSetField(plhs[0], 0, "F", F);
  mxSetField(plhs[0], 0, "L", L);
  mxSetField(plhs[0], 0, "types", strings(types));
  mxSetField(plhs[0], 0, "pitch", row(pitch));
  mxSetField(plhs[0], 0, "names", strings(names));
  mxSetField(plhs[0], 0, "lower", row(lower));
  mxSetField(plhs[0], 0, "upper", row(upper));
  mxSetField(plhs[0], 0, "leader", row(leader));
  mxSetField(plhs[0], 0, "multiplier", row(multiplier));
  mxSetField(plhs[0], 0, "offset", row(offset));
  mxSetField(plhs[0], 0, "name", mxCreateString(robot.name().c_str()));
  mxSetField(plhs[0], 0, "link_names", strings(robot.link_names()));
  mxSetField(plhs[0], 0, "named_frames", named_frames(robot.named_frames()));
  mxSetField(plhs[0], 0, "off_chain", off_chain_out(robot.off_chain()));
  (void)nlhs;
}

void dispatch(int nlhs, mxArray* plhs[], int nrhs, const mxArray* prhs[]) {
  if (nrhs < 1) fail("wrong_shape", "diffkin_mex: expected an operation");
  const std::string op = text(prhs[0], "operation");
  if (op == "jacobian") return jacobian(nlhs, plhs, nrhs, prhs);
  if (op == "fk") return fk(nlhs, plhs, nrhs, prhs);
  if (op == "register") {
    if (nrhs != 2 && nrhs != 3) fail("wrong_shape", "register: expected (chain [, id])");
    plhs[0] = mxCreateDoubleScalar(static_cast<double>(register_chain(prhs[1], nrhs == 3 ? robot_id(prhs[2]) : 0)));
    return;
  }
  if (op == "release") {
    if (nrhs != 2) fail("wrong_shape", "release: expected (id)");
    registry().erase(robot_id(prhs[1]));
    return;
  }
  if (op == "urdf") return urdf(nlhs, plhs, nrhs, prhs);
  if (op == "count") {
    plhs[0] = mxCreateDoubleScalar(static_cast<double>(registry().size()));
    return;
  }
  fail("wrong_type", "diffkin_mex: unknown operation '" + op + "'");
}

}  // namespace

void mexFunction(int nlhs, mxArray* plhs[], int nrhs, const mxArray* prhs[]) {
  Failure failure;
  try {
    dispatch(nlhs, plhs, nrhs, prhs);
    return;
  } catch (const Failure& f) {
    failure = f;
  } catch (const diffkin::Error& e) {
    failure = {e.code(), e.what()};
  } catch (const std::bad_alloc&) {
    failure = {"out_of_memory", "diffkin_mex: out of memory"};
  } catch (const std::exception& e) {
    failure = {"internal_error", std::string("diffkin_mex: ") + e.what()};
  }
  const std::string id = "diffkin:" + failure.code;
  mexErrMsgIdAndTxt(id.c_str(), "%s", failure.message.c_str());
}
