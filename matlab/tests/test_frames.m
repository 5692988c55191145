function tests = test_frames
    % TEST_FRAMES  Link names, frames on links and their Jacobians from one walk
    %   (spec/CONVENTIONS.md section 6.7): the planar 2R in closed form, finite differences on
    %   SE(3) for every link of the Panda (DH products written out here), the relations of
    %   section 4 for every frame of random robots, batches, orders and the chain function, a
    %   mimic URDF with frames before and after the follower, the URDF link names and named
    %   frames against the files, the error codes, and every case of spec/vectors/frames/*.json
    %   (Pinocchio and roboticstoolbox; spec/generate_frame_vectors.py).
    tests = {@defaultLinkNames, @planarPointsInClosedForm, @pandaFiniteDifferences, @relationsForEveryFrame, ...
             @batchesOrdersAndDefaults, @chainFunction, @urdfLinkNamesAndNamedFrames, @mimicUrdf, ...
             @frameErrors, @frameVectors};
end

function defaultLinkNames()
    for kind = {'standard', 'modified', 'space', 'body'}
        robot = randomRobot(kind{1}, 3, 1);
        expectTrue(isequal(robot.LinkNames, {'base', 'link1', 'link2', 'link3'}), [kind{1}, ' link names']);
        expectTrue(isempty(robot.NamedFrames) && isstruct(robot.NamedFrames), [kind{1}, ' has no named frames']);
        expectTrue(isequal(robot.toPoe().LinkNames, robot.LinkNames), [kind{1}, ' toPoe keeps the default names']);
    end
    long = diffkin.Robot.fromDh(repmat([1, 0, 0, 0], 12, 1), 'Backend', 'm');
    expectTrue(strcmp(long.LinkNames{11}, 'link10') && strcmp(long.LinkNames{13}, 'link12'), 'two-digit names');
    f = long.frameOnLink('link10', 'Point', [0.1, 0.2, 0.3]);
    expectTrue(f.link == 10 && strcmp(f.name, 'link10'), 'a name gives its link index');
    expectClose(f.T_link_frame, [eye(3), [0.1; 0.2; 0.3]; 0, 0, 0, 1], 0, 'a point is [I p; 0 1]');
    g = long.frameOnLink(0);
    expectTrue(g.link == 0 && strcmp(g.name, 'base'), 'index 0 is the base');
end

function planarPointsInClosedForm()
    % The lesson's planar 2R (a1 = 1, a2 = 0.8): points on link 1 and link 2 and the base,
    % their poses and Jacobians written out.
    a1 = 1;
    a2 = 0.8;
    robot = diffkin.Robot.load('planar2r');
    p1 = [0.3; -0.2; 0.1];
    p2 = [-0.1; 0.25; 0];
    for q = {[0.3, -0.5], [2.1, 1.2], [0, 0]}
        t1 = q{1}(1);
        t12 = t1 + q{1}(2);
        R1 = rotz(t1);
        R2 = rotz(t12);
        o1 = [a1 * cos(t1); a1 * sin(t1); 0];
        o2 = o1 + [a2 * cos(t12); a2 * sin(t12); 0];
        x1 = o1 + R1 * p1;  % the points in the world
        x2 = o2 + R2 * p2;
        z = [0; 0; 1];
        expected = struct('T', {[R1, x1; 0, 0, 0, 1], [R2, x2; 0, 0, 0, 1], eye(4)});
        expected(1).J_hybrid = [z, zeros(3, 1); cross(z, x1), zeros(3, 1)];
        expected(2).J_hybrid = [z, z; cross(z, x2), cross(z, x2 - o1)];
        expected(3).J_hybrid = zeros(6, 2);
        expected(1).J_space = [z, zeros(3, 1); zeros(3, 2)];  % joint 1 through the origin
        expected(2).J_space = [z, z; zeros(3, 1), cross(o1, z)];
        expected(3).J_space = zeros(6, 2);
        expected(1).J_body = blkdiag(R1', R1') * expected(1).J_hybrid;
        expected(2).J_body = blkdiag(R2', R2') * expected(2).J_hybrid;
        expected(3).J_body = zeros(6, 2);
        frames = {robot.frameOnLink('link1', 'Point', p1), robot.frameOnLink(2, 'Point', p2'), 0};
        for backend = testBackends()
            r = robot.withBackend(backend{1});
            for frame = {'space', 'body', 'hybrid'}
                [J, T] = r.jacobians(q{1}, frame{1}, 'wv', frames);
                for f = 1:3
                    what = sprintf('%s %s frame %d at q = %s', backend{1}, frame{1}, f, mat2str(q{1}));
                    expectClose(J(:, :, f), expected(f).(['J_', frame{1}]), 1e-14, what);
                    expectClose(T(:, :, f), expected(f).T, 1e-14, [what, ' pose']);
                end
            end
        end
    end
end

function pandaFiniteDifferences()
    % Every link frame of the Panda's modified DH model, and a transform on each, against
    % central differences of the DH products written out here: [V_s] = Tdot T^-1,
    % [V_b] = T^-1 Tdot, hybrid (omega_s, pdot).
    model = testData('models/panda.json');
    rows = cellfun(@(j) [jsonGet(j, 'a'), jsonGet(j, 'alpha'), jsonGet(j, 'd'), jsonGet(j, 'theta')], ...
                   jsonGet(model, 'dh', 'joints'), 'UniformOutput', false);
    rows = cat(1, rows{:});
    robot = diffkin.Robot.load('panda');
    rng(21);
    X = randomPose();
    n = robot.ChainSize;
    frames = [num2cell(1:n), arrayfun(@(k) robot.frameOnLink(k, 'X', X), 1:n, 'UniformOutput', false)];
    q = 2 * rand(1, 7) - 1;
    h = 1e-6;
    J = struct();
    for frame = {'space', 'body', 'hybrid'}
        [J.(frame{1}), T] = robot.jacobians(q, frame{1}, 'wv', frames);
    end
    for f = 1:2 * n
        k = mod(f - 1, n) + 1;
        offset = eye(4);
        if f > n
            offset = X;
        end
        pose = @(q) modifiedDh(rows, q, k) * offset;
        T_f = pose(q);
        expectClose(T(:, :, f), T_f, 1e-12, sprintf('pose of frame %d', f));
        for i = 1:7
            e = zeros(1, 7);
            e(i) = h;
            Tdot = (pose(q + e) - pose(q - e)) / (2 * h);
            V_s = vee(Tdot / T_f);
            V_b = vee(T_f \ Tdot);
            what = sprintf('frame %d (link %d) column %d', f, k, i);
            expectClose(J.space(:, i, f), V_s, 1e-8, [what, ' space']);
            expectClose(J.body(:, i, f), V_b, 1e-8, [what, ' body']);
            expectClose(J.hybrid(:, i, f), [V_s(1:3); Tdot(1:3, 4)], 1e-8, [what, ' hybrid']);
        end
        expectClose(J.space(:, k + 1:end, f), zeros(6, 7 - k), 0, sprintf('frame %d: no joint after link %d', f, k));
    end
    [J_e, T_e] = robot.jacobian(q, 'body');
    [J_tool, T_tool] = robot.jacobians(q, 'body', 'wv', robot.frameOnLink(7, 'X', robot.Tool));
    expectClose(J_tool, J_e, 1e-12, 'the tool on the last link is the end effector');
    expectClose(T_tool, T_e, 1e-12, 'and its pose');
end

function relationsForEveryFrame()
    % Jb = Ad(T^-1) Js, Jh = [I 0; -[p] I] Js, Jh = [R 0; 0 R] Jb with T = T_w_f, and
    % T_w_f = frames(q)(:, :, k + 1) T_link_frame, for frames on every link of random robots.
    for kind = {'standard', 'modified', 'space', 'body'}
        robot = randomRobot(kind{1}, 6, 31);
        rng(32);
        frames = arrayfun(@(k) robot.frameOnLink(k, 'X', randomPose()), 0:6, 'UniformOutput', false);
        q = 2 * rand(1, 6) - 1;
        J_s = robot.jacobians(q, 'space', 'wv', frames);
        J_b = robot.jacobians(q, 'body', 'wv', frames);
        [J_h, T] = robot.jacobians(q, 'hybrid', 'wv', frames);
        poses = robot.frames(q);
        for f = 1:7
            what = sprintf('%s frame on link %d', kind{1}, f - 1);
            T_f = T(:, :, f);
            R = T_f(1:3, 1:3);
            p = T_f(1:3, 4);
            expectClose(T_f, poses(:, :, f) * frames{f}.T_link_frame, 1e-12, [what, ' pose']);
            expectClose(J_b(:, :, f), adjointOf([R', -R' * p; 0, 0, 0, 1]) * J_s(:, :, f), 1e-12, [what, ' Jb']);
            expectClose(J_h(:, :, f), [eye(3), zeros(3); -skew(p), eye(3)] * J_s(:, :, f), 1e-12, [what, ' Jh']);
            expectClose(J_h(:, :, f), blkdiag(R, R) * J_b(:, :, f), 1e-12, [what, ' Jh from Jb']);
        end
        expectClose(J_s(:, :, 1), zeros(6, 6), 0, [kind{1}, ' a frame on the base does not move']);
    end
end

function batchesOrdersAndDefaults()
    robot = randomRobot('body', 5, 41);
    rng(42);
    Q = 2 * rand(4, 5) - 1;
    frames = {2, robot.frameOnLink('link4', 'Point', [0.1, 0, -0.2]), 'link5'};
    for backend = testBackends()
        r = robot.withBackend(backend{1});
        [J, T] = r.jacobians(Q, 'hybrid', 'vw', frames);
        expectTrue(isequal(size(J), [6, 5, 3, 4]) && isequal(size(T), [4, 4, 3, 4]), 'batch shapes');
        for k = 1:4
            [J_k, T_k] = r.jacobians(Q(k, :)', 'hybrid', 'wv', frames);
            expectClose(J(:, :, :, k), J_k([4:6, 1:3], :, :), 1e-12, sprintf('%s configuration %d', backend{1}, k));
            expectClose(T(:, :, :, k), T_k, 1e-12, sprintf('%s pose %d', backend{1}, k));
        end
        [J_all, T_all] = r.jacobians(Q(1, :));
        expectTrue(isequal(size(J_all), [6, 5, 5]), 'by default the link frames 1 .. ChainSize');
        expectClose(J_all, r.jacobians(Q(1, :), 'space', 'wv', 1:5), 0, 'the default is 1:ChainSize');
        poses = r.frames(Q(1, :));
        expectClose(T_all, poses(:, :, 2:end), 1e-12, 'their poses are frames(q)');
        one = r.jacobians(Q, 'space', 'wv', 3);
        expectTrue(isequal(size(one), [6, 5, 1, 4]), 'one frame keeps the dimension of frames');
        none = r.jacobians(Q(1, :), 'space', 'wv', {});
        expectTrue(isequal(size(none), [6, 5, 0]), 'no frames');
    end
end

function chainFunction()
    % diffkin.chain.jacobians on robot.chain() (MATLAB Function blocks) is what jacobians gives.
    robot = randomRobot('standard', 6, 51);
    c = robot.chain();
    q = rand(1, 6);
    X = cat(3, eye(4), [eye(3), [0.1; 0.2; 0.3]; 0, 0, 0, 1]);
    [J, T] = diffkin.chain.jacobians(c, q, 'body', 'wv', [6, 2], X);
    [J_r, T_r] = robot.jacobians(q, 'body', 'wv', {6, robot.frameOnLink(2, 'Point', [0.1, 0.2, 0.3])});
    expectClose(J, J_r, 0, 'chain jacobians');
    expectClose(T, T_r, 0, 'chain poses');
    expectError(@() diffkin.chain.jacobians(c, q, 'world', 'wv', 1, eye(4)), 'diffkin:unknown_frame');
    expectError(@() diffkin.chain.jacobians(c, q, 'body', 'xy', 1, eye(4)), 'diffkin:unknown_order');
end

function urdfLinkNamesAndNamedFrames()
    % The link names and named frames that the compiled reader gives, against the files:
    % panda_joint8 (Tz 0.107), panda_hand_joint (Rz -pi/4), panda_hand_tcp_joint (Tz 0.1034).
    requireCompiled();
    robot = diffkin.Robot.load(testPath('spec/vectors/urdf/panda.urdf'), 'panda_link0', 'panda_link8');
    expected = [{'panda_link0'}, arrayfun(@(k) sprintf('panda_link%d', k), 1:7, 'UniformOutput', false)];
    expectTrue(isequal(robot.LinkNames, expected), ['Panda link names: ', strjoin(robot.LinkNames, ', ')]);
    named = robot.NamedFrames;
    expectTrue(isequal(sort({named.name}), {'panda_hand', 'panda_hand_tcp', 'panda_link8'}), ...
               ['Panda named frames: ', strjoin({named.name}, ', ')]);
    expectTrue(all([named.link] == 7), 'all on link 7');
    flange = transz(0.107);
    hand = flange * rotz4(-pi / 4);
    offsets = struct('panda_link8', flange, 'panda_hand', hand, 'panda_hand_tcp', hand * transz(0.1034));
    for f = 1:numel(named)
        expectClose(named(f).T_link_frame, offsets.(named(f).name), 1e-15, named(f).name);
        on = robot.frameOnLink(named(f).name);
        expectTrue(on.link == 7, [named(f).name, ' is on link 7']);
        expectClose(on.T_link_frame, offsets.(named(f).name), 1e-15, [named(f).name, ' by name']);
    end
    q = [0.1, -0.4, 0.3, -1.2, 0.2, 1.1, -0.5];
    [~, T] = robot.jacobians(q, 'space', 'wv', 'panda_link8');
    expectClose(T, robot.fk(q), 1e-12, 'panda_link8, the tip, is the end effector');
    point = robot.frameOnLink('panda_hand', 'Point', [0, 0, 0.1034]);
    [J_p, T_p] = robot.jacobians(q, 'hybrid', 'wv', {point, 'panda_hand_tcp'});
    expectClose(J_p(:, :, 1), J_p(:, :, 2), 1e-12, 'a point on a named frame');
    expectClose(T_p(:, :, 1), T_p(:, :, 2), 1e-12, 'and its pose');
    ur5 = diffkin.Robot.load(testPath('spec/vectors/urdf/ur5.urdf'), 'base_link', 'tool0');
    expectTrue(isequal(ur5.LinkNames, {'base_link', 'shoulder_link', 'upper_arm_link', 'forearm_link', ...
                                       'wrist_1_link', 'wrist_2_link', 'wrist_3_link'}), 'UR5 link names');
    expectTrue(all(ismember({'ee_link', 'tool0', 'base'}, {ur5.NamedFrames.name})), 'UR5 named frames');
    moved = ur5.withBaseTool(transz(0.5)).withJointInfo(struct('name', ur5.JointNames));
    expectTrue(isequal(moved.LinkNames, ur5.LinkNames), 'withBaseTool and withJointInfo keep the link names');
    expectTrue(isequal(moved.NamedFrames, ur5.NamedFrames), 'and the named frames');
end

function mimicUrdf()
    % spec/vectors/urdf/mimic_arm.urdf: j3 (chain joint 3, moving link3) follows j2 with
    % multiplier -1.5 and offset 0.2; q = (j1, j2, j4). Frames on link1 and link2 are before
    % the follower, those on link3, link4 and tool0 after it. Against central differences of
    % the link frames, and against the same arm without the mimic, whose column of j3, times
    % -1.5, adds to that of j2 only after the follower.
    requireCompiled();
    path = testPath('spec/vectors/urdf/mimic_arm.urdf');
    text = diffkin.internal.readText(path, path);
    robot = diffkin.Robot.fromUrdf(text, 'base_link', 'tool0', 'mimic_arm.urdf');
    plain = diffkin.Robot.fromUrdf(regexprep(text, '<mimic[^>]*/>', ''), 'base_link', 'tool0', 'plain');
    expectTrue(robot.Dof == 3 && robot.ChainSize == 4 && plain.Dof == 4, 'j3 follows j2');
    expectTrue(isequal(robot.LinkNames, {'base_link', 'link1', 'link2', 'link3', 'link4'}), 'link names');
    expectTrue(numel(robot.NamedFrames) == 1 && strcmp(robot.NamedFrames.name, 'tool0') && ...
               robot.NamedFrames.link == 4, 'tool0 is a named frame on link4');
    expectClose(robot.NamedFrames.T_link_frame, transz(0.1) * roty4(pi / 2), 1e-15, 'tool0 offset from the file');
    X = [0, -0.6, 0.8, 0.05; 0.6, -0.64, -0.48, -0.04; 0.8, 0.48, 0.36, 0.09; 0, 0, 0, 1];
    specs = {{'link1'}, {'link2', 'Point', [0.05, -0.02, 0.1]}, {'link2'}, {'link3', 'Point', [-0.03, 0.04, 0.06]}, ...
             {'link4', 'X', X}, {'tool0'}};
    frames = cellfun(@(s) robot.frameOnLink(s{:}), specs, 'UniformOutput', false);
    q = [0.4, -0.7, 0.3];
    full = [q(1), q(2), -1.5 * q(2) + 0.2, q(3)];
    h = 1e-6;
    for frame = {'space', 'body', 'hybrid'}
        [J, T] = robot.jacobians(q, frame{1}, 'wv', frames);
        J_plain = plain.jacobians(full, frame{1}, 'wv', frames);
        for f = 1:numel(frames)
            k = frames{f}.link;
            what = sprintf('%s frame %d (on %s)', frame{1}, f, robot.LinkNames{k + 1});
            expected = J_plain(:, [1, 2, 4], f);
            if k >= 3  % after the follower
                expected(:, 2) = expected(:, 2) - 1.5 * J_plain(:, 3, f);
            else
                expectClose(J_plain(:, 3, f), zeros(6, 1), 0, [what, ': j3 does not move it']);
            end
            expectClose(J(:, :, f), expected, 1e-12, what);
            pose = @(q) linkPose(robot, q, k) * frames{f}.T_link_frame;
            expectClose(T(:, :, f), pose(q), 1e-12, [what, ' pose']);
            for i = 1:3
                e = zeros(1, 3);
                e(i) = h;
                Tdot = (pose(q + e) - pose(q - e)) / (2 * h);
                switch frame{1}
                    case 'space'
                        V = vee(Tdot / T(:, :, f));
                    case 'body'
                        V = vee(T(:, :, f) \ Tdot);
                    otherwise
                        V = vee(Tdot / T(:, :, f));
                        V = [V(1:3); Tdot(1:3, 4)];
                end
                expectClose(J(:, i, f), V, 1e-8, sprintf('%s column %d against differences', what, i));
            end
        end
    end
