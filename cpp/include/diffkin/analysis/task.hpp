// diffkin::analysis: what the analysis headers share. The measures, task parts, orientation
// representations and ellipsoid kinds with their names, the task rows of a Jacobian (Rows,
// Task), the scratch buffers (AnalysisWorkspace) and the tolerances and steps. Formulas:
// docs/analysis.md. Conventions (twist order, frames): spec/CONVENTIONS.md.
#pragma once

#include <Eigen/Core>
#include <bitset>

#include "../robot.hpp"
#include "../types.hpp"

namespace diffkin {
namespace analysis {

/// Relative tolerance on singular values below which a direction counts as lost.
inline constexpr double kSingularTolerance = 1e-9;
/// Distance to a representation singularity (|cos pitch|, pi - |phi|) that raises.
inline constexpr double kRepresentationTolerance = 1e-9;
/// Relative gap below which a singular value counts as zero or repeated for gradients.
inline constexpr double kGradientTolerance = 1e-12;
/// Central-difference steps of check(): radians for revolute and screw joints, metres for
/// prismatic joints (FK is affine in a prismatic variable, so its step can be large).
inline constexpr double kRevoluteStep = 1e-5;
inline constexpr double kPrismaticStep = 1e-3;
/// pi.
inline constexpr double kPi = 3.14159265358979323846;

using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// Manipulability measures of a k x n task Jacobian A with singular values
/// sigma_1 >= ... >= sigma_p, p = min(k, n), lambda_i = sigma_i^2:
///   Yoshikawa         prod sigma_i = sqrt(det(A A^T)) (k <= n)  (Yoshikawa 1985)
///   Condition         sigma_1 / sigma_p, +inf when sigma_p = 0  (Salisbury and Craig 1982)
///   InverseCondition  sigma_p / sigma_1, in [0, 1]             (Klein and Blaho 1987)
///   MinSingularValue  sigma_p                                  (Klein and Blaho 1987)
///   Isotropy          (prod lambda_i)^(1/p) / (sum lambda_i / p), in [0, 1]: the geometric
///                     over the arithmetic mean of the eigenvalues of A A^T (Kim and Khosla 1991)
/// With more task rows than joints (k > n, e.g. the translational rows of a planar arm,
/// whose v_z row is zero) they measure the p = n directions the arm reaches:
/// Yoshikawa is then sqrt(det(A^T A)).
enum class Measure { Yoshikawa, Condition, InverseCondition, MinSingularValue, Isotropy };

/// Which rows of a Jacobian (order wv) form the task: v (Translational, the default, in
/// metres), omega (Rotational, radians) or all six (Full). Full mixes metres and radians:
/// give a characteristic length L, which divides the linear rows (docs/analysis.md).
enum class Part { Translational, Rotational, Full };

/// Orientation coordinates phi of R for analytic Jacobians:
///   RPY   (roll, pitch, yaw) with R = Rz(yaw) Ry(pitch) Rx(roll) (URDF rpy, roboticstoolbox "rpy/zyx")
///   ZYX   (alpha, beta, gamma) with R = Rz(alpha) Ry(beta) Rx(gamma): the same angles as RPY
///         in the reverse order; both are singular at pitch = beta = +-pi/2
///   ExponentialCoordinates  phi = log R, |phi| in [0, pi]; not unique (phi, -phi) at |phi| = pi
///   Quaternion  (w, x, y, z), unit, w >= 0; no singularity
enum class Representation { RPY, ZYX, ExponentialCoordinates, Quaternion };

/// Velocity ellipsoid {J qdot : |qdot| <= 1} or force ellipsoid {F : |J^T F| <= 1}.
enum class EllipsoidKind { Velocity, Force };

/// The ids of the enumerations above (spec/names.json).
inline constexpr Names<Measure, 5> measure_names{errc::unknown_measure,
                                                 {{{Measure::Yoshikawa, "yoshikawa"},
                                                   {Measure::Condition, "condition"},
                                                   {Measure::InverseCondition, "inverse_condition"},
                                                   {Measure::MinSingularValue, "min_singular_value"},
                                                   {Measure::Isotropy, "isotropy"}}}};
inline constexpr Names<Part, 3> part_names{
    errc::unknown_part,
    {{{Part::Translational, "translational"}, {Part::Rotational, "rotational"}, {Part::Full, "full"}}}};
inline constexpr Names<Representation, 4> representation_names{errc::unknown_representation,
                                                               {{{Representation::RPY, "rpy"},
                                                                 {Representation::ZYX, "zyx"},
                                                                 {Representation::ExponentialCoordinates, "exp"},
                                                                 {Representation::Quaternion, "quat"}}}};
inline constexpr Names<EllipsoidKind, 2> ellipsoid_kind_names{
    errc::unknown_ellipsoid, {{{EllipsoidKind::Velocity, "velocity"}, {EllipsoidKind::Force, "force"}}}};

inline const char* to_string(Measure measure) { return measure_names.id(measure); }
inline const char* to_string(Part part) { return part_names.id(part); }
inline const char* to_string(Representation representation) { return representation_names.id(representation); }
inline const char* to_string(EllipsoidKind kind) { return ellipsoid_kind_names.id(kind); }
inline const char* to_string(Frame frame) { return frame_names.id(frame); }
inline const char* to_string(Order order) { return order_names.id(order); }

/// A set of Jacobian rows in order wv: bit r is row r (ANGULAR + 0..2, LINEAR + 0..2).
using Rows = std::bitset<6>;

/// The rows of a Part: LINEAR..LINEAR+2, ANGULAR..ANGULAR+2 or all six.
inline Rows rows_of(Part part) {
  Rows rows;
  for (int r = 0; r < 3; ++r) {
    if (part != Part::Rotational) rows.set(LINEAR + r);
    if (part != Part::Translational) rows.set(ANGULAR + r);
  }
  return rows;
}

/// The task of a manipulability measure, ellipsoid or singularity analysis: the rows of the
/// Jacobian, its frame, and the characteristic length L (m, > 0) that divides the linear
/// rows (L = 1: no scaling). Converts from a Part.
struct Task {
  Rows rows = rows_of(Part::Translational);
  Frame frame = Frame::Hybrid;
  double length = 1.0;

