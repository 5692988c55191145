// What the fuzz targets share: an input is refused with diffkin::Error (expected) or accepted;
// any other exception, a non-finite result from accepted input, a crash or a sanitizer
// report is a finding, which stops the fuzzer with the input saved (libFuzzer's crash-* file).
#pragma once

#include <diffkin/diffkin.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <typeinfo>

namespace diffkin_fuzz {

/// Stops the fuzzer: libFuzzer reports the abort and writes the input that caused it.
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "diffkin fuzz finding: %s\n", what.c_str());
  std::abort();
}

/// Runs `body`, which may throw diffkin::Error and nothing else.
template <class Body>
void expect_only_diffkin_errors(const char* reader, Body&& body) {
  try {
    body();
  } catch (const diffkin::Error& e) {
    if (e.code().empty()) finding(std::string(reader) + ": diffkin::Error without a code: " + e.what());
    // §8.1: messages quote input with its odd bytes escaped, so a JSON writer (the
    // conformance runner's) takes them as they are.
    try {
      (void)nlohmann::json(e.what()).dump();
    } catch (const nlohmann::json::exception&) {
      finding(std::string(reader) + ": diffkin::Error(" + e.code() + ") whose message is not UTF-8");
    }
  } catch (const std::exception& e) {
    finding(std::string(reader) + ": " + typeid(e).name() + ": " + e.what());
  } catch (...) {
    finding(std::string(reader) + ": an exception that is not a std::exception");
  }
}

/// Every entry of `M` finite, else a finding: finite input must never give inf or NaN.
template <class Matrix>
void expect_finite(const Matrix& M, const std::string& what) {
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    for (Eigen::Index c = 0; c < M.cols(); ++c) {
      if (!std::isfinite(M(r, c))) finding(what + ": a non-finite entry from finite input");
    }
  }
}

/// FK and the three Jacobians of an accepted robot at q = 0 and q_i = 0.1 (i + 1): each finite.
inline void evaluate(const diffkin::Robot& robot, const char* reader) {
  diffkin::Workspace ws(robot);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, robot.dof());
  for (int k = 0; k < 2; ++k) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(robot.dof());
    if (k == 1) {
      for (int i = 0; i < robot.dof(); ++i) q[i] = 0.1 * (i + 1);
    }
    expect_finite(robot.fk(q, ws), std::string(reader) + ": fk");
    for (const diffkin::Frame frame : {diffkin::Frame::Space, diffkin::Frame::Body, diffkin::Frame::Hybrid}) {
      robot.jacobian(q, frame, ws, J);
      expect_finite(J, std::string(reader) + ": jacobian");
    }
  }
}

}  // namespace diffkin_fuzz
