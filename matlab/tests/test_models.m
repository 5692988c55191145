function tests = test_models
    % TEST_MODELS  Built-in models by name, model files in degrees, URDF chains and their link
    %   frames, mimic joints in model files and URDF, and off-chain leaders with the two index
    %   spaces (chain joints and joint variables, spec/CONVENTIONS.md section 6.5).
    tests = {@builtInModels, @degrees, @urdfFrames, @poeFramesAreJointFrames, @mimicInAModel, ...
             @mimicInUrdf, @jointInfoApi, @dhStructRows, @names, @followerBeforePrismatic, ...
             @offChainInAModel, @offChainApi, @pandaRightFinger};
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
        h = robot.ChainJointPitches(i);
        if strcmp(robot.ChainJointTypes{i}, 'prismatic')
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

function followerBeforePrismatic()
    % The group of spec/vectors/joints.json whose chain joint 2 follows joint 1: the chain's
    % types are R, R, P, R and those of q R, P, R, so that per-variable data never comes from
    % the chain joint of the same index.
    groups = jsonGet(testData('spec/vectors/joints.json'), 'groups');
    names = cellfun(@(g) jsonGet(g, 'model', 'name'), groups, 'UniformOutput', false);
    at = find(strcmp(names, 'DH modified with a follower before a prismatic joint'), 1);
    expectTrue(~isempty(at), 'joints.json has the group of a follower before a prismatic joint');
    robot = diffkin.Robot.fromModel(jsonGet(groups{at}, 'model'), 'joints.json');
    expectTrue(robot.Dof == 3 && robot.ChainSize == 4 && robot.HasFollowers, 'three variables, four chain joints');
    expectTrue(isequal(robot.VariableNames, {'turn', 'slide', 'wrist'}), 'the names of q');
    expectTrue(isequal(robot.VariableTypes, {'revolute', 'prismatic', 'revolute'}), 'the types of q');
    expectTrue(isequal(robot.JointTypes, robot.VariableTypes), 'JointTypes are the types of q');
    expectTrue(isequal(robot.ChainJointTypes, {'revolute', 'revolute', 'prismatic', 'revolute'}), ...
               'the types of the chain joints');
    expectTrue(isequal(robot.ChainJointNames, {'turn', 'coupled', 'slide', 'wrist'}), 'the chain joints');
    expectTrue(isequal(robot.VariableChainIndex, [1, 3, 4]), 'where each variable sits in the chain');
    expectClose(robot.Limits, [-170 * pi / 180, 170 * pi / 180; 0, 0.8; -Inf, Inf], 1e-15, ...
                'the limits of q: degrees converted for the turn, metres kept for the slide');
    expectTrue(isempty(robot.OffChain), 'no off-chain leaders');
    steps = diffkin.analysis.defaultSteps(robot);
    expectTrue(isequal(steps == diffkin.analysis.PRISMATIC_STEP, [false, true, false]), ...
               'the finite-difference steps of q: the slide, q(2), takes the prismatic one');
    % The screws are indexed by chain joint: the same robot in PoE form has the same motion.
    q = [0.4, 0.3, -0.7];
    for form = {'space', 'body'}
        poe = robot.toPoe(form{1});
        expectClose(poe.fk(q), robot.fk(q), 1e-12, ['toPoe ', form{1}, ' fk']);
        expectClose(poe.jacobian(q, 'body'), robot.jacobian(q, 'body'), 1e-12, ['toPoe ', form{1}, ' jacobian']);
    end
    S = robot.screws('space');
    expectClose(norm(S(3, 1:3)), 0, 0, 'chain joint 3, the slide, has a prismatic screw');
    expectClose(norm(S(2, 1:3)), 1, 1e-15, 'chain joint 2, the follower, a revolute one');
end

