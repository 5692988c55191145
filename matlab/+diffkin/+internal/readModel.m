function spec = readModel(model, source, baseDir)
    % READMODEL  The robot description of a parsed model object (spec/CONVENTIONS.md section 8).
    %
    %   spec = diffkin.internal.readModel(model, source, baseDir)
    %
    %   model: a value of diffkin.internal.parseJson; source: what messages call it (a file
    %   name, '<stdin> model'), '' for none; baseDir: the folder a relative urdf.path resolves
    %   against ('' for the working folder). The checks and their order are those of the C++
    %   and Java readers: unknown fields, types, shapes and finiteness field by field, then the
    %   description (screws, rigid transforms), then the off-chain leaders (dh.off_chain,
    %   poe.off_chain), names, limits and mimics. With "angle_unit": "deg" the DH angles and
    %   the limits and mimic offsets of revolute joints (off-chain leaders included) are
    %   converted to radians.
    %
    %   Errors: every model code of section 9, the message naming the source and the field path
    %   (for example 'arm.json: dh.joints[2].alpha: expected a number, got a string "1.0"').

    root = struct('source', source, 'path', '');
    requireObject(model, root, {'name', 'source', 'angle_unit', 'dh', 'poe', 'urdf', 'base', 'tool'});
    name = optionalText(model, 'name', root);
    optionalText(model, 'source', root);
    angleScale = angleUnit(model, root);
    [dh, hasDh] = member(model, 'dh');
    [poe, hasPoe] = member(model, 'poe');
    [urdf, hasUrdf] = member(model, 'urdf');
    forms = hasDh + hasPoe + hasUrdf;
    if forms ~= 1
        got = 'none';
        if forms > 1
            got = sprintf('%d of them', forms);
        end
        failAt(root, 'model_form', ['expected exactly one of "dh", "poe" and "urdf", got ', got]);
    end
    base = optionalTransform(model, 'base', root);
    tool = optionalTransform(model, 'tool', root);
    if hasDh
        spec = readDh(dh, at(root, 'dh'), angleScale, base, tool);
    elseif hasPoe
        spec = readPoe(poe, at(root, 'poe'), angleScale, base, tool);
    else
        spec = readUrdfForm(urdf, at(root, 'urdf'), baseDir, base, tool);
    end
    if ~isempty(name)
        spec.name = name;
    end
end

function spec = readDh(dh, where, angleScale, base, tool)
    requireObject(dh, where, {'convention', 'joints', 'off_chain'});
    convention = choice(textOf(field(dh, 'convention', where), at(where, 'convention')), ...
                        {'standard', 'modified'}, 'unknown_convention', at(where, 'convention'));
    rowsAt = at(where, 'joints');
    rows = requireArray(field(dh, 'joints', where), rowsAt);
    n = numel(rows);
    if n == 0
        failAt(rowsAt, 'empty_chain', 'expected at least one joint, got none');
    end
    a = zeros(1, n);
    alpha = a;
    d = a;
    theta = a;
    prismatic = false(1, n);
    for i = 1:n
        rowAt = item(rowsAt, i);
        row = rows{i};
        requireObject(row, rowAt, {'type', 'a', 'alpha', 'd', 'theta', 'name', 'limits', 'mimic'});
        type = choice(textOf(field(row, 'type', rowAt), at(rowAt, 'type')), ...
                      {'revolute', 'prismatic'}, 'unknown_joint_type', at(rowAt, 'type'));
        prismatic(i) = strcmp(type, 'prismatic');
        a(i) = number(field(row, 'a', rowAt), at(rowAt, 'a'));
        alpha(i) = angleScale * number(field(row, 'alpha', rowAt), at(rowAt, 'alpha'));
        d(i) = number(field(row, 'd', rowAt), at(rowAt, 'd'));
        theta(i) = angleScale * number(field(row, 'theta', rowAt), at(rowAt, 'theta'));
    end
    base = diffkin.internal.checkRigid(base, label(at(rootOf(where), 'base')));
    tool = diffkin.internal.checkRigid(tool, label(at(rootOf(where), 'tool')));
    spec = diffkin.internal.compileDh(a, alpha, d, theta, prismatic, convention, base, tool);
    spec = jointFields(spec, rows, rowsAt, offChainOf(dh, where, angleScale), at(where, 'off_chain'), angleScale);
