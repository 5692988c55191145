function tests = test_properties
    % TEST_PROPERTIES  The relations of spec/CONVENTIONS.md section 4 and closed forms, on seeded
    %   random robots of every description: FK against products of matrix exponentials (expm)
    %   and DH matrices written out here, each Jacobian against finite differences of FK, the
    %   relations between the three Jacobians, toPoe and withBaseTool, batches against single
    %   calls, the compiled path against the M path, and the SO(3)/SE(3) helpers against expm.
    tests = {@fkClosedForms, @jacobiansAreDerivatives, @jacobianRelations, @toPoeKeepsTheRobot, ...
             @screwsOfPoeRobots, @baseAndTool, @batchesEqualSingleCalls, @compiledEqualsM, ...
             @chainFunctions, @so3Helpers, @se3Helpers};
end

function fkClosedForms()
    for seed = 1:3
        for kind = {'standard', 'modified', 'space', 'body'}
            [robot, d] = randomRobot(kind{1}, 5, seed);
            q = 2 * rand(1, 5) - 1;
            expectClose(robot.fk(q), closedForm(d, q), 1e-12, sprintf('%s fk, seed %d', kind{1}, seed));
        end
    end
end

function jacobiansAreDerivatives()
    % [V_s] = Tdot T^-1, [V_b] = T^-1 Tdot, hybrid = (omega_s, pdot): central differences.
    h = 1e-6;
    for kind = {'standard', 'modified', 'space', 'body'}
        [robot, ~] = randomRobot(kind{1}, 6, 11);
        q = 2 * rand(1, 6) - 1;
        T = robot.fk(q);
        for i = 1:6
            e = zeros(1, 6);
            e(i) = h;
            Tdot = (robot.fk(q + e) - robot.fk(q - e)) / (2 * h);
            Vs = vee(Tdot / T);
            Vb = vee(T \ Tdot);
            what = sprintf('%s column %d', kind{1}, i);
            expectClose(robot.jacobian(q, 'space') * unit(6, i), Vs, 1e-7, [what, ' space']);
            expectClose(robot.jacobian(q, 'body') * unit(6, i), Vb, 1e-7, [what, ' body']);
            expectClose(robot.jacobian(q, 'hybrid') * unit(6, i), [Vs(1:3); Tdot(1:3, 4)], 1e-7, [what, ' hybrid']);
        end
    end
end

function jacobianRelations()
    for kind = {'standard', 'modified', 'space', 'body'}
        robot = randomRobot(kind{1}, 7, 5);
        q = 2 * rand(1, 7) - 1;
        T = robot.fk(q);
        R = T(1:3, 1:3);
        p = T(1:3, 4);
        J_s = robot.jacobian(q, 'space');
        J_b = robot.jacobian(q, 'body');
        J_h = robot.jacobian(q, 'hybrid');
        T_inv = [R', -R' * p; 0, 0, 0, 1];
        expectClose(J_b, adjointOf(T_inv) * J_s, 1e-12, [kind{1}, ' Jb = Ad(T^-1) Js']);
        expectClose(J_h, [eye(3), zeros(3); -skew(p), eye(3)] * J_s, 1e-12, [kind{1}, ' Jh = [I 0; -[p] I] Js']);
        expectClose(J_h, blkdiag(R, R) * J_b, 1e-12, [kind{1}, ' Jh = [R 0; 0 R] Jb']);
    end
end

function toPoeKeepsTheRobot()
    for kind = {'standard', 'modified', 'space', 'body'}
        robot = randomRobot(kind{1}, 6, 7);
        Q = 2 * rand(4, 6) - 1;
        for form = {'space', 'body'}
            other = robot.toPoe(form{1});
            what = sprintf('%s toPoe(%s)', kind{1}, form{1});
            expectClose(other.fk(Q), robot.fk(Q), 1e-12, [what, ' fk']);
            for frame = {'space', 'body', 'hybrid'}
                expectClose(other.jacobian(Q, frame{1}), robot.jacobian(Q, frame{1}), 1e-12, [what, ' ', frame{1}]);
            end
            expectClose(other.Base, robot.Base, 0, [what, ' base']);
            expectClose(other.Tool, robot.Tool, 0, [what, ' tool']);
        end
    end
end

