function tests = test_models
    % TEST_MODELS  Built-in models by name, model files in degrees, URDF chains and their link
    %   frames, and mimic joints in model files and URDF.
    tests = {@builtInModels, @degrees, @urdfFrames, @poeFramesAreJointFrames, @mimicInAModel, ...
             @mimicInUrdf, @jointInfoApi, @dhStructRows, @names};
end

function builtInModels()
    names = diffkin.Robot.models();
    expected = {'iiwa14', 'irb120', 'panda', 'planar2r', 'planar3r', 'puma560', 'stanford', 'ur10', 'ur5'};
    expectTrue(all(ismember(expected, names)), ['built-in models: ', strjoin(names, ', ')]);
    q = 0.1 * (1:7);
    for k = 1:numel(names)
        byName = diffkin.Robot.load(names{k});
        byPath = diffkin.Robot.load(testPath(['models/', names{k}, '.json']));
        expectClose(byName.fk(q(1:byName.Dof)), byPath.fk(q(1:byPath.Dof)), 0, names{k});
        expectTrue(~isempty(byName.Name), [names{k}, ' has a name']);
    end
end

function degrees()
    % angle_unit deg covers alpha, theta and revolute limits; q stays in radians.
    iiwa = diffkin.Robot.load('iiwa14');
    expectClose(iiwa.Limits(1, :), [-170, 170] * pi / 180, 1e-15, 'A1 limits in rad');
    expectTrue(strcmp(iiwa.JointNames{1}, 'A1'), 'joint names from the file');
    text = ['{"angle_unit": "deg", "dh": {"convention": "standard", "joints": [', ...
            '{"type": "revolute", "a": 1, "alpha": 90, "d": 0, "theta": 30, "limits": [-90, 90]}, ', ...
            '{"type": "prismatic", "a": 0, "alpha": 0, "d": 0.5, "theta": 0, "limits": [0, 0.3]}]}}'];
    robot = diffkin.Robot.fromJson(text);
    radians = diffkin.Robot.fromDh([1, pi / 2, 0, pi / 6; 0, 0, 0.5, 0], 'Types', {'revolute', 'prismatic'});
    expectClose(robot.fk([0.2, 0.1]), radians.fk([0.2, 0.1]), 1e-15, 'degrees in the file');
    expectClose(robot.Limits, [-pi / 2, pi / 2; 0, 0.3], 1e-15, 'revolute limits converted, prismatic kept');
end

function urdfFrames()
    % frames(q) of a URDF robot are its link frames: a moving link's origin is on its joint's
    % axis, so the space Jacobian's column is (w, o x w), and the axis is fixed in the link.
    requireCompiled();
    for file = {{'ur5.urdf', 'base_link', 'tool0'}, {'panda.urdf', 'panda_link0', 'panda_link8'}}
        robot = diffkin.Robot.load(testPath(['spec/vectors/urdf/', file{1}{1}]), file{1}{2}, file{1}{3});
        rng(3);
        Q = 2 * rand(2, robot.Dof) - 1;
        axes = zeros(3, robot.Dof, 2);
        for k = 1:2
            poses = robot.frames(Q(k, :));
            J = robot.jacobian(Q(k, :), 'space');
            for i = 1:robot.Dof
                w = J(1:3, i);
                o = poses(1:3, 4, i + 1);
                expectClose(J(4:6, i), cross(o, w), 1e-12, sprintf('%s link %d origin on the axis', file{1}{1}, i));
                axes(:, i, k) = poses(1:3, 1:3, i + 1)' * w;
            end
        end
        expectClose(axes(:, :, 1), axes(:, :, 2), 1e-12, [file{1}{1}, ' axes fixed in the links']);
        expectTrue(size(poses, 3) == robot.ChainSize + 1, 'one pose per chain joint and the base');
    end
end

function poeFramesAreJointFrames()
    robot = randomRobot('space', 6, 8);
    q = rand(1, 6);
    poses = robot.frames(q);
    J = robot.jacobian(q, 'space');
    for i = 1:6
        z = poses(1:3, 3, i + 1);
        o = poses(1:3, 4, i + 1);
        h = robot.Pitches(i);
        if strcmp(robot.JointTypes{i}, 'prismatic')
            expectClose(J(:, i), [0; 0; 0; z], 1e-12, sprintf('prismatic joint %d', i));
        else
            expectClose(J(:, i), [z; cross(o, z) + h * z], 1e-12, sprintf('joint %d', i));
        end
    end
end

