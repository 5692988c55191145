function [Z, O, T3] = walkBatch(chain, Q)
    % WALKBATCH  Joint axes, joint origins and end-effector poses of N configurations at once.
    %
    %   [Z, O, T3] = diffkin.chain.walkBatch(chain, Q), Q: N-by-dof finite joint values.
    %   The N poses are walked together, stacked: T3 is 3N-by-4, rows 3k-2 .. 3k the top three
    %   rows [R p] of configuration k, so that a fixed transform F_i is one product T3 * F_i for
    %   all of them and a joint's turn and slide are element-wise. Z(:, i) and O(:, i) (3N-by-1,
    %   stacked alike) are joint i's world axis and origin; T3 ends as the end-effector poses.

    N = size(Q, 1);
    n = numel(chain.column);
    value = Q(:, chain.column) .* chain.multiplier + chain.offset;  % N-by-n
    stacked = reshape(repmat(1:N, 3, 1), [], 1);  % row k of Q for rows 3k-2 .. 3k of T3
    c = cos(value(stacked, :));
    s = sin(value(stacked, :));
    d = value(stacked, :) .* chain.slide;
    T3 = repmat(chain.F(1:3, :, 1), N, 1);
    Z = zeros(3 * N, n);
    O = zeros(3 * N, n);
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
        Z(:, i) = T3(:, 3);
        O(:, i) = T3(:, 4);
    end
    T3 = T3 * chain.F(:, :, n + 1);
end
