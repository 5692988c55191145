function diffkin_conformance(mode)
    % DIFFKIN_CONFORMANCE  The conformance runner of spec/CONVENTIONS.md section 11, in Octave.
    %
    %   diffkin_conformance('')        reads one request {"model": ..., "q": [[...], ...]} on
    %                                  standard input, writes the results (T, J_space, J_body,
    %                                  J_hybrid per configuration, order wv) or
    %                                  {"error": {"code", "message"}} on standard output, and
    %                                  exits with status 0 or 1; a request with "frames"
    %                                  ([{"link": name or index, "point": [3] or "X": 4x4}])
    %                                  has each result hold "frames", the pose and the three
    %                                  Jacobians of every frame asked for, in its order
    %                                  (robot.jacobians; spec/CONVENTIONS.md sections 6.7, 11).
    %                                  Another key is unknown_field; q must be a list of lists
    %                                  of JSON numbers (true, a string or null: wrong_type; a
    %                                  list nested deeper, a row of the wrong length: q_shape;
    %                                  beyond 1e100: out_of_range); the text is read by the
    %                                  rules of section 8.1 (diffkin.internal.parseJson);
    %   diffkin_conformance('--lines') answers every input line, a JSON string whose value is a
    %                                  request's text, with one line {"status", "response"}.
    %
    %   spec/conformance/run octave calls it. The robots are evaluated by the package's M code
    %   (backend 'm'), one configuration at a time; URDF files are read by the compiled file.
    %   Numbers are written with %.17g (diffkin.internal.toJson).

    if strcmp(mode, '--lines')
        while true
            line = fgetl(stdin);
            if ~ischar(line)
                break
            end
            [response, status] = respond(@() lineRequest(line));
            fprintf('%s\n', diffkin.internal.toJson(struct('status', status, 'response', response)));
            fflush(stdout);
        end
        exit(0);
    end
    text = reshape(fread(stdin, Inf, '*char'), 1, []);
    [response, status] = respond(@() text);
    fprintf('%s\n', diffkin.internal.toJson(response));
    fflush(stdout);
    exit(status);
end

function text = lineRequest(line)
    text = diffkin.internal.parseJson(line, 'request line');
    if ~ischar(text)
        diffkin.internal.raise('wrong_type', 'request line: expected a JSON string holding a request');
    end
end

function [response, status] = respond(request)
    % The response to the request text that request() gives, and the exit status.
    try
        response = struct('results', {results(request())});
        status = 0;
    catch err
        code = 'internal';
        if strncmp(err.identifier, 'diffkin:', 8)
            code = err.identifier(9:end);
        end
        response = struct('error', struct('code', code, 'message', err.message));
        status = 1;
    end
end

function out = results(text)
    request = diffkin.internal.parseJson(text, '<stdin>');
    if ~isstruct(request)
        diffkin.internal.raise('wrong_type', '<stdin>: expected a request object');
    end
    unknown = find(~ismember(request.keys, {'model', 'q', 'frames'}), 1);
    if ~isempty(unknown)
        diffkin.internal.raise('unknown_field', sprintf(['<stdin>: unknown field "%s"; expected only ', ...
                                                         'model, q and frames'], ...
                                                        diffkin.internal.printable(request.keys{unknown})));
    end
    fields = {'model', 'q'};
    values = cell(1, 2);
    for k = 1:2
        at = find(strcmp(request.keys, fields{k}), 1);
        if isempty(at)
            diffkin.internal.raise('missing_field', sprintf('<stdin>: %s: required field is missing', fields{k}));
        end
        values{k} = request.values{at};
    end
    robot = diffkin.Robot.fromModel(values{1}, '<stdin> model').withBackend('m');
    qs = values{2};
    if ~iscell(qs)
        diffkin.internal.raise('q_shape', ['<stdin>: q: expected a list of joint-value lists, got ', kind(qs)]);
    end
    for k = 1:numel(qs)
        checkRow(qs{k}, k);
    end
    at = find(strcmp(request.keys, 'frames'), 1);
    hasFrames = ~isempty(at);
    if hasFrames
        frames = framesOf(request.values{at}, robot);
    end
    out = cell(1, numel(qs));
    for k = 1:numel(qs)
        q = jointValues(qs{k}, robot.Dof, k);
        out{k} = struct('T', robot.fk(q), 'J_space', robot.jacobian(q, 'space'), ...
                        'J_body', robot.jacobian(q, 'body'), 'J_hybrid', robot.jacobian(q, 'hybrid'));
        if hasFrames
            out{k}.frames = frameResults(robot, q, frames);
        end
    end
end

function entries = frameResults(robot, q, frames)
    % The pose and the three Jacobians of each frame, from robot.jacobians.
    [J_space, T] = robot.jacobians(q, 'space', 'wv', frames);
    J_body = robot.jacobians(q, 'body', 'wv', frames);
    J_hybrid = robot.jacobians(q, 'hybrid', 'wv', frames);
    entries = cell(1, numel(frames));
    for f = 1:numel(frames)
        entries{f} = struct('T', T(:, :, f), 'J_space', J_space(:, :, f), 'J_body', J_body(:, :, f), ...
                            'J_hybrid', J_hybrid(:, :, f));
    end
end

