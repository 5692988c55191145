function spec = applyJointInfo(spec, info, labels, prefix, offChain)
    % APPLYJOINTINFO  A robot description with names, limits and mimics (spec/CONVENTIONS.md 6.5).
    %
    %   spec = diffkin.internal.applyJointInfo(spec, info, labels, prefix, offChain)
    %
    %   info: one struct per chain joint i (1 .. n) with fields name ('' for joint<i>), limits
    %   ([] for none, else [lower, upper] in rad or m) and mimic ([] or a struct with joint,
    %   the leader, multiplier and offset); offChain (optional, default none): one struct per
    %   off-chain leader j (1 .. m) with fields name, type ('revolute' or 'prismatic') and
    %   limits. A mimic's joint is the leader's name, or its leader index: the chain index i of
    %   a chain joint, or n + j for off-chain leader j. labels: what messages call the chain
    %   joints and then the off-chain leaders, n + m entries ('dh.joints[2]', 'joint 3',
    %   'dh.off_chain[0]'). The checks are those of the other languages.
    %
    %   The result's joints (one per chain joint) hold name, lower, upper, leader (0 for an
    %   independent joint, else a leader index), multiplier and offset, and its offChain (one
    %   per off-chain leader: name, type, lower, upper) lists the off-chain leaders in the
    %   order of their joint variables, each at its first follower's place, the leader indices
    %   renumbered to match.
    %
    %   Errors: diffkin:duplicate_name (over the chain joints and the off-chain leaders),
    %   diffkin:missing_field (an off-chain leader without a name), diffkin:unknown_joint_type
    %   (an off-chain leader neither revolute nor prismatic), diffkin:bad_limits,
    %   diffkin:bad_mimic (a leader that is missing, out of range, the joint itself or a
    %   follower; an off-chain leader that leads no chain joint), diffkin:non_finite
    %   (multiplier, offset), each naming the joint.

    if nargin < 5
        offChain = struct('name', cell(1, 0), 'type', '', 'limits', []);
    end
    n = numel(spec.types);
    m = numel(offChain);
    names = cell(1, n + m);
    where = cell(1, n + m);
    lower = -Inf(1, n + m);
    upper = Inf(1, n + m);
    types = cell(1, m);
    for k = 1:n + m
        if k <= n
            id = info(k).name;
            if isempty(id)
                id = sprintf('joint%d', k);
            end
            limits = info(k).limits;
        else
            id = offChain(k - n).name;
            if isempty(id)
                diffkin.internal.raise('missing_field', sprintf('%s%s: an off-chain leader needs a name', ...
                                                                prefix, labels{k}));
            end
            limits = offChain(k - n).limits;
        end
        where{k} = sprintf('%s%s ("%s")', prefix, labels{k}, id);
        before = find(strcmp(names(1:k - 1), id), 1);
        if ~isempty(before)
            diffkin.internal.raise('duplicate_name', sprintf('%s: the name is already used by %s', ...
                                                             where{k}, labels{before}));
        end
        names{k} = id;
        if k > n
            types{k - n} = offChain(k - n).type;
            if ~ischar(types{k - n}) || ~any(strcmp(types{k - n}, {'revolute', 'prismatic'}))
                diffkin.internal.raise('unknown_joint_type', sprintf(['%s: type: expected ''revolute'' or ', ...
                                                                      '''prismatic'', got %s'], where{k}, ...
                                                                     diffkin.internal.describe(types{k - n})));
            end
        end
        if ~isempty(limits)
            lower(k) = limits(1);
            upper(k) = limits(2);
        end
        if isnan(lower(k)) || isnan(upper(k)) || lower(k) > upper(k)
            diffkin.internal.raise('bad_limits', sprintf('%s: limits: expected lower <= upper, got [%.15g, %.15g]', ...
                                                         where{k}, lower(k), upper(k)));
        end
    end
    leader = zeros(1, n);
    multiplier = ones(1, n);
    offset = zeros(1, n);
    for i = 1:n
        mimic = info(i).mimic;
        if isempty(mimic)
            continue
        end
        k = mimic.joint;
        if ischar(k)
            k = find(strcmp(names, mimic.joint), 1);
            if isempty(k)
                diffkin.internal.raise('bad_mimic', sprintf('%s: mimic.joint: no joint is named "%s"', where{i}, ...
                                                            diffkin.internal.printable(mimic.joint)));
            end
        end
        if ~isnumeric(k) || ~isscalar(k) || ~(k >= 1 && k <= n + m) || k == i || k ~= round(k)
            got = diffkin.internal.describe(k);
            if isnumeric(k) && isscalar(k)
                got = sprintf('%g', k);
            end
            range = sprintf('not another joint of the chain (1 .. %d)', n);
            if m > 0
                range = sprintf('neither another joint of the chain (1 .. %d) nor an off-chain leader (%d .. %d)', ...
                                n, n + 1, n + m);
            end
            message = sprintf('%s: mimics joint index %s, which is %s', where{i}, got, range);
            diffkin.internal.raise('bad_mimic', message);
        end
        if k <= n && ~isempty(info(k).mimic)
            diffkin.internal.raise('bad_mimic', sprintf('%s: mimics %s ("%s"), which is itself a follower', ...
                                                        where{i}, labels{k}, names{k}));
        end
        multiplier(i) = mimic.multiplier;
        offset(i) = mimic.offset;
        if ~isfinite(multiplier(i)) || ~isfinite(offset(i))
            message = sprintf('%s: mimic multiplier and offset must be finite, got %g and %g', where{i}, ...
                              multiplier(i), offset(i));
            diffkin.internal.raise('non_finite', message);
        end
        leader(i) = k;
    end
    % The off-chain leaders in the order of their joint variables: by their first follower.
    order = zeros(1, 0);
    for i = 1:n
        if leader(i) > n && ~any(order == leader(i) - n)
            order(end + 1) = leader(i) - n; %#ok<AGROW>
        end
    end
    idle = find(~ismember(1:m, order), 1);
    if ~isempty(idle)
        diffkin.internal.raise('bad_mimic', sprintf(['%s: no chain joint follows it; an off-chain leader ', ...
                                                     'must lead at least one'], where{n + idle}));
    end
    renumbered = zeros(1, m);
    renumbered(order) = n + (1:m);
    off = leader > n;
    leader(off) = renumbered(leader(off) - n);
    for i = 1:n
        spec.joints(i) = struct('name', names{i}, 'lower', lower(i), 'upper', upper(i), 'leader', leader(i), ...
                                'multiplier', multiplier(i), 'offset', offset(i));
    end
    spec.offChain = struct('name', names(n + order), 'type', types(order), ...
                           'lower', num2cell(lower(n + order)), 'upper', num2cell(upper(n + order)));
end
