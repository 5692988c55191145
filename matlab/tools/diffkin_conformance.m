function diffkin_conformance(mode)
    % DIFFKIN_CONFORMANCE  The conformance runner of spec/CONVENTIONS.md section 11, in Octave.
    %
    %   diffkin_conformance('')        reads one request {"model": ..., "q": [[...], ...]} on
    %                                  standard input, writes the results (T, J_space, J_body,
    %                                  J_hybrid per configuration, order wv) or
    %                                  {"error": {"code", "message"}} on standard output, and
    %                                  exits with status 0 or 1;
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
        diffkin.internal.raise('q_shape', '<stdin>: q: expected a list of joint-value lists');
    end
    out = cell(1, numel(qs));
    for k = 1:numel(qs)
        q = jointValues(qs{k}, robot.Dof, k);
        out{k} = struct('T', robot.fk(q), 'J_space', robot.jacobian(q, 'space'), ...
                        'J_body', robot.jacobian(q, 'body'), 'J_hybrid', robot.jacobian(q, 'hybrid'));
    end
end

function q = jointValues(node, dof, k)
    where = sprintf('<stdin>: q[%d]', k - 1);
    if ~iscell(node)
        diffkin.internal.raise('q_shape', sprintf('%s: expected a list of %d joint values', where, dof));
    end
    if numel(node) ~= dof
        diffkin.internal.raise('q_shape', sprintf('%s: expected %d joint values, got %d', where, dof, ...
                                                  numel(node)));
    end
    if ~all(cellfun(@(x) isnumeric(x) && isscalar(x), node))
        diffkin.internal.raise('wrong_type', sprintf('%s: expected numbers', where));
    end
    q = cell2mat(node);
    bad = find(~isfinite(q), 1);
    if ~isempty(bad)
        diffkin.internal.raise('non_finite', sprintf(['%s[%d]: expected a finite joint value, got a ', ...
                                                      'number that overflows a double'], where, bad - 1));
    end
end