  Task() = default;
  Task(Part part, Frame frame_ = Frame::Hybrid, double length_ = 1.0)  // NOLINT: implicit from Part
      : rows(rows_of(part)), frame(frame_), length(length_) {}
  Task(Rows rows_, Frame frame_ = Frame::Hybrid, double length_ = 1.0) : rows(rows_), frame(frame_), length(length_) {}
};

/// Scratch buffers of the analysis functions for one Robot, so that jacobian_dot, hessian,
/// manipulability and manipulability_gradient allocate nothing. Contents between calls are
/// unspecified; one workspace belongs to one thread at a time.
class AnalysisWorkspace {
 public:
  explicit AnalysisWorkspace(const Robot& robot)
      : kinematics(robot),
        J(6, robot.dof()),
        H(6, robot.dof() * robot.dof()),
        task(6, robot.dof()),
        dof_(robot.dof()),
        independent_(!robot.has_followers()) {}

  /// The number of joint variables of the robot it was made for.
  int dof() const { return dof_; }
  /// False when some chain joint follows another (a mimic joint, Robot::has_followers): then the closed forms of
  /// jacobian_dot, hessian and manipulability_gradient do not apply (mimic_unsupported).
  bool independent() const { return independent_; }

  Workspace kinematics;  ///< for robot.fk and robot.jacobian
  Matrix6Xd J;           ///< a 6 x n Jacobian
  Matrix6Xd H;           ///< a 6 x n^2 Hessian
  Matrix6Xd task;        ///< the rows of a task Jacobian (k x n in the top rows)

 private:
  int dof_;
  bool independent_;
};

}  // namespace analysis
}  // namespace diffkin