end

function spec = readPoe(poe, where, angleScale, base, tool)
    requireObject(poe, where, {'form', 'screws', 'M', 'joints', 'off_chain'});
    form = choice(textOf(field(poe, 'form', where), at(where, 'form')), {'space', 'body'}, ...
                  'unknown_form', at(where, 'form'));
    screwsAt = at(where, 'screws');
    rows = requireArray(field(poe, 'screws', where), screwsAt);
    screws = zeros(numel(rows), 6);
    for i = 1:numel(rows)
        screws(i, :) = vector(rows{i}, item(screwsAt, i), 6);
    end
    M = matrix4(field(poe, 'M', where), at(where, 'M'));
    if isempty(rows)
        failAt(screwsAt, 'empty_chain', 'expected at least one screw, got none');
    end
    M = diffkin.internal.checkRigid(M, label(at(where, 'M')));
    base = diffkin.internal.checkRigid(base, label(at(rootOf(where), 'base')));
    tool = diffkin.internal.checkRigid(tool, label(at(rootOf(where), 'tool')));
    labels = arrayfun(@(k) label(item(screwsAt, k)), 1:numel(rows), 'UniformOutput', false);
    spec = diffkin.internal.compilePoe(screws, M, form, base, tool, labels);
    [joints, hasJoints] = member(poe, 'joints');
    [~, hasOffChain] = member(poe, 'off_chain');
    if ~hasJoints && ~hasOffChain
        return
    end
    jointsAt = at(where, 'joints');
    if ~hasJoints  % off-chain leaders alone: they lead nothing, which jointFields reports
        joints = repmat({struct('keys', {{}}, 'values', {{}})}, 1, numel(rows));
    end
    joints = requireArray(joints, jointsAt);
    if numel(joints) ~= numel(rows)
        failAt(jointsAt, 'wrong_shape', sprintf('expected %d entries, one per screw, got %d', ...
                                                numel(rows), numel(joints)));
    end
    for i = 1:numel(joints)
        requireObject(joints{i}, item(jointsAt, i), {'name', 'limits', 'mimic'});
    end
    spec = jointFields(spec, joints, jointsAt, offChainOf(poe, where, angleScale), at(where, 'off_chain'), ...
                       angleScale);
end

function spec = readUrdfForm(urdf, where, baseDir, base, tool)
    requireObject(urdf, where, {'path', 'base', 'tip'});
    path = textOf(field(urdf, 'path', where), at(where, 'path'));
    links = {'', ''};
    keys = {'base', 'tip'};
    for k = 1:2
        [value, given] = member(urdf, keys{k});
        if given
            links{k} = textOf(value, at(where, keys{k}));
        end
    end
    if ~isempty(baseDir) && ~isAbsolute(path)
        path = fullfile(baseDir, path);
    end
    base = diffkin.internal.checkRigid(base, label(at(rootOf(where), 'base')));
    tool = diffkin.internal.checkRigid(tool, label(at(rootOf(where), 'tool')));
    urdfText = diffkin.internal.readText(path, label(at(where, 'path')));
    prefix = path;
    if ~isempty(where.source)
        prefix = [where.source, ': ', path];
    end
    spec = diffkin.internal.readUrdf(urdfText, links{1}, links{2}, prefix);
    spec = diffkin.internal.specWithBaseTool(spec, base, tool);
end

function yes = isAbsolute(path)
    yes = ~isempty(path) && (path(1) == '/' || path(1) == '\' || ...
                             (numel(path) > 1 && path(2) == ':'));
end

