function [J, T_w_e] = jacobianBatch(chain, Q, frame, order)
    % JACOBIANBATCH  Jacobians of N configurations, 6-by-dof-by-N, vectorised over them.
    %
    %   [J, T_w_e] = diffkin.chain.jacobianBatch(chain, Q, frame, order); Q: N-by-dof finite
    %   joint values, not checked; frame and order as in diffkin.chain.jacobian, whose columns
    %   this computes for all configurations with element-wise operations on 3-by-N-by-n
    %   arrays. T_w_e: the poses, 4-by-4-by-N.
    %
    %   Errors: diffkin:unknown_frame, diffkin:unknown_order.

    isBody = strcmp(frame, 'body');
    if ~isBody && ~strcmp(frame, 'space') && ~strcmp(frame, 'hybrid')
        diffkin.internal.raise('unknown_frame', sprintf(['frame: expected ''space'', ''body'' ', ...
                                                         'or ''hybrid'', got %s'], diffkin.internal.describe(frame)));
    end
    if ~strcmp(order, 'wv') && ~strcmp(order, 'vw')
        diffkin.internal.raise('unknown_order', sprintf('order: expected ''wv'' or ''vw'', got %s', ...
                                                        diffkin.internal.describe(order)));
    end
    [Z, O, T3] = diffkin.chain.walkBatch(chain, Q);
    N = size(Q, 1);
    n = size(Z, 2);
    z = reshape(Z, 3, N, n);  % (component, configuration, joint)
    o = reshape(O, 3, N, n);
    if strcmp(frame, 'space')  % o x z
        a = o;
        b = z;
    else  % z x (p - o)
        a = z;
        b = reshape(T3(:, 4), 3, N) - o;
    end
    moment = [a(2, :, :) .* b(3, :, :) - a(3, :, :) .* b(2, :, :)
              a(3, :, :) .* b(1, :, :) - a(1, :, :) .* b(3, :, :)
              a(1, :, :) .* b(2, :, :) - a(2, :, :) .* b(1, :, :)];
    turns = reshape(chain.turns, 1, 1, n);
    J_w = z .* turns;
    J_v = moment .* turns + z .* reshape(chain.slide, 1, 1, n);
    if isBody  % R' times both halves: entry b of R' x is sum_r R(r, b) x(r)
        R = reshape(T3(:, 1:3), 3, N, 3);
        J_w = [sum(R(:, :, 1) .* J_w, 1); sum(R(:, :, 2) .* J_w, 1); sum(R(:, :, 3) .* J_w, 1)];
        J_v = [sum(R(:, :, 1) .* J_v, 1); sum(R(:, :, 2) .* J_v, 1); sum(R(:, :, 3) .* J_v, 1)];
    end
    if strcmp(order, 'wv')
        J = [J_w; J_v];
    else
        J = [J_v; J_w];
    end
    if chain.mimic  % chain joint i's column, times its multiplier, adds to variable column(i)'s
        chainColumns = J;
        J = zeros(6, N, chain.dof);
        for i = 1:n
            k = chain.column(i);
            J(:, :, k) = J(:, :, k) + chain.multiplier(i) * chainColumns(:, :, i);
        end
    end
    J = permute(J, [1, 3, 2]);
    if nargout > 1
        T_w_e = diffkin.chain.unstack(T3);
    end
end
