// diffkin: differential kinematics of serial manipulators. One include for the whole
// library. Conventions: spec/CONVENTIONS.md.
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
#include "urdf.hpp"
#include "io.hpp"