function [robot, plain, E, c] = offChainRobot()
    % A modified-DH arm whose off-chain leaders grip (prismatic) and tilt (revolute, in
    % degrees) lead chain joints: left and right follow grip, elbow follows tilt; off_chain
    % lists tilt first, yet grip's variable comes first, at its first follower's place. plain
    % is the same chain with every joint independent, E and c the map q_chain = E q + c of
    % spec/CONVENTIONS.md section 6.5, written out from the model.
    text = ['{"angle_unit": "deg", "dh": {"convention": "modified", "joints": [', ...
            '{"type": "revolute", "a": 0, "alpha": 0, "d": 0.3, "theta": 0, "name": "turn"}, ', ...
            '{"type": "prismatic", "a": 0.1, "alpha": 90, "d": 0.2, "theta": 0, "name": "left", ', ...
            '"mimic": {"joint": "grip", "multiplier": 1, "offset": 0.01}}, ', ...
            '{"type": "revolute", "a": 0.3, "alpha": -90, "d": 0, "theta": 20, "name": "elbow", ', ...
            '"mimic": {"joint": "tilt", "multiplier": 2, "offset": 5}}, ', ...
            '{"type": "prismatic", "a": 0.2, "alpha": 90, "d": 0.1, "theta": 30, "name": "right", ', ...
            '"mimic": {"joint": "grip", "multiplier": -0.5}}, ', ...
            '{"type": "revolute", "a": 0.1, "alpha": -90, "d": 0.05, "theta": 0, "name": "wrist"}], ', ...
            '"off_chain": [{"name": "tilt", "type": "revolute", "limits": [-90, 45]}, ', ...
            '{"name": "grip", "type": "prismatic", "limits": [0, 0.04]}]}}'];
    robot = diffkin.Robot.fromJson(text, 'arm.json');
    d = pi / 180;
    plain = diffkin.Robot.fromDh([0, 0, 0.3, 0; 0.1, 90 * d, 0.2, 0; 0.3, -90 * d, 0, 20 * d; ...
                                  0.2, 90 * d, 0.1, 30 * d; 0.1, -90 * d, 0.05, 0], 'Convention', 'modified', ...
                                 'Types', {'revolute', 'prismatic', 'revolute', 'prismatic', 'revolute'});
    E = [1, 0, 0, 0; 0, 1, 0, 0; 0, 0, 2, 0; 0, -0.5, 0, 0; 0, 0, 0, 1];  % q = (turn, grip, tilt, wrist)
    c = [0; 0.01; 5 * d; 0; 0];
end

