// libFuzzer target: a conformance request's text (spec/CONVENTIONS.md §11), read in the
// runner's order (cpp/tools/conformance.cpp) through the public headers: the JSON text, the
// request object and its keys, the model, the frames on links, each row of q, then FK, the
// three Jacobians and the frames' Jacobians of every row, each finite.
#include "harness.hpp"

#include <vector>

namespace {

using diffkin::Error;
namespace errc = diffkin::errc;
using nlohmann::json;

Eigen::MatrixXd numbers(const json& value, int rows, int cols, const std::string& where) {
  const int width = cols ? cols : 1;
  if (!value.is_array() || value.size() != std::size_t(rows)) throw Error(errc::wrong_shape, where + ": wrong shape");
  Eigen::MatrixXd out(rows, width);
  for (int r = 0; r < rows; ++r) {
    const json& row = cols ? value[r] : json::array({value[r]});
    if (!row.is_array() || row.size() != std::size_t(width)) throw Error(errc::wrong_shape, where + ": wrong shape");
    for (int c = 0; c < width; ++c) {
      if (!row[c].is_number()) throw Error(errc::wrong_type, where + ": expected numbers");
      out(r, c) = row[c].get<double>();
      if (!std::isfinite(out(r, c))) throw Error(errc::non_finite, where + ": expected finite numbers");
    }
  }
  return out;
}

std::vector<diffkin::FrameOnLink> frames_of(const diffkin::Robot& robot, const json& specs) {
  if (!specs.is_array()) throw Error(errc::wrong_type, "frames: expected a list");
  std::vector<diffkin::FrameOnLink> frames;
  for (const json& spec : specs) {
    if (!spec.is_object()) throw Error(errc::wrong_type, "frames[]: expected an object");
    for (const auto& item : spec.items()) {
      if (item.key() != "link" && item.key() != "point" && item.key() != "X")
        throw Error(errc::unknown_field, "frames[]: unknown field");
    }
    if (!spec.contains("link")) throw Error(errc::missing_field, "frames[].link: missing");
    if (spec.contains("point") && spec.contains("X")) throw Error(errc::wrong_type, "frames[]: point and X");
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    if (spec.contains("point")) X.translation() = numbers(spec["point"], 3, 0, "frames[].point");
    if (spec.contains("X")) {
      const Eigen::Matrix4d M = numbers(spec["X"], 4, 4, "frames[].X");
      diffkin::se3::check_rigid(M, "frames[].X");
      X = Eigen::Isometry3d(M);
    }
    const json& link = spec["link"];
    if (link.is_string()) {
      frames.push_back(robot.frame(link.get<std::string>(), X));
    } else if (link.is_number_integer()) {
      const long long index = link.get<long long>();
      if (index < 0 || index > robot.chain_size()) throw Error(errc::out_of_range, "frames[].link: out of range");
      frames.push_back(robot.frame(static_cast<int>(index), X));
    } else {
      throw Error(errc::wrong_type, "frames[].link: expected a name or an index");
    }
  }
  return frames;
}

void respond(const std::string& text) {
  const json request = diffkin::io_detail::parse(text, "<stdin>");
  if (!request.is_object()) throw Error(errc::wrong_type, "<stdin>: expected a request object");
  for (const auto& item : request.items()) {
    if (item.key() != "model" && item.key() != "q" && item.key() != "frames")
      throw Error(errc::unknown_field, "<stdin>: unknown field");
  }
  for (const char* key : {"model", "q"}) {
    if (!request.contains(key)) throw Error(errc::missing_field, std::string("<stdin>: ") + key + ": missing");
  }
  const diffkin::Robot robot = diffkin::from_json(request["model"], "<stdin> model");
  const json& qs = request["q"];
  if (!qs.is_array()) throw Error(errc::q_shape, "<stdin>: q: expected a list of lists");
  const std::vector<diffkin::FrameOnLink> frames =
      request.contains("frames") ? frames_of(robot, request["frames"]) : std::vector<diffkin::FrameOnLink>{};
  diffkin::Workspace ws(robot);
  const int n = robot.dof();
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
  std::vector<double> frame_J(frames.size() * 6 * n), frame_T(frames.size() * 16);
  for (const json& row : qs) {
    if (!row.is_array()) throw Error(errc::q_shape, "<stdin>: q[]: expected a list");
    Eigen::VectorXd q(row.size());
    for (std::size_t j = 0; j < row.size(); ++j) {
      if (row[j].is_array()) throw Error(errc::q_shape, "<stdin>: q[][]: nested too deep");
      if (!row[j].is_number()) throw Error(errc::wrong_type, "<stdin>: q[][]: expected a number");
      q[j] = row[j].get<double>();
    }
    diffkin_fuzz::expect_finite(robot.fk(q, ws), "fk");
    for (const diffkin::Frame frame : {diffkin::Frame::Space, diffkin::Frame::Body, diffkin::Frame::Hybrid}) {
      robot.jacobian(q, frame, ws, J);
      diffkin_fuzz::expect_finite(J, "jacobian");
      if (!frames.empty()) {
        robot.jacobians(q, frame, ws, frames, frame_J.data(), frame_T.data());
        diffkin_fuzz::expect_finite(Eigen::Map<const Eigen::VectorXd>(frame_J.data(), Eigen::Index(frame_J.size())),
                                    "jacobians");
        diffkin_fuzz::expect_finite(Eigen::Map<const Eigen::VectorXd>(frame_T.data(), Eigen::Index(frame_T.size())),
                                    "jacobians poses");
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  diffkin_fuzz::expect_only_diffkin_errors("conformance request", [&] { respond(text); });
  return 0;
}
