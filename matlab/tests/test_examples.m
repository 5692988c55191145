function tests = test_examples
    % TEST_EXAMPLES  The examples of matlab/examples run and their assertions hold.
    tests = {@quickstart, @simulinkBlock};
end

function quickstart()
    output = evalc('run(fullfile(testPath(''matlab/examples''), ''quickstart.m''))');
    expectTrue(~isempty(strfind(output, 'expected |omega| = 1')), ['its output: ', output]); %#ok<STREMP>
end

function simulinkBlock()
    addpath(testPath('matlab/examples'));
    robot = diffkin.Robot.load('ur5');
    chain = robot.chain();
    q = [0.1; -0.4; 0.7; 0.2; 0.5; -0.3];  % a signal: a column
    expectClose(simulinkJacobian(q, chain), robot.withBackend('m').jacobian(q, 'hybrid'), 0, 'the block');
end
