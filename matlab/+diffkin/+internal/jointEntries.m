function [entries, labels] = jointEntries(info, n, where)
    % JOINTENTRIES  Joint information given as a struct array of n chain joints
    %   (diffkin.Robot.withJointInfo, fromDh), as diffkin.internal.applyJointInfo takes it, and
    %   what messages call the joints ('joint 1', ...); where prefixes messages. A mimic's
    %   joint stays a name or an index, which applyJointInfo resolves.
    %
    %   Errors: diffkin:wrong_shape, diffkin:wrong_type, diffkin:missing_field.

    if ~isstruct(info) || numel(info) ~= n
        diffkin.internal.raise('wrong_shape', sprintf('%s: expected a struct array of %d joints, got %s', ...
                                                      where, n, diffkin.internal.describe(info)));
    end
    labels = arrayfun(@(k) sprintf('joint %d', k), 1:n, 'UniformOutput', false);
    entries = struct('name', cell(1, n), 'limits', [], 'mimic', []);
    names = cell(1, n);
    for i = 1:n
        if isfield(info, 'name') && ~isempty(info(i).name)
            names{i} = diffkin.internal.textArg(info(i).name, sprintf('%s: joint %d: name', where, i));
        end
        entries(i).name = names{i};
        if isfield(info, 'limits') && ~isempty(info(i).limits)
            entries(i).limits = diffkin.internal.checkMatrix(reshape(info(i).limits, 1, []), ...
                                                             [1, 2], sprintf('%s: joint %d: limits', where, i));
        end
    end
    if ~isfield(info, 'mimic')
        return
    end
    for i = 1:n
        mimic = info(i).mimic;
        if isempty(mimic)
            continue
        end
        at = sprintf('%s: joint %d: mimic', where, i);
        if ~isstruct(mimic) || ~isfield(mimic, 'joint')
            diffkin.internal.raise('missing_field', sprintf('%s: expected a struct with a field "joint"', at));
        end
        leader = mimic.joint;  % a name is found by diffkin.internal.applyJointInfo
        if isa(leader, 'string') && isscalar(leader)
            leader = char(leader);
        end
        entry = struct('joint', leader, 'multiplier', 1, 'offset', 0);
        for key = {'multiplier', 'offset'}
            if isfield(mimic, key{1})
                entry.(key{1}) = diffkin.internal.checkMatrix(mimic.(key{1}), [1, 1], [at, '.', key{1}]);
            end
        end
        entries(i).mimic = entry;
    end
end
