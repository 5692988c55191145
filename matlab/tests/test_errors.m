function tests = test_errors
    % TEST_ERRORS  Bad input gets a diffkin:<code> error naming the field and joint: the
    %   invalid corpus of spec/vectors/invalid (every case of every file, URDF text included,
    %   and the odd inputs that must load as their "same_as" model), the generated 100 000-joint
    %   chain, and the public calls.
    tests = {@invalidModels, @oddModelsLoad, @invalidUrdf, @offChainMessages, @longChain, @jointValues, ...
             @frameAndOrder, @constructors, @jointInfo, @files, @helpers, @analysisInput};
end

function invalidModels()
    % Model text, model objects and joint values of every corpus file, through fromJson.
    count = 0;
    files = corpusFiles();
    for f = 1:numel(files)
        cases = jsonGet(testData(['spec/vectors/invalid/', files{f}]), 'cases');
        for k = 1:numel(cases)
            c = cases{k};
            if ~jsonHas(c, 'input') || isempty(jsonGet(c, 'expected_error'))
                continue
            end
            input = inputText(c);
            code = jsonGet(c, 'expected_error');
            id = jsonGet(c, 'id');
            if jsonHas(c, 'q') || jsonHas(c, 'q_text')
                robot = diffkin.Robot.fromJson(input, id);
                if jsonHas(c, 'q_text')
                    q = diffkin.internal.parseJson(jsonGet(c, 'q_text'), id);
                else
                    q = jsonGet(c, 'q');
                end
                q = jsonMatrix(q);
                for backend = testBackends()
                    r = robot.withBackend(backend{1});
                    expectError(@() r.jacobian(q, 'hybrid'), ['diffkin:', code], '^q');
                    expectError(@() r.fk(q), ['diffkin:', code], '^q');
                end
            else
                expectError(@() diffkin.Robot.fromJson(input, id), ['diffkin:', code], ['^', id, ': ']);
            end
            count = count + 1;
        end
    end
    expectTrue(count >= 55, sprintf('expected at least the 55 model cases of core, urdf and odd, got %d', count));
end

function oddModelsLoad()
    % A case with "expected_error": null and "same_as" loads, and its pose and its three
    % Jacobians equal those of the plain model same_as (to 1e-12) at q = 0 and at
    % q_i = 0.1 (i + 1), on both backends.
    count = 0;
    files = corpusFiles();
    for f = 1:numel(files)
        cases = jsonGet(testData(['spec/vectors/invalid/', files{f}]), 'cases');
        for k = 1:numel(cases)
            c = cases{k};
            if ~isempty(jsonGet(c, 'expected_error')) || ~jsonHas(c, 'same_as')
                continue
            end
            id = jsonGet(c, 'id');
            robot = diffkin.Robot.fromJson(inputText(c), id);
            plain = diffkin.Robot.fromJson(jsonText(jsonGet(c, 'same_as')), [id, ' same_as']);
            expectTrue(robot.Dof == plain.Dof, sprintf('%s: %d joints, same_as %d', id, robot.Dof, plain.Dof));
            for q = {zeros(1, plain.Dof), 0.1 * (1:plain.Dof)}
                for backend = testBackends()
                    r = robot.withBackend(backend{1});
                    p = plain.withBackend(backend{1});
                    where = sprintf('%s (%s) at q = %s', id, backend{1}, mat2str(q{1}));
                    expectClose(r.fk(q{1}), p.fk(q{1}), 1e-12, [where, ': fk']);
                    for frame = {'space', 'body', 'hybrid'}
                        expectClose(r.jacobian(q{1}, frame{1}), p.jacobian(q{1}, frame{1}), 1e-12, ...
                                    [where, ': J_', frame{1}]);
                    end
                end
            end
            count = count + 1;
        end
    end
    expectTrue(count == 4, sprintf('expected 4 odd models that load, got %d', count));
end

function files = corpusFiles()
    % The file names of spec/vectors/invalid, sorted; odd.json among them.
    listing = dir(testPath('spec/vectors/invalid/*.json'));
    files = sort({listing.name});
    expectTrue(all(ismember({'core.json', 'urdf.json', 'odd.json'}, files)), ...
               ['spec/vectors/invalid holds ', strjoin(files, ', ')]);
end