function screwsOfPoeRobots()
    % The screws of a PoE robot are those it was made from; space and body are Ad_M apart.
    [robot, d] = randomRobot('space', 6, 3);
    expectClose(robot.screws('space'), d.screws, 1e-12, 'space screws');
    expectClose(robot.home(), d.M, 1e-12, 'home pose');
    expectClose(robot.screws('body'), (adjointOf(inv(d.M)) * d.screws')', 1e-12, 'body screws');
    [robot, d] = randomRobot('body', 6, 3);
    expectClose(robot.screws('body'), d.screws, 1e-12, 'body screws of a body robot');
    expectTrue(isequal(robot.JointTypes, {'revolute', 'screw', 'prismatic', 'revolute', 'screw', 'prismatic'}), ...
               'joint types from the screws');
    expectClose(robot.Pitches([1 3 4 6]), zeros(1, 4), 0, 'pitch of revolute and prismatic joints');
    expectClose(robot.Pitches(2), d.screws(2, 1:3) * d.screws(2, 4:6)', 1e-15, 'screw pitch w . v');
end

function baseAndTool()
    [robot, ~] = randomRobot('standard', 5, 9);
    rng(90);
    B = [expm(skew(randn(3, 1))), randn(3, 1); 0 0 0 1];
    E = [expm(skew(randn(3, 1))), randn(3, 1); 0 0 0 1];
    moved = robot.withBaseTool(B, E);
    q = rand(1, 5);
    expectClose(moved.fk(q), B * robot.fk(q) * E, 1e-12, 'fk between base and tool');
    expectClose(moved.jacobian(q, 'space'), adjointOf(B) * robot.jacobian(q, 'space'), 1e-12, 'Js moves with the base');
    expectClose(moved.jacobian(q, 'body'), adjointOf(inv(E)) * robot.jacobian(q, 'body'), 1e-12, ...
                'Jb moves with the tool');
    expectClose(moved.Base, B * robot.Base, 1e-15, 'Base');
    frames = moved.frames(q);
    original = robot.frames(q);
    expectClose(frames(:, :, 3), B * original(:, :, 3), 1e-12, 'frames move with the base');
end

function batchesEqualSingleCalls()
    for kind = {'standard', 'modified', 'space', 'body'}
        for backend = testBackends()
            robot = randomRobot(kind{1}, 6, 13).withBackend(backend{1});
            Q = 4 * rand(9, 6) - 2;
            [J, T] = robot.jacobian(Q, 'body', 'vw');
            for k = 1:9
                what = sprintf('%s %s configuration %d', kind{1}, backend{1}, k);
                expectClose(J(:, :, k), robot.jacobian(Q(k, :), 'body', 'vw'), 1e-12, what);
                expectClose(T(:, :, k), robot.fk(Q(k, :)), 1e-12, what);
            end
        end
    end
end

function compiledEqualsM()
    requireCompiled();
    urdf = diffkin.Robot.load(testPath('spec/vectors/urdf/panda.urdf'), 'panda_link0', 'panda_link8');
    robots = {randomRobot('standard', 8, 2), randomRobot('space', 8, 2), randomRobot('body', 7, 2), ...
              urdf, diffkin.Robot.load('stanford')};
    for r = 1:numel(robots)
        m = robots{r}.withBackend('m');
        c = robots{r}.withBackend('compiled');
        rng(r);
        Q = 4 * rand(5, m.Dof) - 2;
        for frame = {'space', 'body', 'hybrid'}
            for order = {'wv', 'vw'}
                what = sprintf('robot %d %s %s', r, frame{1}, order{1});
                expectClose(c.jacobian(Q, frame{1}, order{1}), m.jacobian(Q, frame{1}, order{1}), 1e-12, ...
                            [what, ' batch']);
                q = Q(2, :);
                expectClose(c.jacobian(q, frame{1}, order{1}), m.jacobian(q, frame{1}, order{1}), 1e-12, what);
            end
        end
        expectClose(c.fk(Q), m.fk(Q), 1e-12, sprintf('robot %d fk', r));
    end
end

function chainFunctions()
    % The fixed-size functions of diffkin.chain on robot.chain() (MATLAB Function blocks) are
    % what the robot's methods compute.
    robot = randomRobot('modified', 6, 4);
    c = robot.chain();
    q = rand(1, 6);
    expectClose(diffkin.chain.fk(c, q), robot.fk(q), 0, 'chain fk');
    expectClose(diffkin.chain.jacobian(c, q, 'hybrid', 'vw'), robot.jacobian(q, 'hybrid', 'vw'), 0, 'chain jacobian');
    expectClose(diffkin.chain.frames(c, q), robot.frames(q), 0, 'chain frames');
    names = fieldnames(c);
    for k = 1:numel(names)
        expectTrue(isnumeric(c.(names{k})) || islogical(c.(names{k})), ['chain.', names{k}, ' is numeric']);
    end
end

function so3Helpers()
    rng(17);
    for k = 1:20
        w = randn(3, 1) * (k / 7);  % angles up to about 5 rad, past pi
        R = diffkin.so3.exp(w);
        expectClose(R, expm(skew(w)), 1e-12, 'so3.exp = expm');
        expectClose(diffkin.so3.exp(diffkin.so3.log(R)), R, 1e-12, 'exp(log R)');
        expectTrue(norm(diffkin.so3.log(R)) <= pi + 1e-12, '|log R| <= pi');
        expectClose(diffkin.so3.vee(diffkin.so3.hat(w)), w, 0, 'vee(hat(w))');
        % A matrix product and cross() may round apart by an ulp or two of |w| |x| (BLAS with FMA).
        x = [1; 2; 3];
        expectClose(diffkin.so3.hat(w) * x, cross(w, x), 8 * eps * norm(w) * norm(x), 'hat(w) x = w x x');
    end
    axis = [2; -1; 2] / 3;
    for t = [1e-9, 1e-5, pi - 1e-7]
        expectClose(diffkin.so3.log(expm(skew(t * axis))), t * axis, 1e-9, sprintf('log near 0 and pi, t = %g', t));
    end
    w = diffkin.so3.log(expm(skew(pi * axis)));  % a half turn about axis is one about -axis
    expectClose(abs(w), pi * abs(axis), 1e-9, 'log of a half turn');
    expectClose(diffkin.so3.log(eye(3)), zeros(3, 1), 0, 'log I');
end

function se3Helpers()
    rng(19);
    for k = 1:20
        V = randn(6, 1) * (k / 7);  % |omega| not 1: the lesson's erratum 4
        T = diffkin.se3.exp(V);
        expectClose(T, expm(diffkin.se3.hat(V)), 1e-11, 'se3.exp = expm of [V]');
        expectClose(diffkin.se3.exp(diffkin.se3.log(T)), T, 1e-10, 'exp(log T)');
        expectClose(diffkin.se3.vee(diffkin.se3.hat(V)), V, 0, 'vee(hat(V))');
        expectClose(diffkin.se3.inverse(T) * T, eye(4), 1e-12, 'inverse');
        X = diffkin.se3.hat(randn(6, 1));
        moved = diffkin.se3.hat(diffkin.se3.adjoint(T) * diffkin.se3.vee(X));
        expectClose(moved, T * X / T, 1e-10, '[Ad_T V] = T [V] T^-1');
    end
    expectClose(diffkin.se3.exp([0 0 0 1 2 3]), [eye(3), [1; 2; 3]; 0 0 0 1], 0, 'a pure translation');
end

function T = closedForm(d, q)
    % FK written out: DH matrices, or products of expm of the screws.
    T = d.base;
    n = numel(q);
    switch d.kind
        case {'standard', 'modified'}
            for i = 1:n
                a = d.rows(i, 1);
                alpha = d.rows(i, 2);
                dz = d.rows(i, 3) + d.prismatic(i) * q(i);
                theta = d.rows(i, 4) + ~d.prismatic(i) * q(i);
                if strcmp(d.kind, 'standard')
                    A = rotz(theta) * transz(dz) * transx(a) * rotx(alpha);
                else
                    A = rotx(alpha) * transx(a) * rotz(theta) * transz(dz);
                end
                T = T * A;
            end
        case 'space'
            for i = 1:n
                T = T * expm(twistHat(d.screws(i, :)) * q(i));
            end
            T = T * d.M;
        otherwise
            T = T * d.M;
            for i = 1:n
                T = T * expm(twistHat(d.screws(i, :)) * q(i));
            end
    end
    T = T * d.tool;
end

function X = twistHat(S)
    X = [skew(S(1:3)), S(4:6)'; 0, 0, 0, 0];
end

function T = rotz(t)
    T = [cos(t), -sin(t), 0, 0; sin(t), cos(t), 0, 0; 0, 0, 1, 0; 0, 0, 0, 1];
end

function T = rotx(t)
    T = [1, 0, 0, 0; 0, cos(t), -sin(t), 0; 0, sin(t), cos(t), 0; 0, 0, 0, 1];
end

function T = transz(d)
    T = eye(4);
    T(3, 4) = d;
end

function T = transx(a)
    T = eye(4);
    T(1, 4) = a;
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

function e = unit(n, i)
    e = zeros(n, 1);
    e(i) = 1;
end
