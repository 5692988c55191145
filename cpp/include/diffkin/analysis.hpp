// diffkin::analysis: verification and analysis of differential kinematics, one header per
// concept in analysis/, all of them included here:
//   analysis/task.hpp                the measures, parts, representations, Task, AnalysisWorkspace
//   analysis/derivatives.hpp         the Jacobian's time derivative and the kinematic Hessian
//   analysis/manipulability.hpp      manipulability measures and their gradients
//   analysis/singularities.hpp       velocity and force ellipsoids, singularity analysis
//   analysis/analytic_jacobian.hpp   analytic Jacobians
//   analysis/finite_differences.hpp  central differences of FK and the Jacobian, configurations
//   analysis/check.hpp               finite-difference checks of the Jacobians (check)
//   analysis/equivalent.hpp          equivalence of two descriptions (equivalent)
// and analysis/detail/common.hpp, the helpers they share. Formulas, citations and examples:
// docs/analysis.md. Conventions (twist order, frames): spec/CONVENTIONS.md. Uses only the
// Robot's public API.
#pragma once

#include "analysis/task.hpp"
#include "analysis/detail/common.hpp"
#include "analysis/derivatives.hpp"
#include "analysis/manipulability.hpp"
#include "analysis/singularities.hpp"
#include "analysis/analytic_jacobian.hpp"
#include "analysis/finite_differences.hpp"
#include "analysis/check.hpp"
#include "analysis/equivalent.hpp"