function text = inputText(c)
    % A case's model as JSON text: the text itself, or the model object written back.
    text = jsonGet(c, 'input');
    if ~ischar(text)
        text = jsonText(text);
    end
end

function invalidUrdf()
    % The URDF texts of every corpus file (urdf.json, off_chain.json, ...), read between their
    % base and tip links.
    requireCompiled();
    files = corpusFiles();
    count = struct();
    for f = 1:numel(files)
        cases = jsonGet(testData(['spec/vectors/invalid/', files{f}]), 'cases');
        key = strrep(files{f}(1:end - 5), '-', '_');
        count.(key) = 0;
        for k = 1:numel(cases)
            c = cases{k};
            if ~jsonHas(c, 'urdf')
                continue
            end
            links = {'', ''};
            keys = {'base', 'tip'};
            for j = 1:2
                if jsonHas(c, keys{j})
                    links{j} = jsonGet(c, keys{j});
                end
            end
            expectError(@() diffkin.Robot.fromUrdf(jsonGet(c, 'urdf'), links{1}, links{2}, jsonGet(c, 'id')), ...
                        ['diffkin:', jsonGet(c, 'expected_error')]);
            count.(key) = count.(key) + 1;
        end
    end
    expectTrue(count.urdf == 13, sprintf('expected 13 URDF cases in urdf.json, got %d', count.urdf));
    expectTrue(count.off_chain == 3, sprintf('expected 3 URDF cases in off_chain.json, got %d', count.off_chain));
end

function offChainMessages()
    % A URDF follower whose leader off the chain cannot lead: the message names both joints.
    requireCompiled();
    cases = jsonGet(testData('spec/vectors/invalid/off_chain.json'), 'cases');
    for k = 1:numel(cases)
        c = cases{k};
        if jsonHas(c, 'urdf')
            expectError(@() diffkin.Robot.fromUrdf(jsonGet(c, 'urdf'), jsonGet(c, 'base'), jsonGet(c, 'tip'), ...
                                                   jsonGet(c, 'id')), 'diffkin:bad_mimic', ...
                        '"right_finger".*"left_finger"');
        end
    end
    % A model's off-chain leader that leads nothing, and one named like a chain joint.
    idle = ['{"poe": {"form": "space", "screws": [[0, 0, 1, 0, 0, 0]], ', ...
            '"M": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]], ', ...
            '"off_chain": [{"name": "finger", "type": "prismatic"}]}}'];
    expectError(@() diffkin.Robot.fromJson(idle, 'arm.json'), 'diffkin:bad_mimic', ...
                '^arm.json: poe.off_chain\[0\] \("finger"\): no chain joint follows it');
    clash = ['{"dh": {"convention": "standard", "joints": [{"type": "revolute", "a": 1, "alpha": 0, ', ...
             '"d": 0, "theta": 0}], "off_chain": [{"name": "joint1", "type": "revolute"}]}}'];
    expectError(@() diffkin.Robot.fromJson(clash, 'arm.json'), 'diffkin:duplicate_name', ...
                'off_chain\[0\] \("joint1"\): the name is already used by dh.joints\[0\]');
end

function longChain()
    % core.json's generated case: a standard DH chain of 100 000 revolute joints loads and
    % evaluates at q = 0 with finite results, on both paths.
    cases = jsonGet(testData('spec/vectors/invalid/core.json'), 'cases');
    spec = jsonGet(cases{end}, 'generate');
    expectTrue(strcmp(jsonGet(spec, 'kind'), 'dh_chain'), 'the last core case is the generated chain');
    n = jsonGet(spec, 'joints');
    rows = repmat([jsonGet(spec, 'a'), jsonGet(spec, 'alpha'), 0, 0], n, 1);
    robot = diffkin.Robot.fromDh(rows, 'Backend', 'm');
    expectTrue(robot.Dof == n, 'all joints are variables');
    [J, T] = robot.jacobian(zeros(1, n), 'hybrid');
    expectTrue(all(isfinite(J(:))) && all(isfinite(T(:))), 'finite M results');
    if ~diffkin.internal.compiled()
        return
    end
    compiled = robot.withBackend('compiled');
    [J_c, T_c] = compiled.jacobian(zeros(1, n), 'hybrid');
    expectTrue(all(isfinite(J_c(:))) && all(isfinite(T_c(:))), 'finite compiled results');
    % 100 000 rounded products: the two walks agree to rounding, not to 1e-12.
    expectClose(T_c, T, 1e-6, 'the two paths');
