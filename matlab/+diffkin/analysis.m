classdef analysis
    % ANALYSIS  Manipulability measures and the finite-difference check of a robot's Jacobians.
    %
    %   The definitions and results of the C++, Python and Java analysis modules
    %   (docs/analysis.md). Jacobians are 6-by-n in order 'wv', rows [omega; v].
    %
    %   s = diffkin.analysis.singularValues(J, part, length)
    %   m = diffkin.analysis.manipulability(J, measure, part, length)
    %   m = diffkin.analysis.manipulability(robot, q, measure, part, length, frame)
    %   steps = diffkin.analysis.defaultSteps(robot)
    %   J_fd = diffkin.analysis.finiteDifference(robot, q, frame, order, steps)
    %   report = diffkin.analysis.check(robot, q, jacobian, frame, order, tolerance)
    %
    %   A task is a part of the rows: 'translational' (default, the rows v), 'rotational'
    %   (omega), 'full' (all six) or a vector of rows (1-based, order 'wv'); the linear rows
    %   are divided by a characteristic length L (m, default 1): the full Jacobian mixes metres
    %   and radians, so its measures change with the unit of length unless L is given.
    %   Measures of the singular values s_1 >= ... >= s_p of the task matrix, p = min(k, n):
    %     'yoshikawa'           prod(s) = sqrt(det(A A'))       (Yoshikawa 1985), the default
    %     'condition'           s_1 / s_p, Inf at a singularity (Salisbury and Craig 1982)
    %     'inverse_condition'   s_p / s_1, in [0, 1]            (Klein and Blaho 1987)
    %     'min_singular_value'  s_p                             (Klein and Blaho 1987)
    %     'isotropy'            (prod s.^2)^(1/p) / mean(s.^2)  (Kim and Khosla 1991)

    properties (Constant)
        REVOLUTE_STEP = 1e-5   % central-difference step of revolute and screw joints, rad
        PRISMATIC_STEP = 1e-3  % of prismatic joints, m (FK is affine in them: no truncation)
    end

    methods (Static)

        function s = singularValues(J, part, unitLength)
            % SINGULARVALUES  The min(k, n) singular values of the task rows, descending.
            %
            %   J: 6-by-n Jacobian, order 'wv'; part and length as in manipulability.
            %
            %   Errors: diffkin:wrong_type, diffkin:wrong_shape, diffkin:non_finite,
            %   diffkin:unknown_part, diffkin:out_of_range (length).
            if nargin < 2
                part = 'translational';
            end
            if nargin < 3
                unitLength = 1;
            end
            s = svd(diffkin.analysis.task(J, part, unitLength));
        end

        function m = manipulability(varargin)
            % MANIPULABILITY  A manipulability measure of a Jacobian's task rows.
            %
            %   m = diffkin.analysis.manipulability(J, measure, part, length): J is a
            %   6-by-n Jacobian in order 'wv' (for example the hybrid one).
            %   m = diffkin.analysis.manipulability(robot, q, measure, part, length, frame):
            %   of the robot's Jacobian at q in frame (default 'hybrid'; 'body' gives the
            %   same values, 'space' those of the velocity at the world origin); q may be an
            %   N-by-Dof matrix, giving N-by-1 measures.
            %   Defaults: measure 'yoshikawa', part 'translational', length 1.
            %
            %   Errors: diffkin:unknown_measure, diffkin:unknown_part, diffkin:out_of_range,
            %   diffkin:wrong_shape, diffkin:non_finite, and those of robot.jacobian.
            if ~isempty(varargin) && isa(varargin{1}, 'diffkin.Robot')
                args = [varargin, cell(1, 6 - numel(varargin))];
                [robot, q, measure, part, unitLength, frame] = args{:};
                if isempty(frame)
                    frame = 'hybrid';
                end
                J = robot.jacobian(q, frame, 'wv');
                m = zeros(size(J, 3), 1);
                for k = 1:size(J, 3)
                    m(k) = diffkin.analysis.manipulability(J(:, :, k), measure, part, unitLength);
                end
                return
            end
            args = [varargin, cell(1, 4 - numel(varargin))];
            [J, measure, part, unitLength] = args{:};
            if isempty(measure)
                measure = 'yoshikawa';
            end
            measure = diffkin.internal.textArg(measure, 'measure');
            if isempty(part)
                part = 'translational';
            end
            if isempty(unitLength)
                unitLength = 1;
            end
            ids = {'yoshikawa', 'condition', 'inverse_condition', 'min_singular_value', 'isotropy'};
            if ~any(strcmp(measure, ids))
                diffkin.internal.raise('unknown_measure', sprintf('measure: expected %s, got ''%s''', ...
                                                                  strjoin(ids, ', '), measure));
            end
            s = diffkin.analysis.singularValues(J, part, unitLength);
            largest = s(1);
            smallest = s(end);
            switch measure
                case 'yoshikawa'
                    m = prod(s);
                case 'condition'
                    m = Inf;
                    if smallest > 0
                        m = largest / smallest;
                    end
                case 'inverse_condition'
                    m = 0;
                    if largest > 0
                        m = smallest / largest;
                    end
                case 'min_singular_value'
                    m = smallest;
                otherwise  % isotropy, through logarithms so that the product cannot underflow
                    m = 0;
                    if smallest > 0
                        m = min(1, exp(2 * mean(log(s))) / mean(s.^2));
                    end
            end
        end

        function steps = defaultSteps(robot)
            % DEFAULTSTEPS  The central-difference step of each joint (1-by-Dof):
            %   PRISMATIC_STEP for a joint whose Jacobian column has no angular part,
            %   REVOLUTE_STEP otherwise.
            J = robot.withBackend('m').jacobian(zeros(1, robot.Dof), 'space');
            steps = repmat(diffkin.analysis.REVOLUTE_STEP, 1, robot.Dof);
            steps(sqrt(sum(J(1:3, :).^2, 1)) <= 1e-12) = diffkin.analysis.PRISMATIC_STEP;
        end

        function J = finiteDifference(robot, q, frame, order, steps)
            % FINITEDIFFERENCE  Central differences of FK on SE(3), 6-by-Dof.
            %
            %   Column i is log(T(q + h e_i) T(q - h e_i)^-1) / 2h ('space'),
            %   log(T(q - h e_i)^-1 T(q + h e_i)) / 2h ('body'), or the space angular part
            %   with (p(q + h e_i) - p(q - h e_i)) / 2h ('hybrid'); steps default to
            %   defaultSteps(robot).
            %
            %   Errors: diffkin:q_shape, diffkin:non_finite, diffkin:out_of_range (a step
            %   that is not positive), diffkin:unknown_frame, diffkin:unknown_order.
            if nargin < 3
                frame = 'space';
            end
            if nargin < 4
                order = 'wv';
            end
            if nargin < 5
                steps = diffkin.analysis.defaultSteps(robot);
            end
            frame = diffkin.internal.textArg(frame, 'frame');
            order = diffkin.internal.textArg(order, 'order');
            robot.jacobian(q, frame, order);  % checks q, frame and order
            q = reshape(double(q), 1, []);
            n = robot.Dof;
            if ~isnumeric(steps) || numel(steps) ~= n
                diffkin.internal.raise('q_shape', sprintf('steps: expected %d steps', n));
            end
            J = zeros(6, n);
            for i = 1:n
                h = steps(i);
                if ~(h > 0) || ~isfinite(h)
                    message = sprintf('steps(%d): expected a positive number, got %g', i, h);
                    diffkin.internal.raise('out_of_range', message);
                end
                e = zeros(1, n);
                e(i) = h;
                T_plus = robot.fk(q + e);
                T_minus = robot.fk(q - e);
                if strcmp(frame, 'body')
                    V = diffkin.se3.logOf(diffkin.internal.rigidInverse(T_minus) * T_plus);
                else
                    V = diffkin.se3.logOf(T_plus * diffkin.internal.rigidInverse(T_minus));
                end
                if strcmp(frame, 'hybrid')
                    V(4:6) = T_plus(1:3, 4) - T_minus(1:3, 4);
                end
                J(:, i) = V / (2 * h);
            end
            if strcmp(order, 'vw')
                J = J([4:6, 1:3], :);
            end
        end

        function report = check(robot, q, jacobian, frame, order, tolerance)
            % CHECK  A robot's Jacobians, or your own, against central differences of FK.
            %
            %   report = diffkin.analysis.check(robot, q) compares robot.jacobian in the
            %   three frames (order 'wv') at q with finiteDifference, column by column.
            %   report = diffkin.analysis.check(robot, q, jacobian, frame, order) checks a
            %   function handle jacobian(q) -> 6-by-Dof against the frame and order it claims;
            %   with frame '' it compares it with every frame and order and passes when one
            %   matches (report.matches, such as {'hybrid/wv'}).
            %   Column i passes within 100 (h_i^2 + eps / h_i)(1 + L), h_i^2 dropped for
            %   prismatic joints, L the reach at q in metres (the largest of |p| and the
            %   linear parts of the space and hybrid columns); tolerance > 0 replaces it.
            %   Without an output argument the report's table is printed.
            %
            %   report: struct with passed, q, steps, entries (frame, order, errors,
            %   tolerances, passed: one per comparison), matches and text (the table).
            %
            %   Errors: diffkin:q_shape, diffkin:non_finite, diffkin:out_of_range
            %   (tolerance < 0), diffkin:wrong_shape (the function's result).
            if nargin < 3
                jacobian = [];
            end
            if nargin < 4
                frame = '';
            end
            if nargin < 5 || isempty(order)
                order = 'wv';
            end
            if nargin < 6
                tolerance = 0;
            end
            if ~isnumeric(tolerance) || ~isscalar(tolerance) || ~(tolerance >= 0) || ~isfinite(tolerance)
                diffkin.internal.raise('out_of_range', 'tolerance: expected 0 or a positive number');
            end
            robot.fk(q);  % checks q
            q = reshape(double(q), 1, []);
            n = robot.Dof;
            steps = diffkin.analysis.defaultSteps(robot);
            scale = 1 + diffkin.analysis.reach(robot, q);
            curved = steps ~= diffkin.analysis.PRISMATIC_STEP;
            tolerances = 100 * (curved .* steps.^2 + eps ./ steps) * scale;
            if tolerance > 0
                tolerances(:) = tolerance;
            end
            user = [];
            if ~isempty(jacobian)
                user = jacobian(q);
                if ~isnumeric(user) || ~isequal(size(user), [6, n])
                    diffkin.internal.raise('wrong_shape', sprintf('jacobian(q): expected a 6-by-%d matrix, got %s', ...
                                                                  n, diffkin.internal.describe(user)));
                end
            end
            identify = ~isempty(jacobian) && isempty(frame);
            entries = struct('frame', {}, 'order', {}, 'errors', {}, 'tolerances', {}, 'passed', {});
            matches = {};
            for f = {'space', 'body', 'hybrid'}
                for o = {'wv', 'vw'}
                    if isempty(jacobian)
                        wanted = strcmp(o{1}, 'wv') && (isempty(frame) || strcmp(f{1}, frame));
                    else
                        wanted = identify || (strcmp(f{1}, frame) && strcmp(o{1}, order));
                    end
                    if ~wanted
                        continue
                    end
                    actual = user;
                    if isempty(actual)
                        actual = robot.jacobian(q, f{1}, o{1});
                    end
                    reference = diffkin.analysis.finiteDifference(robot, q, f{1}, o{1}, steps);
                    errors = max(abs(actual - reference), [], 1);
                    errors(any(isnan(actual), 1)) = NaN;
                    passed = all(errors <= tolerances);  % NaN fails
                    entries(end + 1) = struct('frame', f{1}, 'order', o{1}, 'errors', errors, ...
                                              'tolerances', tolerances, 'passed', passed); %#ok<AGROW>
                    if ~isempty(jacobian) && passed
                        matches{end + 1} = [f{1}, '/', o{1}]; %#ok<AGROW>
                    end
                end
            end
            if identify
                passed = ~isempty(matches);
            else
                passed = all([entries.passed]);
            end
            report = struct('passed', passed, 'q', q, 'steps', steps, 'entries', entries, ...
                            'matches', {matches}, 'text', '');
            report.text = diffkin.analysis.table(report);
            if nargout == 0
                fprintf('%s', report.text);
                clear report;
            end
        end

    end

    methods (Static, Access = private)

        function A = task(J, part, unitLength)
            % The task rows of a 6-by-n Jacobian, linear rows divided by length.
            J = diffkin.internal.checkMatrix(J, [6, NaN], 'J');
            if size(J, 2) < 1
                diffkin.internal.raise('wrong_shape', 'J: expected a 6-by-n matrix with n >= 1, got 6-by-0');
            end
            if ~isnumeric(unitLength) || ~isscalar(unitLength) || ~isreal(unitLength)
                diffkin.internal.raise('wrong_type', 'length: expected a number of metres');
            end
            if ~isfinite(unitLength)
                diffkin.internal.raise('non_finite', sprintf('length: expected a finite number, got %g', unitLength));
            end
            if unitLength <= 0
                message = sprintf('length: expected a positive length in metres, got %g', unitLength);
                diffkin.internal.raise('out_of_range', message);
            end
            if ischar(part) || isa(part, 'string')
                ids = {'translational', 'rotational', 'full'};
                rows = {diffkin.Twist.LINEAR + (1:3), diffkin.Twist.ANGULAR + (1:3), 1:6};
                k = find(strcmp(char(part), ids), 1);
                if isempty(k)
                    message = ['part: expected ''translational'', ''rotational'', ''full'' or rows, ', ...
                               'got ''%s'''];
                    diffkin.internal.raise('unknown_part', sprintf(message, char(part)));
                end
                rows = rows{k};
            else
                rows = part;
                if ~isnumeric(rows) || isempty(rows) || ~isvector(rows) || any(rows ~= round(rows)) || ...
                        any(rows < 1 | rows > 6) || numel(unique(rows)) ~= numel(rows)
                    diffkin.internal.raise('unknown_part', sprintf(['part: expected distinct rows ', ...
                                                                    'among 1 to 6, got %s'], mat2str(rows)));
                end
            end
            A = J(rows, :);
            linear = rows > diffkin.Twist.LINEAR;
            A(linear, :) = A(linear, :) / unitLength;
        end

        function L = reach(robot, q)
            % The largest of |p| and the linear parts of the space and hybrid columns (m).
            T = robot.fk(q);
            L = norm(T(1:3, 4));
            for f = {'space', 'hybrid'}
                J = robot.jacobian(q, f{1});
                L = max([L, sqrt(sum(J(4:6, :).^2, 1))]);
            end
        end

        function text = table(report)
            % The report as a table: error / tolerance of each column.
            words = {'FAILED', 'PASSED'};
            text = sprintf('diffkin check: %s at q = %s\n', words{report.passed + 1}, mat2str(report.q, 6));
            for e = report.entries
                marks = {'FAIL', 'ok'};
                text = [text, sprintf('jacobian  %-7s %-3s %-5s', e.frame, e.order, marks{e.passed + 1})]; %#ok<AGROW>
                text = [text, sprintf('  %.1e/%.1e', [e.errors; e.tolerances]), newline()]; %#ok<AGROW>
            end
            for k = 1:numel(report.matches)
                text = [text, sprintf('the Jacobian checked matches %s\n', report.matches{k})]; %#ok<AGROW>
            end
        end

    end
end
