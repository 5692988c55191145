function [J, T_w_e] = jacobian(chain, q, frame, order)
    % JACOBIAN  The 6-by-dof geometric Jacobian of one configuration, and the pose T_w_e.
    %
    %   [J, T_w_e] = diffkin.chain.jacobian(chain, q, frame, order)
    %
    %   chain: robot.chain(); q: chain.dof finite joint values (rad, m for prismatic joints),
    %   not checked; frame: 'space' (Js), 'body' (Jb) or 'hybrid' (world-aligned at the end
    %   effector); order: 'wv' (rows omega, v) or 'vw' (spec/CONVENTIONS.md sections 2 and 4).
    %   Chain joint i's column of Js is (z, o x z + h z) for a revolute or screw joint with
    %   axis z through o and pitch h, (0, z) for a prismatic one; Jh = [I 0; -[p] I] Js and
    %   Jb = [R' 0; 0 R'] Jh. Column k of J, joint variable k, is the sum of the columns of
    %   the chain joints i with chain.column(i) = k, each times its multiplier: a follower's
    %   adds to its leader's, and an off-chain leader's column is the sum over its followers
    %   (section 6.5). For MATLAB Function blocks (fixed size); diffkin.Robot's jacobian
    %   checks q and takes batches.
    %
    %   Errors: diffkin:unknown_frame, diffkin:unknown_order.

    [W, T_w_e] = diffkin.chain.walk(chain, q);
    n = size(W, 3);
    z = reshape(W(1:3, 3, :), 3, n);
    o = reshape(W(1:3, 4, :), 3, n);
    switch frame
        case 'space'  % o x z: the axis' moment about the world origin
            a = o;
            b = z;
        case {'hybrid', 'body'}  % z x (p - o): about the end-effector origin
            a = z;
            b = T_w_e(1:3, 4) - o;
        otherwise
            message = sprintf('frame: expected ''space'', ''body'' or ''hybrid'', got %s', ...
                              diffkin.internal.describe(frame));
            diffkin.internal.raise('unknown_frame', message);
    end
    moment = a([2, 3, 1], :) .* b([3, 1, 2], :) - a([3, 1, 2], :) .* b([2, 3, 1], :);  % a x b
    J_w = z .* chain.turns;
    J_v = moment .* chain.turns + z .* chain.slide;
    if strcmp(frame, 'body')
        R = T_w_e(1:3, 1:3);
        J_w = R' * J_w;
        J_v = R' * J_v;
    end
    if chain.mimic  % chain joint i's column, times its multiplier, adds to variable column(i)'s
        w = zeros(3, chain.dof);
        v = zeros(3, chain.dof);
        for i = 1:n
            k = chain.column(i);
            w(:, k) = w(:, k) + chain.multiplier(i) * J_w(:, i);
            v(:, k) = v(:, k) + chain.multiplier(i) * J_v(:, i);
        end
        J_w = w;
        J_v = v;
    end
    switch order
        case 'wv'
            J = [J_w; J_v];
        case 'vw'
            J = [J_v; J_w];
        otherwise
            diffkin.internal.raise('unknown_order', sprintf('order: expected ''wv'' or ''vw'', got %s', ...
                                                            diffkin.internal.describe(order)));
    end
end