end

function jointValues()
    robot = diffkin.Robot.load('puma560');
    for backend = testBackends()
        r = robot.withBackend(backend{1});
        expectError(@() r.fk(zeros(1, 5)), 'diffkin:q_shape', 'expected 6 joint values.*got a 1-by-5 double');
        expectError(@() r.fk(zeros(3, 5)), 'diffkin:q_shape', 'N-by-6');
        expectError(@() r.fk(zeros(2, 6, 2)), 'diffkin:q_shape');
        expectError(@() r.jacobian([0 0 NaN 0 0 0]), 'diffkin:non_finite', '^q\(3\) \(joint 3, "joint3"\)');
        expectError(@() r.jacobian([zeros(1, 6); 0 Inf 0 0 0 0]), 'diffkin:non_finite', ...
                    '^q\(2, 2\) \(configuration 2, joint 2, "joint2"\)');
        expectError(@() r.fk('abcdef'), 'diffkin:wrong_type', 'text');
        expectError(@() r.fk(1i * ones(1, 6)), 'diffkin:wrong_type');
        expectError(@() r.fk({0, 0, 0, 0, 0, 0}), 'diffkin:wrong_type', 'cell');
        expectTrue(isequal(size(r.fk(single(zeros(1, 6)))), [4, 4]), 'single precision q is taken');
        expectTrue(isequal(size(r.jacobian(zeros(0, 6))), [6, 6, 0]), 'an empty batch');
    end
    expectError(@() robot.frames(zeros(2, 6)), 'diffkin:q_shape', 'one configuration');
    huge = diffkin.Robot.fromDh([1e308, 0, 0, 0; 1e308, 0, 0, 0]);
    for backend = testBackends()
        r = huge.withBackend(backend{1});
        expectError(@() r.fk([0, 0]), 'diffkin:non_finite', 'overflows');
        expectError(@() r.jacobian([0, 0; 0, 0], 'hybrid'), 'diffkin:non_finite', 'overflows');
    end
    arm = diffkin.Robot.fromDh([1 0 0 0], 'Backend', 'm');
    expectTrue(isequal(size(arm.jacobian([0.1; 0.2; 0.3])), [6, 1, 3]), 'an N-by-1 q of a 1-joint robot is a batch');
    expectError(@() arm.fk([0.1, 0.2]), 'diffkin:q_shape');
end

function frameAndOrder()
    robot = diffkin.Robot.load('planar2r');
    for backend = testBackends()
        r = robot.withBackend(backend{1});
        for q = {[0.1, 0.2], [0.1, 0.2; 0.3, 0.4]}
            expectError(@() r.jacobian(q{1}, 'world'), 'diffkin:unknown_frame', ...
                        '^frame: expected ''space'', ''body'' or ''hybrid'', got the text ''world''');
            expectError(@() r.jacobian(q{1}, 'space', 'omega'), 'diffkin:unknown_order', '^order:');
            expectError(@() r.jacobian(q{1}, 3), 'diffkin:wrong_type', '^frame: expected text');
        end
    end
end

