function [W, T_w_e] = walk(chain, q)
    % WALK  The joint frames and the end-effector pose of one configuration.
    %
    %   [W, T_w_e] = diffkin.chain.walk(chain, q)
    %
    %   chain: robot.chain(); q: chain.dof finite joint values (rad, m for prismatic joints).
    %   W(:, :, i) is the world pose T_w_ji of joint frame i (z along joint i's axis, origin on
    %   it) and T_w_e the end-effector pose: T(q) = F_1 J_1(q_1) ... F_n J_n(q_n) F_(n+1)
    %   (spec/CONVENTIONS.md section 6.3), each F_i J_i(q_i) formed first for all joints at
    %   once, then multiplied in turn. Fixed-size and allocation-bounded, for MATLAB Function
    %   blocks; does not check q (diffkin.Robot's methods do).

    if chain.mimic
        value = chain.multiplier .* reshape(q(chain.column), 1, []) + chain.offset;
    else
        value = reshape(q, 1, []);
    end
    n = numel(value);
    c = reshape(cos(value .* chain.turns), 1, 1, n);
    s = reshape(sin(value .* chain.turns), 1, 1, n);
    d = reshape(value .* chain.slide, 1, 1, n);
    F = chain.F(:, :, 1:n);
    FJ = F;  % F_i Rz(c, s) Tz(d): columns x and y turn, the origin slides along z
    FJ(:, 1, :) = c .* F(:, 1, :) + s .* F(:, 2, :);
    FJ(:, 2, :) = c .* F(:, 2, :) - s .* F(:, 1, :);
    FJ(:, 4, :) = F(:, 4, :) + d .* F(:, 3, :);
    W = FJ;
    for i = 2:n
        W(:, :, i) = W(:, :, i - 1) * FJ(:, :, i);
    end
    T_w_e = W(:, :, n) * chain.F(:, :, n + 1);
end
