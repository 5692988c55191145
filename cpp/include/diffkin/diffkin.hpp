// diffkin: differential kinematics of serial manipulators. One include for the whole
// library (the CMake target diffkin::diffkin): the core (<diffkin/core.hpp>, on Eigen alone),
// model files (nlohmann-json) and URDF (tinyxml2). Conventions: spec/CONVENTIONS.md.
#pragma once

#include "core.hpp"
#include "urdf.hpp"
#include "io.hpp"