end

function frameErrors()
    robot = diffkin.Robot.load('puma560');
    expectError(@() robot.frameOnLink('link9'), 'diffkin:not_in_chain', ...
                '^frameOnLink: link: "link9" is not a link or named frame of this robot; it has base, link1, .*link6$');
    expectError(@() robot.frameOnLink(7), 'diffkin:out_of_range', 'expected a link index in 0 .. 6.*got 7');
    expectError(@() robot.frameOnLink(-1), 'diffkin:out_of_range', 'got -1');
    expectError(@() robot.frameOnLink(2.5), 'diffkin:out_of_range', 'got 2.5');
    expectError(@() robot.frameOnLink(NaN), 'diffkin:non_finite', 'link');
    expectError(@() robot.frameOnLink({1}), 'diffkin:wrong_type', 'expected a link name or a link index');
    expectError(@() robot.frameOnLink(true), 'diffkin:wrong_type');
    expectError(@() robot.frameOnLink(3, 'Point', [1, 2]), 'diffkin:wrong_shape', '^frameOnLink: Point: expected 3');
    expectError(@() robot.frameOnLink(3, 'Point', eye(3)), 'diffkin:wrong_shape', 'Point');
    expectError(@() robot.frameOnLink(3, 'Point', [1, NaN, 2]), 'diffkin:non_finite', 'Point');
    expectError(@() robot.frameOnLink(3, 'Point', 'abc'), 'diffkin:wrong_type', 'Point');
    expectError(@() robot.frameOnLink(3, 'X', eye(3)), 'diffkin:wrong_shape', '^frameOnLink: X');
    expectError(@() robot.frameOnLink(3, 'X', [eye(3), [Inf; 0; 0]; 0, 0, 0, 1]), 'diffkin:non_finite', 'X');
    expectError(@() robot.frameOnLink(3, 'X', diag([1, 1, -1, 1])), 'diffkin:not_rigid', '^frameOnLink: X.*det R = -1');
    expectError(@() robot.frameOnLink(3, 'X', 2 * eye(4)), 'diffkin:not_rigid');
    expectError(@() robot.frameOnLink(3, 'Point', [1, 2, 3], 'X', eye(4)), 'diffkin:wrong_type', 'at most one');
    expectError(@() robot.frameOnLink(3, 'Colour', 1), 'diffkin:unknown_field', 'Colour');
    q = zeros(1, 6);
    expectError(@() robot.jacobians(q, 'space', 'wv', {1, 'elbow'}), 'diffkin:not_in_chain', ...
                '^jacobians: frames\{2\}: "elbow"');
    expectError(@() robot.jacobians(q, 'space', 'wv', [1, 9]), 'diffkin:out_of_range', '^jacobians: frames\{2\}');
    expectError(@() robot.jacobians(q, 'space', 'wv', true), 'diffkin:wrong_type', '^jacobians: frames');
    bad = robot.frameOnLink(2);
    bad.T_link_frame = 3 * eye(4);
    expectError(@() robot.jacobians(q, 'space', 'wv', bad), 'diffkin:not_rigid', 'frames\{1\}.T_link_frame');
    bad.link = 8;
    expectError(@() robot.jacobians(q, 'space', 'wv', bad), 'diffkin:out_of_range', 'frames\{1\}.link');
    expectError(@() robot.jacobians(q, 'space', 'wv', struct('link', 1)), 'diffkin:missing_field', 'T_link_frame');
    expectError(@() robot.jacobians(q, 'world'), 'diffkin:unknown_frame', '^frame');
    expectError(@() robot.jacobians(q, 'space', 'xy'), 'diffkin:unknown_order', '^order');
    expectError(@() robot.jacobians(q, 3), 'diffkin:wrong_type', '^frame');
    expectError(@() robot.jacobians(zeros(1, 5)), 'diffkin:q_shape');
    expectError(@() robot.jacobians([0, 0, NaN, 0, 0, 0]), 'diffkin:non_finite', '^q\(3\)');
