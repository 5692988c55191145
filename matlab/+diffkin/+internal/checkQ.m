function [q, isBatch] = checkQ(q, dof, names)
    % CHECKQ  Joint values for one configuration (a vector of dof) or N (an N-by-dof matrix).
    %
    %   [q, isBatch] = diffkin.internal.checkQ(q, dof, names) returns q as a double row (one
    %   configuration) or an N-by-dof double matrix (isBatch); names: the joint names, for
    %   messages. A robot with one joint takes an N-by-1 column as N configurations.
    %
    %   Errors: diffkin:wrong_type (not real numbers), diffkin:q_shape, diffkin:non_finite,
    %   diffkin:out_of_range (a value beyond 1e100 in magnitude, spec/CONVENTIONS.md section
    %   8.1), naming the configuration and the joint.

    if ~isnumeric(q) || ~isreal(q)
        diffkin.internal.raise('wrong_type', sprintf('q: expected real joint values, got %s', ...
                                                     diffkin.internal.describe(q)));
    end
    if isvector(q) && numel(q) == dof
        isBatch = false;
        q = reshape(full(double(q)), 1, dof);
    elseif ismatrix(q) && size(q, 2) == dof
        isBatch = true;
        q = full(double(q));
    else
        diffkin.internal.raise('q_shape', sprintf(['q: expected %d joint values (a vector), or ', ...
                                                   'an N-by-%d matrix of N configurations, got %s'], dof, dof, ...
                                                  diffkin.internal.describe(q)));
    end
    if ~all(isfinite(q(:)))
        [k, j] = find(~isfinite(q), 1);
        diffkin.internal.raise('non_finite', sprintf('%s: expected a finite joint value, got %g', ...
                                                     position(k, j, isBatch, names), q(k, j)));
    end
    if any(abs(q(:)) > 1e100)  % no robot moves that far; beyond it a pose may overflow
        [k, j] = find(abs(q) > 1e100, 1);
        diffkin.internal.raise('out_of_range', sprintf(['%s: expected a joint value of magnitude at ', ...
                                                        'most 1e100, got %g'], position(k, j, isBatch, names), ...
                                                       q(k, j)));
    end
end

function where = position(k, j, isBatch, names)
    % Where joint value (k, j) is, for messages.
    if isBatch
        where = sprintf('q(%d, %d) (configuration %d, joint %d, "%s")', k, j, k, j, names{j});
    else
        where = sprintf('q(%d) (joint %d, "%s")', j, j, names{j});
    end
end
