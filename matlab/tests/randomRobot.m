function [robot, description] = randomRobot(kind, n, seed)
    % RANDOMROBOT  A seeded random robot for the property tests, and what it was made from.
    %
    %   kind: 'standard' or 'modified' (DH rows, about a third prismatic joints), 'space' or
    %   'body' (PoE screws: revolute, screw and prismatic joints, a random home pose M), each
    %   with a random base and tool. description has the parameters, for closed forms in the
    %   tests: rows and prismatic (DH), screws and M (PoE), base, tool.

    rng(seed);
    description.base = randomPose();
    description.tool = randomPose();
    description.kind = kind;
    if any(strcmp(kind, {'standard', 'modified'}))
        rows = [rand(n, 1) - 0.5, pi * (2 * rand(n, 1) - 1), rand(n, 1) - 0.5, pi * (2 * rand(n, 1) - 1)];
        prismatic = rand(1, n) < 0.3;
        types = repmat({'revolute'}, 1, n);
        types(prismatic) = {'prismatic'};
        description.rows = rows;
        description.prismatic = prismatic;
        robot = diffkin.Robot.fromDh(rows, 'Convention', kind, 'Types', types, ...
                                     'Base', description.base, 'Tool', description.tool, 'Backend', 'm');
        return
    end
    screws = zeros(n, 6);
    for i = 1:n
        w = randn(3, 1);
        w = w / norm(w);
        r = randn(3, 1);
        switch mod(i, 3)
            case 0  % prismatic
                screws(i, :) = [0, 0, 0, w'];
            case 1  % revolute
                screws(i, :) = [w', -cross(w, r)'];
            otherwise  % screw, pitch h
                screws(i, :) = [w', (-cross(w, r) + (rand() - 0.5) * w)'];
        end
    end
    description.screws = screws;
    description.M = randomPose();
    robot = diffkin.Robot.fromPoe(screws, description.M, 'Form', kind, 'Base', description.base, ...
                                  'Tool', description.tool, 'Backend', 'm');
end

function T = randomPose()
    w = randn(3, 1);
    W = [0, -w(3), w(2); w(3), 0, -w(1); -w(2), w(1), 0];
    T = [expm(W), randn(3, 1); 0, 0, 0, 1];
end