function constructors()
    M = eye(4);
    expectError(@() diffkin.Robot.fromDh(zeros(0, 4)), 'diffkin:empty_chain');
    expectError(@() diffkin.Robot.fromDh([1 0 0]), 'diffkin:wrong_shape', 'any-by-4.*1-by-3');
    expectError(@() diffkin.Robot.fromDh([1 NaN 0 0]), 'diffkin:non_finite', 'rows\(1, 2\)');
    expectError(@() diffkin.Robot.fromDh([1 0 0 0], 'Convention', 'craig'), 'diffkin:unknown_convention');
    expectError(@() diffkin.Robot.fromDh([1 0 0 0], 'Types', {'spherical'}), 'diffkin:unknown_joint_type', 'joint 1');
    expectError(@() diffkin.Robot.fromDh([1 0 0 0], 'Types', {'revolute', 'revolute'}), 'diffkin:wrong_shape');
    expectError(@() diffkin.Robot.fromDh([1 0 0 0], 'Colour', 'red'), 'diffkin:unknown_field', 'Colour');
    expectError(@() diffkin.Robot.fromDh([1 0 0 0], 'Base'), 'diffkin:wrong_type', 'name-value');
    expectError(@() diffkin.Robot.fromDh([1 0 0 0], 'Tool', diag([-1 1 1 1])), 'diffkin:not_rigid', 'Tool.*det R = -1');
    expectError(@() diffkin.Robot.fromDh(struct('type', 'revolute', 'a', 1, 'alpha', 0, 'd', 0)), ...
                'diffkin:missing_field', 'theta');
    expectError(@() diffkin.Robot.fromPoe([0 0 2 0 0 0], M), 'diffkin:bad_screw_axis', ...
                '^fromPoe: screws\(1, :\): expected \|omega\| = 1.*got \|omega\| = 2');
    expectError(@() diffkin.Robot.fromPoe([0 0 0 0 0 0], M), 'diffkin:bad_prismatic_axis');
    expectError(@() diffkin.Robot.fromPoe([0 0 1 0 0], M), 'diffkin:wrong_shape');
    expectError(@() diffkin.Robot.fromPoe(zeros(0, 6), M), 'diffkin:empty_chain');
    expectError(@() diffkin.Robot.fromPoe([0 0 1 0 0 0], M(1:3, :)), 'diffkin:wrong_shape', 'fromPoe: M');
    expectError(@() diffkin.Robot.fromPoe([0 0 1 0 0 0], 2 * M), 'diffkin:not_rigid');
    expectError(@() diffkin.Robot.fromPoe([0 0 1 0 0 0], M, 'Form', 'spatial'), 'diffkin:unknown_form');
    expectError(@() diffkin.Robot.load('puma560').withBaseTool(eye(3)), 'diffkin:wrong_shape', 'withBaseTool: base');
    expectError(@() diffkin.Robot.load('puma560').withBackend('gpu'), 'diffkin:wrong_type', 'backend');
end

function jointInfo()
    robot = diffkin.Robot.fromDh([1 0 0 0; 1 0 0 0; 1 0 0 0], 'Backend', 'm');
    info = struct('name', {'a', 'b', 'c'}, 'limits', {[], [], []}, 'mimic', {[], [], []});
    same = info;
    same(2).name = 'a';
    expectError(@() robot.withJointInfo(same), 'diffkin:duplicate_name', ...
                '^withJointInfo: joint 2 \("a"\): the name is already used by joint 1');
    reversed = info;
    reversed(1).limits = [1, -1];
    expectError(@() robot.withJointInfo(reversed), 'diffkin:bad_limits', 'joint 1 \("a"\): limits');
    unknown = info;
    unknown(2).mimic = struct('joint', 'x');
    expectError(@() robot.withJointInfo(unknown), 'diffkin:bad_mimic', 'no joint is named "x"');
    itself = info;
    itself(2).mimic = struct('joint', 'b');
    expectError(@() robot.withJointInfo(itself), 'diffkin:bad_mimic', 'not another joint');
    chained = info;
    chained(2).mimic = struct('joint', 'a');
    chained(3).mimic = struct('joint', 'b');
    expectError(@() robot.withJointInfo(chained), 'diffkin:bad_mimic', 'itself a follower');
    infinite = info;
    infinite(2).mimic = struct('joint', 'a', 'multiplier', Inf);
    expectError(@() robot.withJointInfo(infinite), 'diffkin:non_finite', 'multiplier');
    expectError(@() robot.withJointInfo(info(1:2)), 'diffkin:wrong_shape', '3 joints');
end