function offChain = offChainOf(form, where, angleScale)
    % The off-chain leaders of dh or poe (spec/CONVENTIONS.md section 8), none when absent:
    % each a name, a type (revolute or prismatic) and optional limits, in rad (or degrees by
    % angle_unit) for revolute ones.
    offChain = struct('name', cell(1, 0), 'type', '', 'limits', []);
    [list, given] = member(form, 'off_chain');
    if ~given
        return
    end
    listAt = at(where, 'off_chain');
    list = requireArray(list, listAt);
    for j = 1:numel(list)
        itemAt = item(listAt, j);
        requireObject(list{j}, itemAt, {'name', 'type', 'limits'});
        offChain(j).name = textOf(field(list{j}, 'name', itemAt), at(itemAt, 'name'));
        offChain(j).type = choice(textOf(field(list{j}, 'type', itemAt), at(itemAt, 'type')), ...
                                  {'revolute', 'prismatic'}, 'unknown_joint_type', at(itemAt, 'type'));
        [limits, hasLimits] = member(list{j}, 'limits');
        if hasLimits
            scale = angleScale;
            if strcmp(offChain(j).type, 'prismatic')
                scale = 1;
            end
            offChain(j).limits = scale * vector(limits, at(itemAt, 'limits'), 2);
        end
    end
end

function spec = jointFields(spec, rows, where, offChain, offChainAt, angleScale)
    % Names, limits and mimics from one object per chain joint (DH rows or poe.joints), and the
    % off-chain leaders that a mimic's joint may name besides the chain joints' given names.
    n = numel(rows);
    info = struct('name', cell(1, n), 'limits', [], 'mimic', []);
    givenNames = cell(1, n);
    for i = 1:n
        rowAt = item(where, i);
        scale = angleScale;
        if strcmp(spec.types{i}, 'prismatic')
            scale = 1;
        end
        givenNames{i} = optionalText(rows{i}, 'name', rowAt);
        info(i).name = givenNames{i};
        [limits, given] = member(rows{i}, 'limits');
        if given
            info(i).limits = scale * vector(limits, at(rowAt, 'limits'), 2);
        end
    end
    m = numel(offChain);
    offLabels = arrayfun(@(j) sprintf('%s[%d]', offChainAt.path, j - 1), 1:m, 'UniformOutput', false);
    leaders = [givenNames, {offChain.name}];  % leader index -> the name a mimic's joint gives
    for j = 1:m
        before = find(strcmp(leaders(1:n + j - 1), offChain(j).name), 1);
        if ~isempty(before)
            if before <= n
                used = sprintf('%s[%d]', where.path, before - 1);
            else
                used = offLabels{before - n};
            end
            message = sprintf('the name "%s" is already used by %s', ...
                              diffkin.internal.printable(offChain(j).name), used);
            failAt(at(item(offChainAt, j), 'name'), 'duplicate_name', message);
        end
    end
    for i = 1:n
        [mimic, given] = member(rows{i}, 'mimic');
        if ~given
            continue
        end
        mimicAt = at(item(where, i), 'mimic');
        requireObject(mimic, mimicAt, {'joint', 'multiplier', 'offset'});
        leader = textOf(field(mimic, 'joint', mimicAt), at(mimicAt, 'joint'));
        k = find(strcmp(leaders, leader), 1);
        if isempty(k)
            failAt(at(mimicAt, 'joint'), 'bad_mimic', sprintf('no joint is named "%s"', ...
                                                              diffkin.internal.printable(leader)));
        end
        scale = angleScale;
        if strcmp(spec.types{i}, 'prismatic')
            scale = 1;
        end
        multiplier = 1;
        offset = 0;
        [value, has] = member(mimic, 'multiplier');
        if has
            multiplier = number(value, at(mimicAt, 'multiplier'));
        end
        [value, has] = member(mimic, 'offset');
        if has
            offset = scale * number(value, at(mimicAt, 'offset'));
        end
        info(i).mimic = struct('joint', k, 'multiplier', multiplier, 'offset', offset);
    end
    labels = arrayfun(@(k) sprintf('%s[%d]', where.path, k - 1), 1:n, 'UniformOutput', false);
    prefix = '';
    if ~isempty(where.source)
        prefix = [where.source, ': '];
    end
    spec = diffkin.internal.applyJointInfo(spec, info, [labels, offLabels], prefix, offChain);
end

function angleScale = angleUnit(model, where)
    angleScale = 1;
    [unit, given] = member(model, 'angle_unit');
    if given
        unit = choice(textOf(unit, at(where, 'angle_unit')), {'rad', 'deg'}, 'unknown_angle_unit', ...
                      at(where, 'angle_unit'));
        if strcmp(unit, 'deg')
            angleScale = pi / 180;
        end
    end
