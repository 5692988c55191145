function T_w_e = fkBatch(chain, Q)
    % FKBATCH  End-effector poses of N configurations, 4-by-4-by-N, vectorised over them.
    %
    %   T_w_e = diffkin.chain.fkBatch(chain, Q); Q: N-by-dof finite joint values, not checked
    %   (diffkin.Robot's fk checks them and calls this for an N-by-dof q).

    [~, ~, T3] = diffkin.chain.walkBatch(chain, Q);
    T_w_e = diffkin.chain.unstack(T3);
end
