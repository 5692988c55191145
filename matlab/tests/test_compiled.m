function tests = test_compiled
    % TEST_COMPILED  The compiled path beyond its values (which test_vectors and test_properties
    %   check): function handles, a diffkin_mex that was cleared, argument conversions, and
    %   robots that are released.
    tests = {@functionHandles, @afterClearMex, @conversions, @releasedRobots};
end

function functionHandles()
    requireCompiled();
    robot = diffkin.Robot.load('ur5');
    q = [0.1, -0.4, 0.7, 0.2, 0.5, -0.3];
    for backend = {'m', 'compiled'}
        r = robot.withBackend(backend{1});
        J = r.jacobianFunction('body', 'vw');
        expectClose(J(q), r.withBackend('m').jacobian(q, 'body', 'vw'), 1e-12, [backend{1}, ' jacobianFunction']);
        expectClose(J([q; q]), repmat(J(q), [1, 1, 2]), 1e-12, [backend{1}, ' on a batch']);
        T = r.fkFunction();
        expectClose(T(q), r.withBackend('m').fk(q), 1e-12, [backend{1}, ' fkFunction']);
        expectError(@() J(q(1:5)), 'diffkin:q_shape');
    end
    expectError(@() robot.jacobianFunction('world'), 'diffkin:unknown_frame');
    compiled = robot.withBackend('compiled');
    J_raw = diffkin_mex('jacobian', compiled.compiledId(), q, 'hybrid', 'wv');
    expectClose(J_raw, compiled.jacobian(q, 'hybrid'), 0, 'diffkin_mex on the robot''s number');
    expectTrue(robot.withBackend('m').compiledId() == 0, 'no number on the M path');
    clear robot;  % the handles keep the robot registered
    J = diffkin.Robot.load('ur5').withBackend('compiled').jacobianFunction('hybrid');
    expectTrue(isequal(size(J(q)), [6, 6]), 'a handle outlives its robot');
end

function afterClearMex()
    % After "clear diffkin_mex" the file forgets its robots; a robot registers itself again.
    requireCompiled();
    robot = diffkin.Robot.load('puma560').withBackend('compiled');
    q = [0, -0.5, 0.8, 0, 0.6, 0];
    before = robot.jacobian(q, 'hybrid');
    clear diffkin_mex;
    expectClose(robot.jacobian(q, 'hybrid'), before, 0, 'jacobian after clear');
    clear diffkin_mex;
    expectClose(robot.fk(q), robot.withBackend('m').fk(q), 1e-12, 'fk after clear');
end

function conversions()
    requireCompiled();
    robot = diffkin.Robot.load('planar2r').withBackend('compiled');
    q = [0.5, -0.3];
    expected = robot.jacobian(q, 'hybrid');
    expectClose(robot.jacobian(single(q), 'hybrid'), expected, 1e-7, 'single q');
    expectClose(robot.jacobian(sparse(q), 'hybrid'), expected, 0, 'sparse q');
    expectClose(robot.jacobian(int8([1, 2]), 'hybrid'), robot.jacobian([1, 2], 'hybrid'), 0, 'integer q');
    if exist('string', 'builtin') || exist('string', 'file')  % MATLAB's strings
        expectClose(robot.jacobian(q, feval('string', 'hybrid')), expected, 0, 'a string frame');
    end
    expectError(@() robot.jacobian(q, 'hybrid', 'xy'), 'diffkin:unknown_order', '^order');
end

function releasedRobots()
    % A robot that is gone, with its copies and handles, is released from diffkin_mex.
    requireCompiled();
    before = diffkin_mex('count');
    robot = diffkin.Robot.load('planar2r').withBackend('compiled');
    copy = robot;
    J = robot.jacobianFunction('hybrid');
    expectTrue(diffkin_mex('count') == before + 1, 'registered once, shared by the copy and the handle');
    clear robot;
    J([0.1, 0.2]);
    clear J;
    expectTrue(diffkin_mex('count') == before + 1, 'the copy keeps it');
    copy.fk([0.1, 0.2]);
    clear copy;
    expectTrue(diffkin_mex('count') == before, 'released with the last copy');
    for k = 1:50
        r = diffkin.Robot.load('planar2r').withBackend('compiled');
        r.fk([0.1, 0.2]);
    end
    clear r;
    expectTrue(diffkin_mex('count') == before, 'robots made in a loop are released');
end