end

function T = optionalTransform(model, key, where)
    T = eye(4);
    [value, given] = member(model, key);
    if given
        T = matrix4(value, at(where, key));
    end
end

function T = matrix4(node, where)
    rows = requireArray(node, where);
    if numel(rows) ~= 4
        failAt(where, 'wrong_shape', sprintf('expected a 4x4 matrix (4 rows), got %d rows', numel(rows)));
    end
    T = zeros(4);
    for r = 1:4
        T(r, :) = vector(rows{r}, item(where, r), 4);
    end
end

function v = vector(node, where, n)
    items = requireArray(node, where);
    if numel(items) ~= n
        failAt(where, 'wrong_shape', sprintf('expected %d numbers, got %d', n, numel(items)));
    end
    v = zeros(1, n);
    for k = 1:n
        v(k) = number(items{k}, item(where, k));
    end
end

function x = number(node, where)
    if ~isnumeric(node) || ~isscalar(node)
        failAt(where, 'wrong_type', ['expected a number, got ', kind(node)]);
    end
    if ~isfinite(node)
        failAt(where, 'non_finite', 'expected a finite number, got one that overflows a double');
    end
    x = node;
end

function s = textOf(node, where)
    if ~ischar(node)
        failAt(where, 'wrong_type', ['expected a string, got ', kind(node)]);
    end
    s = node;
end

function s = optionalText(object, key, where)
    s = '';
    [value, given] = member(object, key);
    if given
        s = textOf(value, at(where, key));
    end
end

function id = choice(id, ids, code, where)
    if ~any(strcmp(id, ids))
        failAt(where, code, sprintf('expected %s, got "%s"', ...
                                    strjoin(strcat('"', ids, '"'), ' or '), diffkin.internal.printable(id)));
    end
end

function value = field(object, key, where)
    [value, given] = member(object, key);
    if ~given
        failAt(where, 'missing_field', sprintf('expected a field "%s", got none', key));
    end
end

function [value, given] = member(object, key)
    k = find(strcmp(object.keys, key), 1);
    given = ~isempty(k);
    value = [];
    if given
        value = object.values{k};
    end
end

function requireObject(node, where, allowed)
    if ~isstruct(node)
        failAt(where, 'wrong_type', ['expected an object, got ', kind(node)]);
    end
    unknown = find(~ismember(node.keys, allowed), 1);
    if ~isempty(unknown)
        failAt(where, 'unknown_field', sprintf('unknown field "%s"; expected only %s', ...
                                               diffkin.internal.printable(node.keys{unknown}), ...
                                               strjoin(sort(allowed), ', ')));
    end
end

function items = requireArray(node, where)
    if ~iscell(node)
        failAt(where, 'wrong_type', ['expected an array, got ', kind(node)]);
    end
    items = node;
end

function s = kind(node)
    % The JSON type of a value, for messages.
    if isstruct(node)
        s = 'an object';
    elseif iscell(node)
        s = 'an array';
    elseif ischar(node)
        s = sprintf('a string "%s"', diffkin.internal.printable(node));
    elseif islogical(node)
        words = {'false', 'true'};
        s = ['a boolean ', words{node + 1}];
    elseif isempty(node)
        s = 'null';
    else
        s = sprintf('a number %.15g', node);
    end
end

function child = at(where, name)
    child = where;
    if isempty(where.path)
        child.path = name;
    else
        child.path = [where.path, '.', name];
    end
end

function child = item(where, k)
    child = where;
    child.path = sprintf('%s[%d]', where.path, k - 1);
end

function root = rootOf(where)
    root = struct('source', where.source, 'path', '');
end

function s = label(where)
    % "source: path", or "source: (top level)"; without a source, the path alone.
    s = where.path;
    if isempty(s)
        s = '(top level)';
    end
    if ~isempty(where.source)
        s = [where.source, ': ', s];
    end
end

function failAt(where, code, message)
    diffkin.internal.raise(code, [label(where), ': ', message]);
end
