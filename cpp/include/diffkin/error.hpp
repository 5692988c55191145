// diffkin: the one exception type, with the stable error codes of spec/CONVENTIONS.md §9.
#pragma once

#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

namespace diffkin {

namespace io_detail {

/// `text` with every control character and every byte outside ASCII written as \xHH, so
/// that a message quotes what came without raw bytes (spec/CONVENTIONS.md §8.1). Applying
/// it twice changes nothing.
inline std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f) {
      out += c;
    } else {
      char escaped[5];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", byte);
      out += escaped;
    }
  }
  return out;
}

}  // namespace io_detail

/// Stable error codes (spec/CONVENTIONS.md §9). Every language uses the same strings.
namespace errc {
inline constexpr const char* io_error = "io_error";
inline constexpr const char* json_syntax = "json_syntax";
inline constexpr const char* missing_field = "missing_field";
inline constexpr const char* unknown_field = "unknown_field";
inline constexpr const char* wrong_type = "wrong_type";
inline constexpr const char* wrong_shape = "wrong_shape";
inline constexpr const char* non_finite = "non_finite";
inline constexpr const char* model_form = "model_form";
inline constexpr const char* empty_chain = "empty_chain";
inline constexpr const char* unknown_convention = "unknown_convention";
inline constexpr const char* unknown_joint_type = "unknown_joint_type";
inline constexpr const char* unknown_form = "unknown_form";
inline constexpr const char* unknown_angle_unit = "unknown_angle_unit";
inline constexpr const char* bad_screw_axis = "bad_screw_axis";
inline constexpr const char* bad_prismatic_axis = "bad_prismatic_axis";
inline constexpr const char* not_rigid = "not_rigid";
inline constexpr const char* q_shape = "q_shape";
inline constexpr const char* unknown_frame = "unknown_frame";
inline constexpr const char* unknown_order = "unknown_order";
inline constexpr const char* bad_limits = "bad_limits";
inline constexpr const char* duplicate_name = "duplicate_name";
inline constexpr const char* bad_mimic = "bad_mimic";
inline constexpr const char* zero_axis = "zero_axis";
inline constexpr const char* xml_syntax = "xml_syntax";
inline constexpr const char* urdf_cycle = "urdf_cycle";
inline constexpr const char* urdf_two_parents = "urdf_two_parents";
inline constexpr const char* urdf_missing_link = "urdf_missing_link";
inline constexpr const char* not_in_chain = "not_in_chain";
inline constexpr const char* unsupported_joint = "unsupported_joint";
// diffkin::analysis
inline constexpr const char* unknown_measure = "unknown_measure";
inline constexpr const char* unknown_part = "unknown_part";
inline constexpr const char* unknown_representation = "unknown_representation";
inline constexpr const char* unknown_ellipsoid = "unknown_ellipsoid";
inline constexpr const char* out_of_range = "out_of_range";
inline constexpr const char* representation_singular = "representation_singular";
inline constexpr const char* not_differentiable = "not_differentiable";
inline constexpr const char* mimic_unsupported = "mimic_unsupported";
// diffkin::simd_level, the thread pool
inline constexpr const char* unknown_simd_level = "unknown_simd_level";
inline constexpr const char* unsupported_simd_level = "unsupported_simd_level";
}  // namespace errc

/// Thrown for every invalid input. what() says where (file, field path, joint), what was
/// expected and what came; code() is one of the strings in diffkin::errc.
class Error : public std::invalid_argument {
 public:
  Error(std::string code, const std::string& message) : std::invalid_argument(message), code_(std::move(code)) {}

  /// The stable error code, e.g. "not_rigid".
  const std::string& code() const noexcept { return code_; }

 private:
  std::string code_;
};

}  // namespace diffkin
