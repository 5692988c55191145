function spec = applyJointInfo(spec, info, labels, prefix)
    % APPLYJOINTINFO  A robot description with names, limits and mimics (spec/CONVENTIONS.md 6.5).
    %
    %   spec = diffkin.internal.applyJointInfo(spec, info, labels, prefix)
    %
    %   info: one struct per chain joint with fields name ('' for joint<i>), limits ([] for
    %   none, else [lower, upper] in rad or m) and mimic ([] or a struct with joint, the
    %   1-based chain index of the leader, multiplier and offset); labels: what messages call
    %   each joint ('dh.joints[2]', 'joint 3'). The checks are those of the other languages.
    %
    %   Errors: diffkin:duplicate_name, diffkin:bad_limits, diffkin:bad_mimic (a leader that is
    %   out of range, the joint itself or a follower), diffkin:non_finite (multiplier, offset),
    %   each naming the joint.

    n = numel(spec.types);
    names = cell(1, n);
    for i = 1:n
        id = info(i).name;
        if isempty(id)
            id = sprintf('joint%d', i);
        end
        where = sprintf('%s%s ("%s")', prefix, labels{i}, id);
        before = find(strcmp(names(1:i - 1), id), 1);
        if ~isempty(before)
            diffkin.internal.raise('duplicate_name', sprintf('%s: the name is already used by %s', ...
                                                             where, labels{before}));
        end
        names{i} = id;
        lower = -Inf;
        upper = Inf;
        if ~isempty(info(i).limits)
            lower = info(i).limits(1);
            upper = info(i).limits(2);
        end
        if isnan(lower) || isnan(upper) || lower > upper
            diffkin.internal.raise('bad_limits', sprintf('%s: limits: expected lower <= upper, got [%.15g, %.15g]', ...
                                                         where, lower, upper));
        end
        leader = 0;
        multiplier = 1;
        offset = 0;
        mimic = info(i).mimic;
        if ~isempty(mimic)
            leader = mimic.joint;
            if leader < 1 || leader > n || leader == i || leader ~= round(leader)
                diffkin.internal.raise('bad_mimic', sprintf(['%s: mimics joint index %g, which is ', ...
                                                             'not another joint of the chain'], where, leader));
            end
            if ~isempty(info(leader).mimic)
                diffkin.internal.raise('bad_mimic', sprintf('%s: mimics %s, which is itself a follower', ...
                                                            where, labels{leader}));
            end
            multiplier = mimic.multiplier;
            offset = mimic.offset;
            if ~isfinite(multiplier) || ~isfinite(offset)
                diffkin.internal.raise('non_finite', sprintf(['%s: mimic multiplier and offset must ', ...
                                                              'be finite, got %g and %g'], where, multiplier, offset));
            end
        end
        spec.joints(i) = struct('name', id, 'lower', lower, 'upper', upper, 'leader', leader, ...
                                'multiplier', multiplier, 'offset', offset);
    end
end
