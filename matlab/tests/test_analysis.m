function tests = test_analysis
    % TEST_ANALYSIS  Manipulability against spec/vectors/analysis/manipulability.json (numpy
    %   closed forms and roboticstoolbox on Pinocchio's Jacobians), the planar 2R's closed form,
    %   and the finite-difference check: it passes the robots' Jacobians, refutes a Jacobian
    %   in the wrong frame, and identifies the lesson's DH column formula as the hybrid one.
    tests = {@manipulabilityVectors, @planarClosedForm, @characteristicLength, @checkPasses, ...
             @checkIdentifiesTheDhFormula, @checkRefutesAWrongJacobian};
end

function manipulabilityVectors()
    data = testData('spec/vectors/analysis/manipulability.json');
    tol = jsonGet(data, 'tolerance', 'abs');
    groups = jsonGet(data, 'groups');
    count = 0;
    for g = 1:numel(groups)
        robot = diffkin.Robot.fromModel(jsonGet(groups{g}, 'model'), 'manipulability.json').withBackend('m');
        cases = jsonGet(groups{g}, 'cases');
        for k = 1:numel(cases)
            c = cases{k};
            q = jsonMatrix(jsonGet(c, 'q'));
            J = jsonMatrix(jsonGet(c, 'J_hybrid'));
            expectClose(robot.jacobian(q, 'hybrid'), J, tol, [jsonGet(c, 'id'), ' J_hybrid']);
            tasks = jsonGet(c, 'tasks');
            for t = 1:numel(tasks)
                task = tasks{t};
                part = jsonGet(task, 'part');
                if iscell(part)
                    part = jsonMatrix(part) + 1;  % the file's rows are 0-based
                end
                unitLength = jsonGet(task, 'length');
                if isempty(unitLength)
                    unitLength = 1;
                end
                what = sprintf('%s task %d', jsonGet(c, 'id'), t);
                expectClose(diffkin.analysis.singularValues(J, part, unitLength), ...
                            jsonMatrix(jsonGet(task, 'singular_values'))', tol, [what, ' singular values']);
                measures = jsonGet(task, 'measures');
                for m = 1:numel(measures.keys)
                    expected = measures.values{m};
                    if isempty(expected)  % null: undefined at a singular task
                        continue
                    end
                    name = measures.keys{m};
                    expectClose(diffkin.analysis.manipulability(J, name, part, unitLength), expected, tol, ...
                                [what, ' ', name]);
                    expectClose(diffkin.analysis.manipulability(robot, q, name, part, unitLength, 'body'), ...
                                expected, tol, [what, ' ', name, ' from the robot, body frame']);
                    count = count + 1;
                end
            end
        end
    end
    expectTrue(count > 100, sprintf('expected the measures of every task, got %d', count));
end

function planarClosedForm()
    % Yoshikawa's measure of the planar 2R's position rows is l1 l2 |sin q2| (docs/analysis.md).
    arm = diffkin.Robot.load('planar2r');
    Q = [0.5, -0.3; 1.1, 2.0; -0.4, 1e-3];
    expected = 1.0 * 0.8 * abs(sin(Q(:, 2)));
    expectClose(diffkin.analysis.manipulability(arm, Q, 'yoshikawa', diffkin.Twist.LINEAR + [1, 2]), ...
                expected, 1e-12, 'l1 l2 |sin q2|');
    expectClose(diffkin.analysis.manipulability(arm, Q), expected, 1e-12, 'translational rows, k > n');
    expectTrue(diffkin.analysis.manipulability(arm, [0.3, 0], 'condition') > 1e12, 'condition at a singularity');
    expectTrue(diffkin.analysis.manipulability(arm, [0.3, 0], 'isotropy') < 1e-12, 'isotropy at a singularity');
end

function characteristicLength()
    % Dividing the linear rows by L = 1000 (metres to kilometres) changes the full measures.
    robot = diffkin.Robot.load('puma560');
    J = robot.jacobian([0, -0.5, 0.8, 0, 0.6, 0], 'hybrid');
    scaled = J;
    scaled(diffkin.Twist.LINEAR + (1:3), :) = scaled(diffkin.Twist.LINEAR + (1:3), :) / 1000;
    expectClose(diffkin.analysis.singularValues(J, 'full', 1000), svd(scaled), 1e-14, 'rows v / L');
    expectClose(diffkin.analysis.singularValues(J, 'rotational'), svd(J(1:3, :)), 1e-14, 'rows omega');
end

function checkPasses()
    for name = {'puma560', 'stanford', 'panda', 'ur5'}
        robot = diffkin.Robot.load(name{1});
        rng(5);
        q = 2 * rand(1, robot.Dof) - 1;
        report = diffkin.analysis.check(robot, q);
        expectTrue(report.passed, [name{1}, ': ', report.text]);
        expectTrue(numel(report.entries) == 3, 'three frames checked');
    end
    stanford = diffkin.Robot.load('stanford');
    steps = diffkin.analysis.defaultSteps(stanford);
    expectTrue(isequal(steps == diffkin.analysis.PRISMATIC_STEP, strcmp(stanford.VariableTypes, 'prismatic')), ...
               'the prismatic joint takes the prismatic step');
end

function checkIdentifiesTheDhFormula()
    % The lesson's Section 6 DH columns (z_(j-1), z_(j-1) x (o_n - o_(j-1))), written here from
    % the DH frames, are the hybrid Jacobian, not the space one (docs/errata.md, item 1).
    arm = diffkin.Robot.load('puma560');
    q = [0.3, -0.5, 0.8, 0.1, 0.6, -0.2];
    claimed = diffkin.analysis.check(arm, q, @(q) dhColumns(arm, q), 'space', 'wv');
    expectTrue(~claimed.passed, 'the DH formula is not the space Jacobian');
    found = diffkin.analysis.check(arm, q, @(q) dhColumns(arm, q), '');
    expectTrue(isequal(found.matches, {'hybrid/wv'}), ['it is the hybrid one: ', found.text]);
end

function checkRefutesAWrongJacobian()
    robot = diffkin.Robot.load('ur5');
    q = [0.1, -0.7, 1.2, 0.3, -0.4, 0.9];
    wrong = diffkin.analysis.check(robot, q, @(q) robot.jacobian(q, 'space'), 'body', 'wv');
    expectTrue(~wrong.passed, 'Js is not Jb');
    swapped = diffkin.analysis.check(robot, q, @(q) robot.jacobian(q, 'body', 'vw'), '');
    expectTrue(isequal(swapped.matches, {'body/vw'}), swapped.text);
    fd = diffkin.analysis.finiteDifference(robot, q, 'hybrid', 'vw');
    expectClose(fd, robot.jacobian(q, 'hybrid', 'vw'), 1e-8, 'finite differences');
end

function J = dhColumns(robot, q)
    poses = robot.frames(q);
    o_n = poses(1:3, 4, end);
    J = zeros(6, robot.Dof);
    for j = 1:robot.Dof
        z = poses(1:3, 3, j);
        o = poses(1:3, 4, j);
        J(:, j) = [z; cross(z, o_n - o)];
    end
end