end

function frameVectors()
    % Every case of spec/vectors/frames/*.json: each group's frames (link by name or index,
    % with a point or a transform) at every configuration, one at a time and as a batch.
    folder = testPath('spec/vectors/frames');
    files = dir(fullfile(folder, '*.json'));
    expectTrue(~isempty(files), sprintf('no frame vectors in %s', folder));
    count = 0;
    expected = 0;
    for file = {files.name}
        runs = casesIn(fullfile(folder, file{1}), diffkin.internal.compiled());
        expected = expected + runs;
        if runs == 0
            continue  % URDF groups alone, without the compiled reader
        end
        data = testData(['spec/vectors/frames/', file{1}]);
        expectTrue(strcmp(jsonGet(data, 'schema'), 'diffkin-frame-vectors/1'), [file{1}, ' schema']);
        tol = jsonGet(data, 'tolerance', 'abs');
        groups = jsonGet(data, 'groups');
        for g = 1:numel(groups)
            model = jsonGet(groups{g}, 'model');
            if jsonHas(model, 'urdf') && ~diffkin.internal.compiled()
                continue  % URDF needs the compiled reader
            end
            robot = diffkin.Robot.fromModel(model, file{1}, folder);
            frames = cellfun(@(s) frameOf(robot, s), jsonGet(groups{g}, 'frames'), 'UniformOutput', false);
            cases = jsonGet(groups{g}, 'cases');
            Q = cell2mat(cellfun(@(c) jsonMatrix(jsonGet(c, 'q')), cases', 'UniformOutput', false));
            for frame = {'space', 'body', 'hybrid'}
                key = ['J_', frame{1}];
                [J_batch, T_batch] = robot.jacobians(Q, frame{1}, 'wv', frames);
                for k = 1:numel(cases)
                    id = jsonGet(cases{k}, 'id');
                    stored = jsonGet(cases{k}, 'frames');
                    expectTrue(numel(stored) == numel(frames), sprintf('%s: one result per frame', id));
                    [J, T] = robot.jacobians(Q(k, :), frame{1}, 'wv', frames);
                    for f = 1:numel(frames)
                        what = sprintf('%s frame %d', id, f - 1);
                        expectClose(J(:, :, f), jsonMatrix(jsonGet(stored{f}, key)), tol, [what, ' ', key]);
                        expectClose(T(:, :, f), jsonMatrix(jsonGet(stored{f}, 'T')), tol, [what, ' T']);
                    end
                    expectClose(J_batch(:, :, :, k), J, 1e-12, [id, ' batch ', key]);
                    expectClose(T_batch(:, :, :, k), T, 1e-12, [id, ' batch T']);
                end
            end
            count = count + numel(cases);
        end
    end
    expectTrue(count == expected && count > 0, sprintf('expected %d cases of spec/vectors/frames, got %d', ...
                                                       expected, count));
end

function f = frameOf(robot, spec)
    % A frame spec of a vector file ({"link", "point" or "X"}) as robot.frameOnLink's value.
    args = {};
    if jsonHas(spec, 'point')
        args = {'Point', jsonMatrix(jsonGet(spec, 'point'))};
    elseif jsonHas(spec, 'X')
        args = {'X', jsonMatrix(jsonGet(spec, 'X'))};
    end
    f = robot.frameOnLink(jsonGet(spec, 'link'), args{:});
end

function n = casesIn(path, withUrdf)
    % The cases of a frame vector file that the test runs, as jsondecode reads them, a reader
    % apart from the package's, so that a group left out shows as a difference.
    n = 0;
    data = jsondecode(fileread(path));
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

function T = linkPose(robot, q, k)
    poses = robot.frames(q);
    T = poses(:, :, k + 1);
end

function T = modifiedDh(rows, q, k)
    % Link k's frame of modified DH rows [a alpha d theta]: A_1 ... A_k, A_i = Rx Tx Rz Tz.
    T = eye(4);
    for i = 1:k
        T = T * rotx4(rows(i, 2)) * transx(rows(i, 1)) * rotz4(rows(i, 4) + q(i)) * transz(rows(i, 3));
    end
end

function R = rotz(t)
    R = [cos(t), -sin(t), 0; sin(t), cos(t), 0; 0, 0, 1];
end

function T = rotz4(t)
    T = blkdiag(rotz(t), 1);
end

function T = rotx4(t)
    T = [1, 0, 0, 0; 0, cos(t), -sin(t), 0; 0, sin(t), cos(t), 0; 0, 0, 0, 1];
end

function T = roty4(t)
    T = [cos(t), 0, sin(t), 0; 0, 1, 0, 0; -sin(t), 0, cos(t), 0; 0, 0, 0, 1];
end

function T = transx(a)
    T = eye(4);
    T(1, 4) = a;
end

function T = transz(d)
    T = eye(4);
    T(3, 4) = d;
end

function T = randomPose()
    T = [expm(skew(randn(3, 1))), randn(3, 1); 0, 0, 0, 1];
end

function V = vee(X)
    V = [X(3, 2); X(1, 3); X(2, 1); X(1:3, 4)];
end

function W = skew(w)
    W = [0, -w(3), w(2); w(3), 0, -w(1); -w(2), w(1), 0];
end

function Ad = adjointOf(T)
    R = T(1:3, 1:3);
    Ad = [R, zeros(3); skew(T(1:3, 4)) * R, R];
end
