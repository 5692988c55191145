function chain = chainOf(spec)
    % CHAINOF  The numeric chain that the kernels of diffkin.chain walk (diffkin.Robot.chain).
    %
    %   chain = diffkin.internal.chainOf(spec). Fields (n chain joints, dof independent ones):
    %     F           4-by-4-by-(n+1) fixed transforms F_1 .. F_(n+1) (spec/CONVENTIONS.md 6.3)
    %     L           4-by-4-by-n link frames in the joint frames (section 6.6)
    %     turns       1-by-n, 1 where the joint turns (revolute, screw), else 0
    %     slide       1-by-n metres of travel along z per unit of joint value: 1 (prismatic),
    %                 the pitch (screw), 0 (revolute)
    %     column      1-by-n entry of q that drives each joint (its leader's, for a follower)
    %     multiplier, offset   1-by-n: joint value = multiplier q(column) + offset
    %     dof, mimic  the independent joints; whether any joint follows another
    %     base        the base transform, the first pose of frames(q)
    %   Numbers only, fixed sizes: a MATLAB Function block takes it as a parameter.

    n = numel(spec.types);
    leader = [spec.joints.leader];
    independent = find(leader == 0);
    variableOf = zeros(1, n);
    variableOf(independent) = 1:numel(independent);
    column = variableOf;
    column(leader > 0) = variableOf(leader(leader > 0));
    chain.F = spec.F;
    chain.L = spec.L;
    chain.turns = double(~strcmp(spec.types, 'prismatic'));
    chain.slide = spec.pitch + strcmp(spec.types, 'prismatic');
    chain.column = column;
    chain.multiplier = [spec.joints.multiplier];
    chain.offset = [spec.joints.offset];
    chain.dof = numel(independent);
    chain.mimic = any(leader > 0);
    chain.base = spec.base;
end
