function [J, T_w_f] = jacobians(chain, Q, frame, order, links, T_link_frame)
    % JACOBIANS  The Jacobians and poses of frames on links, for N configurations in one walk.
    %
    %   [J, T_w_f] = diffkin.chain.jacobians(chain, Q, frame, order, links, T_link_frame)
    %
    %   chain: robot.chain(); Q: N-by-dof finite joint values (one row for one configuration),
    %   not checked; frame 'space', 'body' or 'hybrid', order 'wv' or 'vw' as in
    %   diffkin.chain.jacobian; links: 1-by-count link indices k in 0..n (0 the base, i the
    %   link after chain joint i) and T_link_frame: 4-by-4-by-count rigid transforms, not
    %   checked, so that frame f is T_w_f = frames(q)[k] T_link_frame (spec/CONVENTIONS.md
    %   section 6.7). J is 6-by-dof-by-count-by-N, J(:, :, f, k) frame f's Jacobian at
    %   configuration k; T_w_f is 4-by-4-by-count-by-N (for N = 1 the trailing dimension
    %   drops: 6-by-dof-by-count and 4-by-4-by-count).
    %
    %   The chain is walked once for all configurations, stacked as in
    %   diffkin.chain.walkBatch, keeping each joint frame; each joint's space column
    %   (z, o x z + h z), or (0, z), is formed once, and frame f's space Jacobian is the sum of
    %   the columns of the chain joints i <= k_f, each times its multiplier added to the
    %   column of its joint variable chain.column(i) (a follower's to its leader's, so that
    %   an off-chain leader's column sums its followers'): one product with a 0/1 mask per
    %   frame. The hybrid Jacobian
    %   shifts the reference point to the frame's origin p_f, [I 0; -[p_f] I] Js, and the
    %   body one turns the hybrid one to the frame's axes, [R_f' 0; 0 R_f'] Jh. For MATLAB
    %   Function blocks (fixed size); diffkin.Robot's jacobians checks its input.
    %
    %   Errors: diffkin:unknown_frame, diffkin:unknown_order.

    if ~strcmp(frame, 'space') && ~strcmp(frame, 'body') && ~strcmp(frame, 'hybrid')
        diffkin.internal.raise('unknown_frame', sprintf(['frame: expected ''space'', ''body'' ', ...
                                                         'or ''hybrid'', got %s'], diffkin.internal.describe(frame)));
    end
    if ~strcmp(order, 'wv') && ~strcmp(order, 'vw')
        diffkin.internal.raise('unknown_order', sprintf('order: expected ''wv'' or ''vw'', got %s', ...
                                                        diffkin.internal.describe(order)));
    end
    N = size(Q, 1);
    n = numel(chain.column);
    dof = chain.dof;
    links = reshape(links, 1, []);
    count = numel(links);
    % The walk: W(:, :, i) the stacked top rows [R o] of joint frame i (3N-by-4).
    value = Q(:, chain.column) .* chain.multiplier + chain.offset;  % N-by-n
    stacked = reshape(repmat(1:N, 3, 1), [], 1);
    c = cos(value(stacked, :));
    s = sin(value(stacked, :));
    d = value(stacked, :) .* chain.slide;
    T3 = repmat(chain.F(1:3, :, 1), N, 1);
    W = zeros(3 * N, 4, n);
    for i = 1:n
        if i > 1
            T3 = T3 * chain.F(:, :, i);
        end
        if chain.turns(i)
            x = T3(:, 1);
            T3(:, 1) = c(:, i) .* x + s(:, i) .* T3(:, 2);
            T3(:, 2) = c(:, i) .* T3(:, 2) - s(:, i) .* x;
        end
        if chain.slide(i) ~= 0
            T3(:, 4) = T3(:, 4) + d(:, i) .* T3(:, 3);
        end
        W(:, :, i) = T3;
    end
    % Each joint's space column, once: (3, N, n) halves.
    z = reshape(W(:, 3, :), 3, N, n);
    o = reshape(W(:, 4, :), 3, N, n);
    turns = reshape(chain.turns, 1, 1, n);
    w_s = z .* turns;
    v_s = cross3(o, z) .* turns + z .* reshape(chain.slide, 1, 1, n);
    % Frame f's space Jacobian: the columns of joints i <= k_f, into the entries of q.
    A = zeros(n, dof);
    A(sub2ind([n, dof], 1:n, chain.column)) = chain.multiplier;
    B = reshape(((1:n)' <= reshape(links, 1, 1, count)) .* A, n, dof * count);  % n-by-dof-by-count
    J_w = reshape(reshape(w_s, 3 * N, n) * B, 3, N, dof, count);
    J_v = reshape(reshape(v_s, 3 * N, n) * B, 3, N, dof, count);
    % The frames' poses: each link pose once (links asked for), then T_link_frame.
    P = zeros(3 * N, 4, count);
    for k = reshape(unique(links), 1, [])
        if k == 0
            T_w_link = repmat(chain.base(1:3, :), N, 1);
        else
            T_w_link = W(:, :, k) * chain.L(:, :, k);
        end
        for f = find(links == k)
            P(:, :, f) = T_w_link * T_link_frame(:, :, f);
        end
    end
    P = reshape(P, 3, N, 4, count);
    if ~strcmp(frame, 'space')  % v + w x p_f: the velocity of the point at the frame's origin
        J_v = J_v + cross3(J_w, P(:, :, 4, :));
    end
    if strcmp(frame, 'body')  % R_f' times both halves: entry b of R' x is sum_r R(r, b) x(r)
        J_w = turnBack(P, J_w);
        J_v = turnBack(P, J_v);
    end
    if strcmp(order, 'wv')
        J = [J_w; J_v];
    else
        J = [J_v; J_w];
    end
    J = permute(J, [1, 3, 4, 2]);  % 6-by-dof-by-count-by-N
    if nargout > 1
        T_w_f = zeros(4, 4, count, N);
        T_w_f(1:3, :, :, :) = permute(P, [1, 3, 4, 2]);
        T_w_f(4, 4, :, :) = 1;
    end
end

function c = cross3(a, b)
    % a x b along the first dimension, the others broadcast.
    c = [a(2, :, :, :) .* b(3, :, :, :) - a(3, :, :, :) .* b(2, :, :, :)
         a(3, :, :, :) .* b(1, :, :, :) - a(1, :, :, :) .* b(3, :, :, :)
         a(1, :, :, :) .* b(2, :, :, :) - a(2, :, :, :) .* b(1, :, :, :)];
end

function y = turnBack(P, x)
    % R_f' x for each configuration and frame: P is (3, N, 4, count), x (3, N, dof, count).
    y = [sum(P(:, :, 1, :) .* x, 1); sum(P(:, :, 2, :) .* x, 1); sum(P(:, :, 3, :) .* x, 1)];
end
