function T = unstack(T3)
    % UNSTACK  The 4-by-4-by-N poses of the 3N-by-4 stacked rows of diffkin.chain.walkBatch.

    N = size(T3, 1) / 3;
    T = zeros(4, 4, N);
    T(1:3, :, :) = permute(reshape(T3, 3, N, 4), [1, 3, 2]);
    T(4, 4, :) = 1;
end
