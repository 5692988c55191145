// The conformance runner's C++ side (spec/CONVENTIONS.md §11): a request on standard input,
// {"model": <model object>, "q": [[...], ...]}, the results or the error on standard output.
#include <diffkin/diffkin.hpp>
#include <cmath>
#include <iostream>
#include <iterator>

namespace {

using diffkin::io_detail::matrix_json;

/// The numbers of a JSON array of `rows` x `cols` (cols 0: a flat list of `rows`), or Error.
Eigen::MatrixXd numbers(const nlohmann::json& value, int rows, int cols, const std::string& where) {
  const std::string shape = cols ? std::to_string(rows) + " x " + std::to_string(cols) : std::to_string(rows);
  if (!value.is_array() || value.size() != std::size_t(rows))
    throw diffkin::Error(diffkin::errc::wrong_shape, where + ": expected " + shape + " numbers");
  Eigen::MatrixXd out(rows, cols ? cols : 1);
  for (int r = 0; r < rows; ++r) {
    const nlohmann::json& row = cols ? value[r] : nlohmann::json::array({value[r]});
    if (!row.is_array() || row.size() != std::size_t(cols ? cols : 1))
      throw diffkin::Error(diffkin::errc::wrong_shape, where + ": expected " + shape + " numbers");
    for (int c = 0; c < (cols ? cols : 1); ++c) {
      if (!row[c].is_number()) throw diffkin::Error(diffkin::errc::wrong_type, where + ": expected numbers");
      out(r, c) = row[c].get<double>();
      if (!std::isfinite(out(r, c)))
        throw diffkin::Error(diffkin::errc::non_finite, where + ": expected finite numbers");
    }
  }
  return out;
}

/// The request's frames on links (spec/CONVENTIONS.md §11): {"link": name or index, "point" or "X"}.
std::vector<diffkin::FrameOnLink> frames_of(const diffkin::Robot& robot, const nlohmann::json& specs) {
  if (!specs.is_array()) throw diffkin::Error(diffkin::errc::wrong_type, "<stdin>: frames: expected a list of frames");
  std::vector<diffkin::FrameOnLink> frames;
  for (std::size_t f = 0; f < specs.size(); ++f) {
    const std::string where = "<stdin>: frames[" + std::to_string(f) + "]";
    const nlohmann::json& spec = specs[f];
    if (!spec.is_object()) throw diffkin::Error(diffkin::errc::wrong_type, where + ": expected an object");
    for (const auto& item : spec.items()) {
      if (item.key() != "link" && item.key() != "point" && item.key() != "X") {
        throw diffkin::Error(diffkin::errc::unknown_field,
                             where + "." + item.key() + ": unknown field (link, point, X)");
      }
    }
    if (!spec.contains("link"))
      throw diffkin::Error(diffkin::errc::missing_field, where + ".link: required field is missing");
    if (spec.contains("point") && spec.contains("X"))
      throw diffkin::Error(diffkin::errc::wrong_type, where + ": expected point or X, not both");
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    if (spec.contains("point")) X.translation() = numbers(spec["point"], 3, 0, where + ".point");
    if (spec.contains("X")) {
      const Eigen::Matrix4d M = numbers(spec["X"], 4, 4, where + ".X");
      diffkin::se3::check_rigid(M, where + ".X");
      X = Eigen::Isometry3d(M);
    }
    const nlohmann::json& link = spec["link"];
    if (link.is_string()) {
      frames.push_back(robot.frame(link.get<std::string>(), X));
    } else if (link.is_number_integer()) {
      const long long index = link.get<long long>();
      if (index < 0 || index > robot.chain_size()) {
        throw diffkin::Error(diffkin::errc::out_of_range, where + ".link: expected an index in 0.." +
                                                              std::to_string(robot.chain_size()) + ", got " +
                                                              std::to_string(index));
      }
      frames.push_back(robot.frame(static_cast<int>(index), X));
    } else {
      throw diffkin::Error(diffkin::errc::wrong_type, where + ".link: expected a link name or index");
    }
  }
  return frames;
}

nlohmann::json respond(const std::string& text) {
  const nlohmann::json request = diffkin::io_detail::parse(text, "<stdin>");
  if (!request.is_object()) {
    throw diffkin::Error(diffkin::errc::wrong_type,
                         std::string("<stdin>: expected a request object, got ") + request.type_name());
  }
  for (const auto& item : request.items()) {
    if (item.key() != "model" && item.key() != "q" && item.key() != "frames") {
      throw diffkin::Error(diffkin::errc::unknown_field, diffkin::io_detail::printable("<stdin>: " + item.key()) +
                                                             ": unknown field; expected one of: model, q, frames");
    }
  }
  for (const char* key : {"model", "q"}) {
    if (!request.contains(key))
      throw diffkin::Error(diffkin::errc::missing_field,
                           std::string("<stdin>: ") + key + ": required field is missing");
  }
  const diffkin::Robot robot = diffkin::from_json(request["model"], "<stdin> model");
  const nlohmann::json& qs = request["q"];
  if (!qs.is_array()) throw diffkin::Error(diffkin::errc::q_shape, "<stdin>: q: expected a list of joint-value lists");
  const std::vector<diffkin::FrameOnLink> frames =
      request.contains("frames") ? frames_of(robot, request["frames"]) : std::vector<diffkin::FrameOnLink>{};
  diffkin::Workspace ws(robot);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, robot.dof());
  std::vector<double> frame_J(frames.size() * 6 * robot.dof()), frame_T(frames.size() * 16);
  nlohmann::json results = nlohmann::json::array();
  for (std::size_t k = 0; k < qs.size(); ++k) {
    const std::string where = "<stdin>: q[" + std::to_string(k) + "]";
    if (!qs[k].is_array()) throw diffkin::Error(diffkin::errc::q_shape, where + ": expected a list of joint values");
    Eigen::VectorXd q(qs[k].size());
    for (std::size_t j = 0; j < qs[k].size(); ++j) {
      const nlohmann::json& value = qs[k][j];
      const std::string at = where + "[" + std::to_string(j) + "]";
      if (value.is_array())
        throw diffkin::Error(diffkin::errc::q_shape, at + ": expected a joint value, got a list (q nested too deep)");
      if (!value.is_number())
        throw diffkin::Error(diffkin::errc::wrong_type, at + ": expected a number, got " + value.type_name());
      q[j] = value.get<double>();
    }
    nlohmann::json result = {{"T", matrix_json(robot.fk(q, ws))}};
    for (const auto& [key, frame] : {std::pair<const char*, diffkin::Frame>{"J_space", diffkin::Frame::Space},
                                     {"J_body", diffkin::Frame::Body},
                                     {"J_hybrid", diffkin::Frame::Hybrid}}) {
      robot.jacobian(q, frame, ws, J);
      result[key] = matrix_json(J);
    }
    if (request.contains("frames")) {
      nlohmann::json per_frame = nlohmann::json::array();
      for (std::size_t f = 0; f < frames.size(); ++f) per_frame.push_back(nlohmann::json::object());
      using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
      for (const auto& [key, frame] : {std::pair<const char*, diffkin::Frame>{"J_space", diffkin::Frame::Space},
                                       {"J_body", diffkin::Frame::Body},
                                       {"J_hybrid", diffkin::Frame::Hybrid}}) {
        robot.jacobians(q, frame, ws, frames, frame_J.data(), frame_T.data());
        for (std::size_t f = 0; f < frames.size(); ++f) {
          per_frame[f][key] =
              matrix_json(Eigen::Map<const RowMajor>(frame_J.data() + f * 6 * robot.dof(), 6, robot.dof()));
          per_frame[f]["T"] = matrix_json(Eigen::Map<const RowMajor>(frame_T.data() + 16 * f, 4, 4));
        }
      }
      result["frames"] = per_frame;
    }
    results.push_back(result);
  }
  return {{"results", results}};
}

}  // namespace

int main() {
  const std::string text((std::istreambuf_iterator<char>(std::cin)), std::istreambuf_iterator<char>());
  try {
    std::cout << respond(text).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return 0;
  } catch (const diffkin::Error& e) {
    // Messages quote input with its odd bytes escaped; replace guards against any left.
    const std::string message = diffkin::io_detail::printable(e.what());
    std::cout << nlohmann::json{{"error", {{"code", e.code()}, {"message", message}}}}.dump(
                     -1, ' ', false, nlohmann::json::error_handler_t::replace)
              << "\n";
    return 1;
  }
}