function mimicInAModel()
    % Joint 3 follows joint 2: value 0.5 q2 + 0.2 (rad, the file in degrees); it leaves q and its
    % column, times 0.5, adds to joint 2's.
    text = ['{"angle_unit": "deg", "dh": {"convention": "modified", "joints": [', ...
            '{"type": "revolute", "a": 0, "alpha": 0, "d": 0.3, "theta": 0, "name": "a"}, ', ...
            '{"type": "revolute", "a": 0.4, "alpha": 90, "d": 0, "theta": 0, "name": "b"}, ', ...
            '{"type": "revolute", "a": 0.3, "alpha": 0, "d": 0.1, "theta": 0, "name": "c", ', ...
            '"mimic": {"joint": "b", "multiplier": 0.5, "offset": ', sprintf('%.17g', 0.2 * 180 / pi), '}}]}}'];
    robot = diffkin.Robot.fromJson(text);
    plain = diffkin.Robot.fromDh([0, 0, 0.3, 0; 0.4, pi / 2, 0, 0; 0.3, 0, 0.1, 0], 'Convention', 'modified');
    expectTrue(robot.Dof == 2 && robot.ChainSize == 3, 'dof counts the independent joints');
    expectTrue(isequal(robot.JointNames, {'a', 'b'}), 'names of q');
    info = robot.jointInfo();
    expectTrue(strcmp(info(3).leader, 'b') && info(3).multiplier == 0.5, 'jointInfo shows the follower');
    q = [0.3, -0.7];
    full = [q, 0.5 * q(2) + 0.2];
    for backend = testBackends()
        r = robot.withBackend(backend{1});
        expectClose(r.fk(q), plain.fk(full), 1e-12, [backend{1}, ' fk']);
        for frame = {'space', 'body', 'hybrid'}
            J = plain.jacobian(full, frame{1});
            expected = [J(:, 1), J(:, 2) + 0.5 * J(:, 3)];
            expectClose(r.jacobian(q, frame{1}), expected, 1e-12, [backend{1}, ' ', frame{1}]);
        end
        expectClose(r.jacobian([q; q], 'hybrid'), repmat(r.jacobian(q, 'hybrid'), [1, 1, 2]), 1e-12, 'batch');
    end
    expectClose(robot.frames(q), plain.frames(full), 1e-12, 'frames list the follower');
    report = diffkin.analysis.check(robot, q);
    expectTrue(report.passed, report.text);
end

function mimicInUrdf()
    % j2 follows j1 (value 2 q1 + 0.1); along the chain the follower's column, times 2, adds to
    % its leader's, which the finite-difference check confirms on both paths.
    requireCompiled();
    urdf = ['<robot name="pair"><link name="base"/><link name="l1"/><link name="l2"/><link name="tip"/>', ...
            '<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>', ...
            '<origin xyz="0 0 0.1" rpy="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1"/></joint>', ...
            '<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.4 0 0"/>', ...
            '<axis xyz="1 0 1"/><mimic joint="j1" multiplier="2" offset="0.1"/></joint>', ...
            '<joint name="j3" type="prismatic"><parent link="l2"/><child link="tip"/><origin xyz="0 0.2 0"/>', ...
            '<axis xyz="0 0 1"/><limit lower="0" upper="0.5"/></joint></robot>'];
    robot = diffkin.Robot.fromUrdf(urdf, 'base', 'tip', 'pair.urdf');
    expectTrue(robot.Dof == 2 && robot.ChainSize == 3, 'j2 leaves q');
    expectTrue(isequal(robot.JointNames, {'j1', 'j3'}), 'the names of q');
    expectClose(robot.Limits, [-1, 1; 0, 0.5], 0, 'limits');
    info = robot.jointInfo();
    expectTrue(strcmp(info(2).leader, 'j1') && info(2).multiplier == 2 && info(2).offset == 0.1, 'the mimic');
    for backend = {'m', 'compiled'}
        r = robot.withBackend(backend{1});
        report = diffkin.analysis.check(r, [0.4, 0.2]);
        expectTrue(report.passed, report.text);
    end
    Q = [0.4, 0.2; 0.1, 0];
    expectClose(robot.withBackend('m').jacobian(Q), robot.withBackend('compiled').jacobian(Q), 1e-12, 'both paths');
end

function jointInfoApi()
    robot = diffkin.Robot.fromDh([0.5 0 0 0; 0.5 0 0 0], 'Backend', 'm');
    named = robot.withJointInfo(struct('name', {'hip', 'knee'}, 'limits', {[-1, 1], []}));
    expectTrue(isequal(named.JointNames, {'hip', 'knee'}), 'names');
    expectClose(named.Limits, [-1, 1; -Inf, Inf], 0, 'limits');
    follower = robot.withJointInfo(struct('mimic', {[], struct('joint', 1, 'multiplier', -1)}));
    expectTrue(follower.Dof == 1, 'a follower by index');
    expectClose(follower.fk(0.4), robot.fk([0.4, -0.4]), 1e-15, 'its value');
    expectError(@() follower.fk([0.4, 0.1]), 'diffkin:q_shape');
end

function dhStructRows()
    % DH rows as structs with the fields of a model file's joints.
    rows = struct('type', {'revolute', 'prismatic'}, 'a', {0.2, 0}, 'alpha', {pi / 2, 0}, ...
                  'd', {0.1, 0.2}, 'theta', {0, 0}, 'name', {'turn', 'slide'}, 'limits', {[], [0, 1]});
    robot = diffkin.Robot.fromDh(rows);
    same = diffkin.Robot.fromDh([0.2, pi / 2, 0.1, 0; 0, 0, 0.2, 0], 'Types', {'revolute', 'prismatic'});
    expectClose(robot.fk([0.3, 0.4]), same.fk([0.3, 0.4]), 0, 'struct rows');
    expectTrue(isequal(robot.JointNames, {'turn', 'slide'}), 'their names');
    expectClose(robot.Limits(2, :), [0, 1], 0, 'their limits');
end

function names()
    robot = diffkin.Robot.load('ur5').withName('my arm');
    expectTrue(strcmp(robot.Name, 'my arm'), 'withName');
    requireCompiled();
    urdf = diffkin.Robot.load(testPath('spec/vectors/urdf/ur5.urdf'), 'base_link', 'tool0');
    expectTrue(strcmp(urdf.Name, 'ur5'), 'a URDF keeps its robot name');
    expectTrue(strcmp(urdf.JointNames{3}, 'elbow_joint'), 'and its joint names');
end
