function poses = frames(chain, q)
    % FRAMES  The base and every link frame in the world, 4-by-4-by-(n+1), of one configuration.
    %
    %   poses = diffkin.chain.frames(chain, q); poses(:, :, 1) is the base, poses(:, :, i + 1)
    %   link i's frame T_w_ji L_i (spec/CONVENTIONS.md section 6.6): the DH frames of a DH
    %   robot, the joint frames of a PoE robot, the URDF link frames of a URDF robot; n counts
    %   every chain joint, followers included. q: chain.dof finite values, not checked.

    W = diffkin.chain.walk(chain, q);
    n = size(W, 3);
    poses = zeros(4, 4, n + 1);
    poses(:, :, 1) = chain.base;
    for i = 1:n
        poses(:, :, i + 1) = W(:, :, i) * chain.L(:, :, i);
    end
end
