function tests = test_vectors
    % TEST_VECTORS  FK and the three Jacobians against the peer values of spec/vectors/*.json
    %   (Pinocchio, roboticstoolbox, modern_robotics; spec/generate_vectors.py), on the M path
    %   one configuration at a time and vectorised, and on the compiled path.
    tests = {@mPathSingle, @mPathBatch, @compiledPath, @orderVw, @dhFramesEndAtTheTool, @offChainGroups};
end

function offChainGroups()
    % The groups of the follower before a prismatic joint and of the off-chain leaders (the
    % Panda's right finger, Tiago Pro's fingertip; URDF, so with the compiled reader) are
    % among those the other tests compare, with the joint variables their cases name.
    wanted = {'DH modified with a follower before a prismatic joint', 3
              'panda (URDF), panda_link0 to panda_rightfinger', 8
              'tiago_pro (URDF), base_footprint to gripper_left_fingertip_left_link', 9};
    groups = vectorGroups();
    names = cellfun(@(c) jsonGet(c.model, 'name'), groups, 'UniformOutput', false);
    for k = 1:size(wanted, 1)
        if k > 1 && ~diffkin.internal.compiled()
            continue
        end
        at = find(strcmp(names, wanted{k, 1}), 1);
        expectTrue(~isempty(at), ['the vector tests run the group "', wanted{k, 1}, '"']);
        robot = diffkin.Robot.fromModel(groups{at}.model, groups{at}.file, testPath('spec/vectors'));
        expectTrue(robot.Dof == wanted{k, 2} && size(groups{at}.Q, 2) == wanted{k, 2}, ...
                   sprintf('%s: %d joint variables, got %d', wanted{k, 1}, wanted{k, 2}, robot.Dof));
        if k == 3
            info = robot.jointInfo();
            expectTrue(strcmp(robot.VariableNames{end}, 'gripper_left_finger_joint') && ...
                       robot.VariableChainIndex(end) == 0 && numel(robot.OffChain) == 1 && ...
                       sum(strcmp({info.leader}, 'gripper_left_finger_joint')) == 2, ...
                       'Tiago Pro: gripper_left_finger_joint, off the chain and leading two, ends q');
        end
    end
end

function mPathSingle()
    eachGroup(@(robot, Q, expected, tol, what, ~) single(robot.withBackend('m'), Q, expected, tol, what));
end

function mPathBatch()
    eachGroup(@(robot, Q, expected, tol, what, ~) batch(robot.withBackend('m'), Q, expected, tol, what));
end

function compiledPath()
    requireCompiled();
    eachGroup(@(robot, Q, expected, tol, what, ~) single(robot.withBackend('compiled'), Q, expected, tol, what));
    eachGroup(@(robot, Q, expected, tol, what, ~) batch(robot.withBackend('compiled'), Q, expected, tol, what));
end

function orderVw()
    % Order vw swaps the two halves and changes nothing else (spec/CONVENTIONS.md section 2).
    eachGroup(@(robot, Q, expected, tol, what, ~) swapped(robot, Q, expected, tol, what));
end

function dhFramesEndAtTheTool()
    % For DH robots the last link frame times the tool is the end effector (section 6.6).
    eachGroup(@lastFrame);
end

function swapped(robot, Q, expected, tol, what)
    for backend = testBackends()
        for frame = {'space', 'body', 'hybrid'}
            key = ['J_', frame{1}];
            J_vw = robot.withBackend(backend{1}).jacobian(Q, frame{1}, 'vw');
            expectClose(J_vw, expected.(key)([4:6, 1:3], :, :), tol, [what, ' ', key, ' vw ', backend{1}]);
        end
    end
end

function lastFrame(robot, Q, expected, tol, what, model)
    if ~jsonHas(model, 'dh')
        return
    end
    for k = 1:size(Q, 1)
        poses = robot.frames(Q(k, :));
        expectClose(poses(:, :, end) * robot.Tool, expected.T(:, :, k), tol, [what, ' frames']);
        expectClose(poses(:, :, 1), robot.Base, 0, [what, ' frames base']);
    end
end

function single(robot, Q, expected, tol, what)
    for k = 1:size(Q, 1)
        expectClose(robot.fk(Q(k, :)), expected.T(:, :, k), tol, sprintf('%s T %d', what, k));
        for frame = {'space', 'body', 'hybrid'}
            key = ['J_', frame{1}];
            [J, T] = robot.jacobian(Q(k, :)', frame{1});
            expectClose(J, expected.(key)(:, :, k), tol, sprintf('%s %s %d', what, key, k));
            expectClose(T, expected.T(:, :, k), tol, sprintf('%s T from jacobian %d', what, k));
        end
    end
end

function batch(robot, Q, expected, tol, what)
    expectClose(robot.fk(Q), expected.T, tol, [what, ' T batch']);
    for frame = {'space', 'body', 'hybrid'}
        key = ['J_', frame{1}];
        [J, T] = robot.jacobian(Q, frame{1});
        expectClose(J, expected.(key), tol, [what, ' ', key, ' batch']);
        expectClose(T, expected.T, tol, [what, ' T from the jacobian batch']);
    end
end

function eachGroup(compare)
    % compare(robot, Q, expected, tolerance, what, model) for every group of every vector file.
    groups = vectorGroups();
    for g = 1:numel(groups)
        c = groups{g};
        robot = diffkin.Robot.fromModel(c.model, c.file, testPath('spec/vectors'));
        compare(robot, c.Q, c.expected, c.tolerance, c.what, c.model);
    end
end

function groups = vectorGroups()
    % The groups of every vector file, read once.
    persistent known
    if isempty(known)
        known = readGroups();
    end
    groups = known;
end

function groups = readGroups()
    files = dir(testPath('spec/vectors/*.json'));
    groups = {};
    count = 0;
    for f = {files.name}
        data = testData(['spec/vectors/', f{1}]);
        fileGroups = jsonGet(data, 'groups');
        for g = 1:numel(fileGroups)
            if jsonHas(jsonGet(fileGroups{g}, 'model'), 'urdf') && ~diffkin.internal.compiled()
                continue  % URDF needs the compiled reader
            end
            cases = jsonGet(fileGroups{g}, 'cases');
            N = numel(cases);
            Q = cell2mat(cellfun(@(c) jsonMatrix(jsonGet(c, 'q')), cases', 'UniformOutput', false));
            n = size(Q, 2);
            expected = struct('T', zeros(4, 4, N), 'J_space', zeros(6, n, N), ...
                              'J_body', zeros(6, n, N), 'J_hybrid', zeros(6, n, N));
            for k = 1:N
                expected.T(:, :, k) = jsonMatrix(jsonGet(cases{k}, 'T'));
                for key = {'J_space', 'J_body', 'J_hybrid'}
                    expected.(key{1})(:, :, k) = jsonMatrix(jsonGet(cases{k}, key{1}));
                end
            end
            groups{end + 1} = struct('file', f{1}, 'model', jsonGet(fileGroups{g}, 'model'), 'Q', Q, ...
                                     'expected', expected, 'tolerance', jsonGet(data, 'tolerance', 'abs'), ...
                                     'what', sprintf('%s group %d', f{1}, g)); %#ok<AGROW>
            count = count + N;
        end
    end
    expected = casesIn(files, diffkin.internal.compiled());
    expectTrue(count == expected, sprintf('expected %d cases of spec/vectors, got %d', expected, count));
end

function n = casesIn(files, withUrdf)
    % The cases of the vector files as jsondecode reads them, a reader apart from the package's,
    % so that a group that readGroups leaves out shows as a difference.
    n = 0;
    for f = {files.name}
        data = jsondecode(fileread(testPath(['spec/vectors/', f{1}])));
        groups = data.groups;
        for g = 1:numel(groups)
            if iscell(groups)
                group = groups{g};
            else
                group = groups(g);
            end
            if withUrdf || ~isfield(group.model, 'urdf')
                n = n + numel(group.cases);
            end
        end
    end
end
