function [chain, variables] = chainOf(spec)
    % CHAINOF  The numeric chain that the kernels of diffkin.chain walk (diffkin.Robot.chain).
    %
    %   [chain, variables] = diffkin.internal.chainOf(spec). A robot has two index spaces
    %   (spec/CONVENTIONS.md 6.5): chain joints i = 1 .. n, followers included, and joint
    %   variables k = 1 .. dof, the entries of q: the chain's independent joints and its
    %   off-chain leaders, in chain order, each off-chain leader at the place of its first
    %   follower. Fields of chain:
    %     F           4-by-4-by-(n+1) fixed transforms F_1 .. F_(n+1) (spec/CONVENTIONS.md 6.3)
    %     L           4-by-4-by-n link frames in the joint frames (section 6.6)
    %     turns       1-by-n, 1 where chain joint i turns (revolute, screw), else 0
    %     slide       1-by-n metres of travel along z per unit of joint value: 1 (prismatic),
    %                 the pitch (screw), 0 (revolute)
    %     column      1-by-n joint variable k that drives chain joint i (its leader's, for a
    %                 follower)
    %     multiplier, offset   1-by-n: chain joint i's value = multiplier q(column) + offset
    %     dof         the number of joint variables
    %     mimic       whether the robot has followers (some chain joint follows another joint)
    %     base        the base transform, the first pose of frames(q)
    %   Numbers only, fixed sizes: a MATLAB Function block takes it as a parameter.
    %   variables: 1-by-dof, the leader index of each joint variable k (spec.joints(i).leader
    %   numbering): its chain index i, or n + j for the off-chain leader spec.offChain(j).

    n = numel(spec.types);
    leader = [spec.joints.leader];
    variableOf = zeros(1, n + numel(spec.offChain));  % leader index -> joint variable
    variables = zeros(1, 0);
    for i = 1:n
        own = i;
        if leader(i) > n
            own = leader(i);
        elseif leader(i) > 0
            continue
        end
        if variableOf(own) == 0
            variables(end + 1) = own; %#ok<AGROW>
            variableOf(own) = numel(variables);
        end
    end
    column = variableOf(1:n);
    column(leader > 0) = variableOf(leader(leader > 0));
    chain.F = spec.F;
    chain.L = spec.L;
    chain.turns = double(~strcmp(spec.types, 'prismatic'));
    chain.slide = spec.pitch + strcmp(spec.types, 'prismatic');
    chain.column = column;
    chain.multiplier = [spec.joints.multiplier];
    chain.offset = [spec.joints.offset];
    chain.dof = numel(variables);
    chain.mimic = any(leader > 0);
    chain.base = spec.base;
end
