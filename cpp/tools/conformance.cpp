// The conformance runner's C++ side (spec/CONVENTIONS.md §11): a request on standard input,
// {"model": <model object>, "q": [[...], ...]}, the results or the error on standard output.
#include <diffkin/diffkin.hpp>
#include <iostream>
#include <iterator>

namespace {

using diffkin::io_detail::matrix_json;

nlohmann::json respond(const std::string& text) {
  const nlohmann::json request = diffkin::io_detail::parse(text, "<stdin>");
  if (!request.is_object()) throw diffkin::Error(diffkin::errc::wrong_type, "<stdin>: expected a request object");
  for (const char* key : {"model", "q"}) {
    if (!request.contains(key)) throw diffkin::Error(diffkin::errc::missing_field, std::string("<stdin>: ") + key + ": required field is missing");
  }
  const diffkin::Robot robot = diffkin::from_json(request["model"], "<stdin> model");
  const nlohmann::json& qs = request["q"];
  if (!qs.is_array()) throw diffkin::Error(diffkin::errc::q_shape, "<stdin>: q: expected a list of joint-value lists");
  diffkin::Workspace ws(robot);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, robot.dof());
  nlohmann::json results = nlohmann::json::array();
  for (std::size_t k = 0; k < qs.size(); ++k) {
    const std::string where = "<stdin>: q[" + std::to_string(k) + "]";
    if (!qs[k].is_array()) throw diffkin::Error(diffkin::errc::q_shape, where + ": expected a list of joint values");
    Eigen::VectorXd q(qs[k].size());
    for (std::size_t j = 0; j < qs[k].size(); ++j) {
      if (!qs[k][j].is_number()) throw diffkin::Error(diffkin::errc::wrong_type, where + "[" + std::to_string(j) + "]: expected a number");
      q[j] = qs[k][j].get<double>();
    }
    nlohmann::json result = {{"T", matrix_json(robot.fk(q, ws))}};
    for (const auto& [key, frame] : {std::pair<const char*, diffkin::Frame>{"J_space", diffkin::Frame::Space},
                                     {"J_body", diffkin::Frame::Body}, {"J_hybrid", diffkin::Frame::Hybrid}}) {
      robot.jacobian(q, frame, ws, J);
      result[key] = matrix_json(J);
    }
    results.push_back(result);
  }
  return {{"results", results}};
}

}  // namespace

int main() {
  const std::string text((std::istreambuf_iterator<char>(std::cin)), std::istreambuf_iterator<char>());
  try {
    std::cout << respond(text).dump() << "\n";
    return 0;
  } catch (const diffkin::Error& e) {
    std::cout << nlohmann::json{{"error", {{"code", e.code()}, {"message", e.what()}}}}.dump() << "\n";
    return 1;
  }
}