function frames = framesOf(node, robot)
    % The request's frames as robot.frameOnLink values: each {"link": name or index} with at
    % most one of "point" (3 numbers) and "X" (4x4, rigid).
    if ~iscell(node)
        diffkin.internal.raise('wrong_type', ['<stdin>: frames: expected an array of frame objects, got ', ...
                                              kind(node)]);
    end
    frames = cell(1, numel(node));
    for f = 1:numel(node)
        where = sprintf('<stdin>: frames[%d]', f - 1);
        spec = node{f};
        if ~isstruct(spec)
            diffkin.internal.raise('wrong_type', sprintf('%s: expected a frame object, got %s', where, kind(spec)));
        end
        unknown = find(~ismember(spec.keys, {'link', 'point', 'X'}), 1);
        if ~isempty(unknown)
            diffkin.internal.raise('unknown_field', sprintf('%s: unknown field "%s"; expected only link, point, X', ...
                                                            where, diffkin.internal.printable(spec.keys{unknown})));
        end
        at = find(strcmp(spec.keys, 'link'), 1);
        if isempty(at)
            diffkin.internal.raise('missing_field', sprintf('%s: link: required field is missing', where));
        end
        link = spec.values{at};
        if ~ischar(link) && ~(isnumeric(link) && isscalar(link))
            diffkin.internal.raise('wrong_type', sprintf('%s.link: expected a link name or index, got %s', where, ...
                                                         kind(link)));
        end
        args = {};
        hasPoint = any(strcmp(spec.keys, 'point'));
        hasX = any(strcmp(spec.keys, 'X'));
        if hasPoint && hasX
            diffkin.internal.raise('wrong_type', sprintf('%s: expected at most one of point and X, got both', where));
        end
        if hasPoint
            args = {'Point', numbers(spec.values{strcmp(spec.keys, 'point')}, 3, [where, '.point'])};
        elseif hasX
            rows = spec.values{strcmp(spec.keys, 'X')};
            if ~iscell(rows)
                diffkin.internal.raise('wrong_type', sprintf('%s.X: expected a 4x4 matrix (4 rows), got %s', where, ...
                                                             kind(rows)));
            end
            if numel(rows) ~= 4
                diffkin.internal.raise('wrong_shape', sprintf('%s.X: expected a 4x4 matrix (4 rows), got %d rows', ...
                                                              where, numel(rows)));
            end
            X = zeros(4);
            for r = 1:4
                X(r, :) = numbers(rows{r}, 4, sprintf('%s.X[%d]', where, r - 1));
            end
            args = {'X', X};
        end
        try
            frames{f} = robot.frameOnLink(link, args{:});
        catch err
            if ~strncmp(err.identifier, 'diffkin:', 8)
                rethrow(err);
            end
            error(err.identifier, '%s.%s', where, regexprep(err.message, '^frameOnLink: ', ''));
        end
    end
end

function x = numbers(node, n, where)
    % A JSON array of n finite numbers, as a row.
    if ~iscell(node)
        diffkin.internal.raise('wrong_type', sprintf('%s: expected %d numbers, got %s', where, n, kind(node)));
    end
    if numel(node) ~= n
        diffkin.internal.raise('wrong_shape', sprintf('%s: expected %d numbers, got %d', where, n, numel(node)));
    end
    bad = find(~cellfun(@(v) isnumeric(v) && isscalar(v), node), 1);
    if ~isempty(bad)
        diffkin.internal.raise('wrong_type', sprintf('%s[%d]: expected a number, got %s', where, bad - 1, ...
                                                     kind(node{bad})));
    end
    x = cell2mat(node);
    bad = find(~isfinite(x), 1);
    if ~isempty(bad)
        diffkin.internal.raise('non_finite', sprintf(['%s[%d]: expected a finite number, got one that ', ...
                                                      'overflows a double'], where, bad - 1));
    end
end

function s = kind(node)
    % The JSON type of a parsed value, for messages.
    if isstruct(node)
        s = 'an object';
    elseif iscell(node)
        s = 'an array';
    elseif ischar(node)
        s = sprintf('a string "%s"', diffkin.internal.printable(node));
    elseif islogical(node)
        s = 'a boolean';
    elseif isempty(node)
        s = 'null';
    else
        s = sprintf('a number %.15g', node);
    end
end

function checkRow(node, k)
    % Configuration k of q as JSON gives it: a list (else q_shape) of JSON numbers, each item
    % in turn: a list is q_shape (q nested too deep), true, a string or null wrong_type.
    where = sprintf('<stdin>: q[%d]', k - 1);
    if ~iscell(node)
        diffkin.internal.raise('q_shape', sprintf('%s: expected a list of joint values, got %s', where, kind(node)));
    end
    for j = 1:numel(node)
        x = node{j};
        if iscell(x)
            diffkin.internal.raise('q_shape', sprintf('%s[%d]: expected a number, got a list', where, j - 1));
        end
        if ~isnumeric(x) || ~isscalar(x)
            diffkin.internal.raise('wrong_type', sprintf('%s[%d]: expected a number, got %s', where, j - 1, ...
                                                         kind(x)));
        end
    end
end

function q = jointValues(node, dof, k)
    % Configuration k of q, checked by checkRow: dof finite values within 1e100
    % (spec/CONVENTIONS.md section 8.1).
    where = sprintf('<stdin>: q[%d]', k - 1);
    if numel(node) ~= dof
        diffkin.internal.raise('q_shape', sprintf('%s: expected %d joint values, got %d', where, dof, ...
                                                  numel(node)));
    end
    q = cell2mat(node);
    bad = find(~isfinite(q), 1);
    if ~isempty(bad)
        diffkin.internal.raise('non_finite', sprintf(['%s[%d]: expected a finite joint value, got a ', ...
                                                      'number that overflows a double'], where, bad - 1));
    end
    bad = find(abs(q) > 1e100, 1);
    if ~isempty(bad)
        diffkin.internal.raise('out_of_range', sprintf(['%s[%d]: expected a joint value of magnitude at ', ...
                                                        'most 1e100, got %g'], where, bad - 1, q(bad)));
    end
end
