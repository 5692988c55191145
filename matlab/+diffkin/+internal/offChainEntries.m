function [leaders, labels] = offChainEntries(offChain, where)
    % OFFCHAINENTRIES  Off-chain leaders given as a struct array (diffkin.Robot.withJointInfo),
    %   as diffkin.internal.applyJointInfo takes them: name, type and limits ([] for none),
    %   and what messages call them ('off-chain leader 1', ...); where prefixes messages.
    %
    %   Errors: diffkin:wrong_type, diffkin:missing_field, diffkin:unknown_field,
    %   diffkin:wrong_shape (limits).

    if ~isstruct(offChain)
        diffkin.internal.raise('wrong_type', sprintf(['%s: offChain: expected a struct array with the ', ...
                                                      'fields name, type and limits, got %s'], where, ...
                                                     diffkin.internal.describe(offChain)));
    end
    m = numel(offChain);
    labels = arrayfun(@(j) sprintf('off-chain leader %d', j), 1:m, 'UniformOutput', false);
    leaders = struct('name', cell(1, m), 'type', '', 'limits', []);
    for key = {'name', 'type'}
        if m > 0 && ~isfield(offChain, key{1})
            diffkin.internal.raise('missing_field', sprintf('%s: offChain: expected a field "%s", got none', ...
                                                            where, key{1}));
        end
    end
    unknown = setdiff(fieldnames(offChain), {'name', 'type', 'limits'});
    if ~isempty(unknown)
        diffkin.internal.raise('unknown_field', sprintf('%s: offChain: unknown field "%s"', where, unknown{1}));
    end
    for j = 1:m
        at = sprintf('%s: off-chain leader %d', where, j);
        leaders(j).name = diffkin.internal.textArg(offChain(j).name, [at, ': name']);
        leaders(j).type = diffkin.internal.textArg(offChain(j).type, [at, ': type']);
        if isfield(offChain, 'limits') && ~isempty(offChain(j).limits)
            leaders(j).limits = diffkin.internal.checkMatrix(reshape(offChain(j).limits, 1, []), ...
                                                             [1, 2], [at, ': limits']);
        end
    end
end
