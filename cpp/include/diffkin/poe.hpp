// diffkin::poe: product-of-exponentials screws in space and body form (spec/CONVENTIONS.md §6.1).
#pragma once

#include <Eigen/Core>

#include "se3.hpp"

namespace diffkin {

/// Space form: T = e^{[S_1] q_1} ... e^{[S_n] q_n} M. Body form: T = M e^{[B_1] q_1} ... e^{[B_n] q_n}.
enum class PoeForm { Space, Body };

inline constexpr Names<PoeForm, 2> poe_form_names{errc::unknown_form,
                                                  {{{PoeForm::Space, "space"}, {PoeForm::Body, "body"}}}};

/// n screws, one per row, each in order (omega, v).
using Screws = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;

namespace poe {

/// B_i = Ad_{M^-1} S_i for every row. M must be rigid.
inline Screws space_to_body(const Screws& S, const Eigen::Matrix4d& M) {
  return (se3::adjoint(se3::inverse(M)) * S.transpose()).transpose();
}

/// S_i = Ad_M B_i for every row. M must be rigid.
inline Screws body_to_space(const Screws& B, const Eigen::Matrix4d& M) {
  return (se3::adjoint(M) * B.transpose()).transpose();
}

}  // namespace poe
}  // namespace diffkin