function files()
    expectError(@() diffkin.Robot.load('no_such_robot'), 'diffkin:io_error', 'built-in models: .*puma560');
    expectError(@() diffkin.Robot.load('/no/such/arm.json'), 'diffkin:io_error', 'arm.json');
    expectError(@() diffkin.Robot.load(testPath('models')), 'diffkin:io_error', 'folder');
    expectError(@() diffkin.Robot.load(testPath('models/ur5.json'), 'base_link', 'tool0'), ...
                'diffkin:wrong_type', 'URDF files only');
    if diffkin.internal.compiled()
        expectError(@() diffkin.Robot.load(testPath('spec/vectors/urdf/ur5.urdf'), 'base_link', 'nowhere'), ...
                    'diffkin:not_in_chain', 'ur5.urdf');
    else
        expectError(@() diffkin.Robot.load(testPath('spec/vectors/urdf/ur5.urdf')), 'diffkin:io_error', ...
                    'reading URDF needs the compiled file');
        expectError(@() diffkin.Robot.load('ur5').withBackend('compiled'), 'diffkin:io_error', 'diffkin_mex');
    end
    folder = tempname();
    mkdir(folder);
    cleanup = onCleanup(@() rmdir(folder, 's'));
    file = fullfile(folder, 'arm.json');
    write(file, sprintf(['{"dh": {"convention": "standard",\n', ...
                         ' "joints": [{"type": "revolute", "a": 1, "alpha": 0, "d": 0, "theta": x}]}}']));
    expectError(@() diffkin.Robot.load(file), 'diffkin:json_syntax', ...
                'arm.json: not well-formed JSON at line 2, column 71: unexpected character ''x''');
    write(file, '{"urdf": {"path": "missing.urdf"}}');
    expectError(@() diffkin.Robot.load(file), 'diffkin:io_error', 'arm.json: urdf.path');
end

function helpers()
    expectError(@() diffkin.so3.exp([1 2]), 'diffkin:wrong_shape', 'so3.exp: w');
    expectError(@() diffkin.so3.exp([1 NaN 2]), 'diffkin:non_finite');
    expectError(@() diffkin.so3.log(2 * eye(3)), 'diffkin:not_rigid', 'so3.log: R');
    expectError(@() diffkin.se3.log(diag([1 1 -1 1])), 'diffkin:not_rigid', 'se3.log: T');
    expectError(@() diffkin.se3.inverse(ones(4)), 'diffkin:not_rigid');
    expectError(@() diffkin.se3.adjoint('T'), 'diffkin:wrong_type');
    expectError(@() diffkin.se3.exp(zeros(1, 5)), 'diffkin:wrong_shape', 'se3.exp: V');
    expectError(@() diffkin.se3.hat([1 2 3 4 5 Inf]), 'diffkin:non_finite');
end

function analysisInput()
    robot = diffkin.Robot.load('puma560');
    J = robot.jacobian(zeros(1, 6), 'hybrid');
    expectError(@() diffkin.analysis.manipulability(J, 'dexterity'), 'diffkin:unknown_measure', 'dexterity');
    expectError(@() diffkin.analysis.manipulability(J, 'yoshikawa', 'linear'), 'diffkin:unknown_part');
    expectError(@() diffkin.analysis.manipulability(J, 'yoshikawa', [4 4]), 'diffkin:unknown_part');
    expectError(@() diffkin.analysis.manipulability(J, 'yoshikawa', [0 1]), 'diffkin:unknown_part');
    expectError(@() diffkin.analysis.manipulability(J, 'yoshikawa', 'full', -1), 'diffkin:out_of_range', 'length');
    expectError(@() diffkin.analysis.manipulability(J, 'yoshikawa', 'full', NaN), 'diffkin:non_finite');
    expectError(@() diffkin.analysis.manipulability(J(1:5, :)), 'diffkin:wrong_shape');
    expectError(@() diffkin.analysis.check(robot, zeros(1, 6), [], '', 'wv', -1), 'diffkin:out_of_range');
    expectError(@() diffkin.analysis.check(robot, zeros(1, 6), @(q) zeros(6, 5), 'hybrid'), 'diffkin:wrong_shape');
    expectError(@() diffkin.analysis.finiteDifference(robot, zeros(1, 6), 'space', 'wv', zeros(1, 6)), ...
                'diffkin:out_of_range', 'steps');
end

function write(file, text)
    fid = fopen(file, 'w');
    fprintf(fid, '%s', text);
    fclose(fid);
end

function text = jsonText(node)
    % A value of diffkin.internal.parseJson written back as JSON text, every JSON type kept:
    % null (an empty double) as null, true and false, keys in their order.
    if isstruct(node)
        parts = cellfun(@(key, value) [diffkin.internal.toJson(key), ': ', jsonText(value)], node.keys, ...
                        node.values, 'UniformOutput', false);
        text = ['{', strjoin(parts, ', '), '}'];
    elseif iscell(node)
        parts = cellfun(@jsonText, node, 'UniformOutput', false);
        text = ['[', strjoin(parts, ', '), ']'];
    elseif isnumeric(node) && isempty(node)
        text = 'null';
    else
        text = diffkin.internal.toJson(node);
    end
end
