function J = simulinkJacobian(q, chain) %#codegen
    % SIMULINKJACOBIAN  The body of a MATLAB Function block: the hybrid Jacobian of q.
    %
    %   q: the block's input, the Dof joint values (rad, m); chain: a non-tunable parameter
    %   of the block, robot.chain() of a diffkin.Robot made in the model's workspace. The
    %   output is 6-by-Dof, rows [omega; v], as geometricJacobian's. diffkin.chain.jacobian
    %   takes numeric arrays of fixed sizes and no objects, cells or dynamic fields
    %   (docs/getting-started/matlab.md, "Simulink"); the tests run this function in Octave,
    %   Simulink itself is not tested here.
    J = diffkin.chain.jacobian(chain, q, 'hybrid', 'wv');
end
