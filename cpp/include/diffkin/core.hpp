// diffkin's core: kinematics, Jacobians, analysis and the SIMD levels, on Eigen alone (the
// CMake target diffkin::core, pkg-config diffkin-core). Robots come from DH rows or PoE
// screws in code; model files and URDFs are <diffkin/io.hpp> and <diffkin/urdf.hpp>
// (diffkin::io), and <diffkin/diffkin.hpp> is both. Conventions: spec/CONVENTIONS.md.
#pragma once

#include "error.hpp"
#include "so3.hpp"
#include "se3.hpp"
#include "joint.hpp"
#include "dh.hpp"
#include "poe.hpp"
#include "thread_pool.hpp"
#include "robot.hpp"
#include "jacobian.hpp"
#include "analysis.hpp"
