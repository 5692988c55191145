// The C++ example of the README, built against an installed diffkin (diffkin::diffkin): a
// built-in model by name ("ur5" unless another name or a file is given), from any folder.
#include <diffkin/diffkin.hpp>
#include <iostream>

int main(int argc, char** argv) {
  try {
    diffkin::Robot robot = diffkin::load(argc > 1 ? argv[1] : "ur5");
    diffkin::Workspace ws(robot);
    Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(robot.dof(), 0.2, -0.6);
    Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, robot.dof());
    robot.jacobian(q, diffkin::Frame::Hybrid, ws, J);  // allocation-free
    Eigen::Matrix4d T = robot.fk(q, ws);
    std::cout << "T =\n" << T << "\n\nJ_hybrid =\n" << J << "\n";
  } catch (const diffkin::Error& e) {
    std::cerr << "consumer: [" << e.code() << "] " << e.what() << "\n";
    return 1;
  }
  return 0;
}
