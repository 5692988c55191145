% QUICKSTART  diffkin in MATLAB or GNU Octave: a robot, its pose and its three Jacobians.
%   The tests run it (matlab/tests/test_examples.m); it asserts what it shows.

addpath(fileparts(fileparts(mfilename('fullpath'))));  % matlab/, the folder that holds +diffkin

robot = diffkin.Robot.load('puma560');            % standard DH, a built-in model (models/)
q = [0, -0.5, 0.8, 0, 0.6, 0];                     % radians

T_w_e = robot.fk(q);                               % 4-by-4 end-effector pose
J_space = robot.jacobian(q, 'space');              % 6-by-6, rows [omega; v]
J_hybrid = robot.jacobian(q, 'hybrid');            % = geometricJacobian of a rigidBodyTree
J_vw = robot.jacobian(q, 'hybrid', 'vw');          % rows [v; omega]: Pinocchio, roboticstoolbox

Q = (2 * rand(1000, 6) - 1) * pi;                  % 1000 configurations, one a row
J_body = robot.jacobian(Q, 'body');                % 6-by-6-by-1000

poe = robot.toPoe('space');                        % the same robot as PoE screws
arm = diffkin.Robot.fromDh([1, 0, 0, 0; 0.8, 0, 0, 0]);   % rows [a alpha d theta]

% The relations of spec/CONVENTIONS.md section 4, and the same robot in two descriptions:
p = T_w_e(1:3, 4);
assert(max(max(abs([eye(3), zeros(3); -diffkin.so3.hat(p), eye(3)] * J_space - J_hybrid))) < 1e-12);
assert(isequal(J_vw, J_hybrid([4:6, 1:3], :)));
assert(max(max(abs(poe.jacobian(q, 'hybrid') - J_hybrid))) < 1e-12);
assert(isequal(size(J_body), [6, 6, 1000]));
T_arm = arm.fk([0.5, -0.3]);                       % planar 2R: x = l1 cos q1 + l2 cos(q1 + q2)
assert(abs(T_arm(1, 4) - (cos(0.5) + 0.8 * cos(0.2))) < 1e-15);

try
    diffkin.Robot.fromPoe([0, 0, 2, 0, 0, 0], eye(4));   % |omega| = 2 is no joint
catch err
    assert(strcmp(err.identifier, 'diffkin:bad_screw_axis'));
    disp(err.message);
end
