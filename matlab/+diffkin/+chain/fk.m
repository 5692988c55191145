function T_w_e = fk(chain, q)
    % FK  End-effector pose T_w_e(q), 4-by-4, of one configuration.
    %
    %   T_w_e = diffkin.chain.fk(chain, q); chain: robot.chain(), q: chain.dof finite joint
    %   values (rad, m for prismatic joints), not checked. For MATLAB Function blocks (fixed
    %   size); diffkin.Robot's fk checks q and takes batches.

    [~, T_w_e] = diffkin.chain.walk(chain, q);
end