function offChainInAModel()
    [robot, plain, E, c] = offChainRobot();
    expectTrue(robot.Dof == 4 && robot.ChainSize == 5 && robot.HasFollowers, 'four variables, five chain joints');
    expectTrue(isequal(robot.VariableNames, {'turn', 'grip', 'tilt', 'wrist'}), ...
               'each off-chain leader at its first follower''s place');
    expectTrue(isequal(robot.VariableTypes, {'revolute', 'prismatic', 'revolute', 'revolute'}), 'the types of q');
    expectTrue(isequal(robot.VariableChainIndex, [1, 0, 0, 5]), 'off-chain leaders have no chain index');
    expectTrue(isequal({robot.OffChain.name}, {'grip', 'tilt'}) && ...
               isequal({robot.OffChain.type}, {'prismatic', 'revolute'}), 'OffChain in the order of q');
    expectClose(robot.OffChain(2).limits, [-90, 45] * pi / 180, 1e-15, 'a revolute leader''s limits in rad');
    expectClose(robot.Limits, [-Inf, Inf; 0, 0.04; [-90, 45] * pi / 180; -Inf, Inf], 1e-15, 'the limits of q');
    info = robot.jointInfo();
    expectTrue(isequal({info.leader}, {'', 'grip', 'tilt', 'grip', ''}), 'jointInfo names the leaders');
    q = [0.3, 0.02, -0.4, 0.8];
    full = (E * q' + c)';
    for backend = testBackends()
        r = robot.withBackend(backend{1});
        expectClose(r.fk(q), plain.fk(full), 1e-12, [backend{1}, ' fk']);
        for frame = {'space', 'body', 'hybrid'}
            expectClose(r.jacobian(q, frame{1}), plain.jacobian(full, frame{1}) * E, 1e-12, ...
                        [backend{1}, ' ', frame{1}, ': J = J_chain E']);
        end
        Q = [q; 0.5 * q; -q];
        expected = zeros(6, 4, 3);
        for k = 1:3
            expected(:, :, k) = plain.jacobian((E * Q(k, :)' + c)', 'hybrid') * E;
        end
        expectClose(r.jacobian(Q, 'hybrid'), expected, 1e-12, [backend{1}, ' batch']);
    end
    expectClose(robot.frames(q), plain.frames(full), 1e-12, 'frames of the chain joints');
    J = robot.jacobians(q, 'body');
    J_plain = plain.jacobians(full, 'body');
    for f = 1:5
        expectClose(J(:, :, f), J_plain(:, :, f) * E, 1e-12, sprintf('jacobians: link %d', f));
    end
    expectClose(J(:, 2, 1), zeros(6, 1), 0, 'grip''s column is zero before its first follower');
    report = diffkin.analysis.check(robot, q);
    expectTrue(report.passed, report.text);
    for form = {'space', 'body'}
        poe = robot.toPoe(form{1});
        expectTrue(isequal(poe.OffChain, robot.OffChain), ['toPoe ', form{1}, ' keeps the off-chain leaders']);
        expectClose(poe.jacobian(q, 'space'), robot.jacobian(q, 'space'), 1e-12, ['toPoe ', form{1}]);
    end
    moved = robot.withBaseTool(eye(4), eye(4));
    expectTrue(isequal(moved.VariableNames, robot.VariableNames), 'withBaseTool keeps them');
end

function offChainApi()
    % withJointInfo(info, offChain) gives the robot that the model file gives.
    [robot, plain] = offChainRobot();
    info = struct('name', {'turn', 'left', 'elbow', 'right', 'wrist'}, 'limits', [], ...
                  'mimic', {[], struct('joint', 'grip', 'offset', 0.01), ...
                            struct('joint', 'tilt', 'multiplier', 2, 'offset', 5 * pi / 180), ...
                            struct('joint', 6, 'multiplier', -0.5), []});
    leaders = struct('name', {'grip', 'tilt'}, 'type', {'prismatic', 'revolute'}, ...
                     'limits', {[0, 0.04], [-pi / 2, pi / 4]});
    same = plain.withJointInfo(info, leaders);
    expectTrue(isequal(same.VariableNames, robot.VariableNames), 'the same variables');
    q = [0.3, 0.02, -0.4, 0.8];
    expectClose(same.jacobian(q, 'hybrid'), robot.jacobian(q, 'hybrid'), 1e-12, 'the same Jacobian');
    expectClose(same.Limits, robot.Limits, 1e-15, 'the same limits');
    idle = leaders;
    idle(3) = struct('name', 'spare', 'type', 'revolute', 'limits', []);
    expectError(@() plain.withJointInfo(info, idle), 'diffkin:bad_mimic', ...
                '^withJointInfo: off-chain leader 3 \("spare"\): no chain joint follows it');
    twice = leaders;
    twice(2).name = 'elbow';
    expectError(@() plain.withJointInfo(info, twice), 'diffkin:duplicate_name', ...
                'off-chain leader 2 \("elbow"\): the name is already used by joint 3');
    screw = leaders;
    screw(1).type = 'screw';
    expectError(@() plain.withJointInfo(info, screw), 'diffkin:unknown_joint_type', 'off-chain leader 1');
    expectError(@() plain.withJointInfo(info), 'diffkin:bad_mimic', 'no joint is named "grip"');
    info(2).mimic.joint = 8;
    expectError(@() plain.withJointInfo(info, leaders), 'diffkin:bad_mimic', 'nor an off-chain leader \(6 .. 7\)');
    expectTrue(isempty(plain.withJointInfo(struct('name', plain.ChainJointNames)).OffChain), 'none by default');
end

function pandaRightFinger()
    % The Panda from panda_link0 to panda_rightfinger: panda_finger_joint2 follows
    % panda_finger_joint1, on the other finger, which becomes the last entry of q, prismatic,
    % with the URDF's limits; its column is the follower's chain column (multiplier 1).
    requireCompiled();
    robot = diffkin.Robot.load(testPath('spec/vectors/urdf/panda.urdf'), 'panda_link0', 'panda_rightfinger');
    expectTrue(robot.Dof == 8 && robot.ChainSize == 8 && robot.HasFollowers, 'eight variables and chain joints');
    expectTrue(strcmp(robot.VariableNames{8}, 'panda_finger_joint1'), 'the last variable is the left finger''s');
    expectTrue(strcmp(robot.VariableTypes{8}, 'prismatic'), 'prismatic');
    expectTrue(robot.VariableChainIndex(8) == 0 && isequal(robot.VariableChainIndex(1:7), 1:7), 'off the chain');
    expectClose(robot.Limits(8, :), [0, 0.04], 0, 'the limits of panda_finger_joint1 in the URDF');
    expectTrue(isequal(robot.OffChain, struct('name', 'panda_finger_joint1', 'type', 'prismatic', ...
                                              'limits', [0, 0.04])), 'OffChain');
    expectTrue(strcmp(robot.ChainJointNames{8}, 'panda_finger_joint2'), 'the chain ends at the follower');
    info = robot.jointInfo();
    expectTrue(strcmp(info(8).leader, 'panda_finger_joint1') && info(8).multiplier == 1, 'its mimic');
    chain = robot.withJointInfo(struct('name', robot.ChainJointNames));  % every chain joint independent
    q = [0.1, -0.4, 0.3, -1.8, 0.2, 1.5, 0.7, 0.03];
    for backend = testBackends()
        r = robot.withBackend(backend{1});
        for frame = {'space', 'body', 'hybrid'}
            expectClose(r.jacobian(q, frame{1}), chain.jacobian(q, frame{1}), 1e-12, ...
                        [backend{1}, ' ', frame{1}, ': the finger''s column is the follower''s']);
        end
        report = diffkin.analysis.check(r, q);
        expectTrue(report.passed, report.text);
    end
end
