function tests = test_hardening
    % TEST_HARDENING  The rules of spec/CONVENTIONS.md section 8.1 for files and JSON text,
    %   joint values beyond 1e100, and the conformance runner's answers to the odd requests of
    %   spec/vectors/requests/odd.json (section 11), in its single and its --lines mode.
    tests = {@filesThatAreNotRegular, @byteOrderMark, @encoding, @surrogateEscapes, @nesting, ...
             @longStrings, @numbers, @escapedMessages, @hugeJointValues, @runnerSingle, @runnerLines};
end

function filesThatAreNotRegular()
    % A folder, a FIFO, a device and a file over 64 MiB are io_error naming the path, refused
    % before a byte is read: neither the FIFO (no writer) nor /dev/zero (no end) may block.
    folder = tempname();
    mkdir(folder);
    cleanup = onCleanup(@() rmdir(folder, 's'));
    expectRefused(folder, 'it is a folder');
    if exist('OCTAVE_VERSION', 'builtin')
        fifo = fullfile(folder, 'arm.json');
        [status, output] = system(sprintf('mkfifo ''%s''', fifo));
        expectTrue(status == 0, ['mkfifo: ', output]);
        % A writer that gives up after 5 s: a reader that opened the FIFO would read "{}" and
        % fail with another code instead of hanging the suite.
        system(sprintf('timeout 5 sh -c ''echo {} > "%s"'' >/dev/null 2>&1 &', fifo));
        expectRefused(fifo, 'it is a FIFO, not a regular file');
        delete(fifo);
        expectRefused('/dev/zero', 'it is a character device, not a regular file');
        link = fullfile(folder, 'zero.json');
        [status, output] = system(sprintf('ln -s /dev/zero ''%s''', link));
        expectTrue(status == 0, ['ln: ', output]);
        expectRefused(link, 'character device');
        delete(link);
        big = fullfile(folder, 'big.json');
        [status, output] = system(sprintf('truncate -s %d ''%s''', 64 * 1024 * 1024 + 1, big));  % sparse
        expectTrue(status == 0, ['truncate: ', output]);
        expectRefused(big, 'larger than 64 MiB');
    end
    % The URDF file a model names is read by the same rules.
    model = fullfile(folder, 'arm.json');
    write(model, '{"urdf": {"path": "/dev/zero"}}');
    started = tic;
    expectError(@() diffkin.Robot.load(model), 'diffkin:io_error', '^.*arm.json: urdf.path: cannot read /dev/zero');
    expectTrue(toc(started) < 5, 'urdf.path /dev/zero is refused at once');
    % A link to a regular file is followed.
    if exist('OCTAVE_VERSION', 'builtin')
        link = fullfile(folder, 'planar.json');
        system(sprintf('ln -s ''%s'' ''%s''', testPath('models/planar2r.json'), link));
        expectTrue(diffkin.Robot.load(link).Dof == 2, 'a link to a model file loads');
    end
end

function expectRefused(path, what)
    started = tic;
    expectError(@() diffkin.Robot.load(path), 'diffkin:io_error', ['^', regexptranslate('escape', path), ...
                                                                   ': cannot read .*', what]);
    expectTrue(toc(started) < 5, sprintf('%s is refused at once, not after %.1f s', path, toc(started)));
end

function byteOrderMark()
    % One leading UTF-8 byte-order mark is skipped, in text and in files; a second is not.
    bom = char([239, 187, 191]);
    if ~exist('OCTAVE_VERSION', 'builtin')
        bom = char(65279);
    end
    text = arm();
    expectClose(diffkin.Robot.fromJson([bom, text]).fk([0.1, 0.2]), diffkin.Robot.fromJson(text).fk([0.1, 0.2]), ...
                0, 'a model after a byte-order mark');
    expectTrue(isequal(diffkin.internal.parseJson([bom, '[1]'], 's'), {1}), 'a value after a byte-order mark');
    expectError(@() diffkin.Robot.fromJson([bom, bom, text], 'src'), 'diffkin:json_syntax', '^src: not well-formed');
    expectError(@() diffkin.internal.parseJson(bom, 'src'), 'diffkin:json_syntax', 'empty');
    expectError(@() diffkin.internal.parseJson(['[1, ', bom, '2]'], 'src'), 'diffkin:json_syntax', 'column 5');
    folder = tempname();
    mkdir(folder);
    cleanup = onCleanup(@() rmdir(folder, 's'));
    file = fullfile(folder, 'arm.json');
    fid = fopen(file, 'w');
    fwrite(fid, [239, 187, 191, double(text)]);
    fclose(fid);
    expectTrue(diffkin.Robot.load(file).Dof == 2, 'a model file that starts with a byte-order mark');
end

function encoding()
    % JSON text whose bytes are not UTF-8 is json_syntax (Octave's char holds the bytes).
    if ~exist('OCTAVE_VERSION', 'builtin')
        error('test:skip', 'Octave only: a MATLAB char holds UTF-16, not bytes');
    end
    bad = {255, [192, 128], [193, 191], [224, 128, 128], [237, 160, 128], [240, 128, 128, 128], ...
           [244, 144, 128, 128], [226, 130], 128, [226, 40, 161], [248, 136, 128, 128, 128]};
    for k = 1:numel(bad)
        text = ['{"name": "a', char(bad{k}), 'b"}'];
        expectError(@() diffkin.internal.parseJson(text, 'src'), 'diffkin:json_syntax', ...
                    '^src: not well-formed JSON at line 1, column 12: the text is not valid UTF-8');
    end
    expectError(@() diffkin.internal.parseJson(['[1] ', char(195)], 'src'), 'diffkin:json_syntax', 'UTF-8');
    % Shortest forms of the first and last code points of each length, and U+10FFFF.
    good = {[194, 128], [223, 191], [224, 160, 128], [237, 159, 191], [238, 128, 128], [239, 191, 191], ...
            [240, 144, 128, 128], [244, 143, 191, 191]};
    for k = 1:numel(good)
        value = diffkin.internal.parseJson(['["', char(good{k}), '"]'], 'src');
        expectTrue(isequal(double(value{1}), good{k}), sprintf('valid UTF-8 %s', mat2str(good{k})));
    end
    robot = diffkin.Robot.fromJson(arm('"name": "\u00e9paule \ud83d\ude00", '));
    expectTrue(isequal(double(robot.JointNames{1}), [195, 169, double('paule '), 240, 159, 152, 128]), ...
               'escapes of a BMP character and of a surrogate pair are UTF-8');
end

function surrogateEscapes()
    % A surrogate escape that is not half of a pair is json_syntax; an escaped backslash
    % before "ud800" is no escape.
    for lone = {'\ud800', '\udc00', '\ud800\u0041', '\udbff x', 'x\ud800', '\ude00\ud83d', '\ud800\ud800'}
        expectError(@() diffkin.internal.parseJson(['{"k": "', lone{1}, '"}'], 'src'), 'diffkin:json_syntax', ...
                    '^src: not well-formed JSON at line 1, column \d+: a lone surrogate escape \\u[dD]');
    end
    expectError(@() diffkin.internal.parseJson('{"k": "ab\udfff"}', 'src'), 'diffkin:json_syntax', ...
                'column 10: a lone surrogate escape \\udfff');
    expectError(@() diffkin.internal.parseJson('{"\ud800": 1}', 'src'), 'diffkin:json_syntax', 'lone surrogate');
    expectTrue(isequal(diffkin.internal.parseJson('["\\ud800"]', 's'), {'\ud800'}), 'an escaped backslash');
end

function nesting()
    % 64 levels of arrays and objects are read; 65 are json_syntax, empty or not, and 100 000
    % are refused without exhausting the recursion.
    value = diffkin.internal.parseJson([repmat('[', 1, 64), repmat(']', 1, 64)], 's');
    for k = 1:63
        value = value{1};
    end
    expectTrue(iscell(value) && isempty(value), '64 levels of arrays');
    value = diffkin.internal.parseJson([repmat('{"a": ', 1, 63), '[1]', repmat('}', 1, 63)], 's');
    expectTrue(isstruct(value), '64 levels of objects and arrays');
    deep = {[repmat('[', 1, 65), repmat(']', 1, 65)], [repmat('[', 1, 65), '1', repmat(']', 1, 65)], ...
            [repmat('{"a": ', 1, 64), '{}', repmat('}', 1, 64)], repmat('[', 1, 100000)};
    for k = 1:numel(deep)
        expectError(@() diffkin.internal.parseJson(deep{k}, 'src'), 'diffkin:json_syntax', ...
                    'column (65|385): arrays and objects nested more than 64 levels deep');
    end
end

function longStrings()
    % Strings of any length and of many escapes are read (the tokenizer once crashed Octave on
    % a string of 10 000 characters).
    for n = [1e4, 1e5]
        name = repmat('a', 1, n);
        robot = diffkin.Robot.fromJson(arm(['"name": "', name, '", ']));
        expectTrue(strcmp(robot.JointNames{1}, name), sprintf('a name of %d characters', n));
        value = diffkin.internal.parseJson(['["', repmat('\n', 1, n), '"]'], 's');
        expectTrue(isequal(value{1}, repmat(char(10), 1, n)), sprintf('%d escapes', n));
    end
end

function numbers()
    % Every JSON spelling of a number is the nearest double: expected values from closed
    % forms (pow2) and from the decimal values themselves.
    cases = {'2', 2; '-0', 0; '1e-2147483649', 0; '-1e-2147483649', 0; '1e-400', 0; ...
             '4.9406564584124654e-324', pow2(-1074); '2.4703282292062328e-324', pow2(-1074); ...
             '2.4703282292062327e-324', 0; '2.2250738585072014e-308', pow2(-1022); ...
             '1.7976931348623157e308', (2 - pow2(-52)) * pow2(1023); ...
             ['0.4', repmat('0', 1, 596), '1'], 0.4; ['0.', repmat('0', 1, 600), '1e601'], 1; ...
             ['1', repmat('0', 1, 300)], 1e300; ['1', repmat('0', 1, 308)], 1e308; ...
             '9007199254740993', pow2(53); '123456789e-5', 1234.56789; '1E+2', 100};
    for k = 1:size(cases, 1)
        value = diffkin.internal.parseJson(['[', cases{k, 1}, ']'], 's');
        expectTrue(isequal(value{1}, cases{k, 2}), sprintf('%s reads as %.17g, got %.17g', ...
                                                           cases{k, 1}(1:min(end, 30)), cases{k, 2}, value{1}));
    end
    robot = diffkin.Robot.fromJson(arm('', '1e-2147483649'));
    reference = diffkin.Robot.fromJson(arm('', '0'));
    expectClose(robot.fk([0.3, 0.4]), reference.fk([0.3, 0.4]), 0, 'an underflowing d is 0');
    for huge = {'1e400', '-1e400', '1e2147483648', '1.8e308', repmat('9', 1, 400), ['-', repmat('1', 1, 5000)]}
        expectError(@() diffkin.Robot.fromJson(arm('', huge{1}), 'src'), 'diffkin:non_finite', ...
                    '^src: dh.joints\[0\].d: expected a finite number');
    end
    for other = {'true', 'null', '"0.1"', '[0.1]', '{}'}
        expectError(@() diffkin.Robot.fromJson(arm('', other{1}), 'src'), 'diffkin:wrong_type', ...
                    '^src: dh.joints\[0\].d: expected a number');
    end
    for field = {'"convention": 2', '"convention": null', '"convention": ["standard"]', '"convention": true'}
        text = strrep(arm(), '"convention": "standard"', field{1});
        expectError(@() diffkin.Robot.fromJson(text, 'src'), 'diffkin:wrong_type', ...
                    '^src: dh.convention: expected a string');
    end
    expectError(@() diffkin.Robot.fromJson(strrep(arm(), '"revolute"', 'null'), 'src'), 'diffkin:wrong_type', ...
                '^src: dh.joints\[0\].type: expected a string, got null');
end

function escapedMessages()
    % Messages quote what came with control and non-ASCII characters escaped, never raw bytes.
    err = expectError(@() diffkin.Robot.fromJson(strrep(arm(), '"standard"', '"st\u00e4ndard\n"'), 'src'), ...
                      'diffkin:unknown_convention');
    expectTrue(all(err.message >= 32 & err.message < 127), ['raw characters in: ', err.message]);
    expectTrue(~isempty(strfind(err.message, 'st\xc3\xa4ndard\x0a')) || ...
               ~isempty(strfind(err.message, 'st\u00e4ndard\u000a')), err.message);
    text = ['{"dh": {"convention": "standard", "joints": [], "', char([195, 169]), '": 1}}'];
    err = expectError(@() diffkin.Robot.fromJson(text, 'src'), 'diffkin:unknown_field');
    expectTrue(all(err.message >= 32 & err.message < 127), ['raw characters in: ', err.message]);
    err = expectError(@() diffkin.internal.parseJson(['{"a": 1', char([226, 130, 172]), '}'], 'src'), ...
                      'diffkin:json_syntax');
    expectTrue(all(err.message >= 32 & err.message < 127), ['raw characters in: ', err.message]);
    err = expectError(@() diffkin.internal.parseJson('{"\u00e9": 1, "\u00e9": 2}', 'src'), 'diffkin:json_syntax', ...
                      'duplicate key');
    expectTrue(all(err.message >= 32 & err.message < 127), ['raw characters in: ', err.message]);
end

function hugeJointValues()
    % A joint value beyond 1e100 in magnitude is out_of_range wherever q is checked: 1e100
    % itself is taken, the next double above it is not. The compiled fk and jacobian take
    % the check and its message from the C++ library.
    robot = diffkin.Robot.fromJson(arm());
    above = 1e100 * (1 + eps);
    expectError(@() robot.withBackend('m').fk([0, above]), 'diffkin:out_of_range', ...
                '^q\(2\) \(joint 2, "joint2"\): expected a joint value of magnitude at most 1e100, got 1e\+100$');
    for backend = testBackends()
        r = robot.withBackend(backend{1});
        T = r.fk([0, -1e100]);
        expectTrue(all(isfinite(T(:))), sprintf('%s: q = 1e100 is taken', backend{1}));
        for q = {[0, above], [-2e100, 0], [0, 0; 0, 1e300]}
            expectError(@() r.fk(q{1}), 'diffkin:out_of_range', '^q');
            for frame = {'space', 'body', 'hybrid'}
                expectError(@() r.jacobian(q{1}, frame{1}), 'diffkin:out_of_range', '^q');
            end
            expectError(@() r.jacobians(q{1}), 'diffkin:out_of_range', '^q\(');
        end
        expectError(@() r.frames([0, 1e300]), 'diffkin:out_of_range', '^q\(2\) \(joint 2, "joint2"\)');
        expectError(@() r.fk([0, 0; Inf, 1e300]), 'diffkin:non_finite', '^q\(2, 1\)');
    end
end

function runnerSingle()
    % Every request of spec/vectors/requests/odd.json on standard input, one process each.
    [octave, runner] = runnerCommand();
    cases = jsonGet(testData('spec/vectors/requests/odd.json'), 'cases');
    folder = tempname();
    mkdir(folder);
    cleanup = onCleanup(@() rmdir(folder, 's'));
    file = fullfile(folder, 'request.json');
    for k = 1:numel(cases)
        write(file, requestText(cases{k}));
        [status, output] = system(sprintf('%s %s < ''%s'' 2>/dev/null', octave, runner(''), file));
        expectAnswer(cases{k}, diffkin.internal.parseJson(output, 'answer'), status);
    end
end

function runnerLines()
    % Every request of spec/vectors/requests/odd.json in one --lines process, each as a JSON
    % string on its line, with the BOM as an escape (as check.py sends it) and as raw bytes.
    [octave, runner] = runnerCommand();
    cases = jsonGet(testData('spec/vectors/requests/odd.json'), 'cases');
    lines = cellfun(@(c) diffkin.internal.toJson(requestText(c)), cases, 'UniformOutput', false);
    lines = strrep(lines, char([239, 187, 191]), '\ufeff');
    lines{end + 1} = diffkin.internal.toJson(requestText(cases{end}));
    folder = tempname();
    mkdir(folder);
    cleanup = onCleanup(@() rmdir(folder, 's'));
    file = fullfile(folder, 'requests.txt');
    write(file, sprintf('%s\n', lines{:}));
    [status, output] = system(sprintf('%s %s < ''%s'' 2>/dev/null', octave, runner('--lines'), file));
    expectTrue(status == 0, sprintf('--lines exits 0, got %d', status));
    answers = strsplit(strtrim(output), char(10));
    expectTrue(numel(answers) == numel(lines), sprintf('%d answers to %d lines', numel(answers), numel(lines)));
    for k = 1:numel(lines)
        answer = diffkin.internal.parseJson(answers{k}, 'answer line');
        expectAnswer(cases{min(k, end)}, jsonGet(answer, 'response'), jsonGet(answer, 'status'));
    end
end

function [octave, runner] = runnerCommand()
    % The shell command of spec/conformance/run octave, without the setup it runs first.
    if ~exist('OCTAVE_VERSION', 'builtin')
        error('test:skip', 'the conformance runner is an Octave program');
    end
    octave = fullfile(OCTAVE_HOME(), 'bin', 'octave-cli');
    paths = sprintf('-p ''%s'' -p ''%s''', testPath('matlab'), testPath('matlab/tools'));
    runner = @(mode) sprintf('--no-history --quiet --no-window-system %s --eval "diffkin_conformance(''%s'')"', ...
                             paths, mode);
end

function text = requestText(c)
    % The raw request text of a case; in Octave its characters are the bytes of UTF-8.
    text = jsonGet(c, 'request');
end

function expectAnswer(c, response, status)
    % The answer to case c: its error code with status 1, or (expected_error null) the results
    % of the same request without its byte-order mark.
    id = jsonGet(c, 'id');
    code = jsonGet(c, 'expected_error');
    if ~isempty(code)
        expectTrue(status == 1 && jsonHas(response, 'error'), sprintf('%s: status %d', id, status));
        got = jsonGet(response, 'error', 'code');
        expectTrue(strcmp(got, code), sprintf('%s: expected %s, got %s: %s', id, code, got, ...
                                              jsonGet(response, 'error', 'message')));
        return
    end
    expectTrue(status == 0 && jsonHas(response, 'results'), sprintf('%s: status %d', id, status));
    request = diffkin.internal.parseJson(requestText(c), id);
    robot = diffkin.Robot.fromModel(jsonGet(request, 'model'), id);
    qs = jsonGet(request, 'q');
    results = jsonGet(response, 'results');
    expectTrue(numel(results) == numel(qs), sprintf('%s: %d results', id, numel(results)));
    for k = 1:numel(qs)
        q = cell2mat(qs{k});
        expectClose(jsonMatrix(jsonGet(results{k}, 'T')), robot.fk(q), 1e-12, [id, ': T']);
        for frame = {'space', 'body', 'hybrid'}
            expectClose(jsonMatrix(jsonGet(results{k}, ['J_', frame{1}])), robot.jacobian(q, frame{1}), 1e-12, ...
                        [id, ': J_', frame{1}]);
        end
    end
end

function text = arm(extra, d)
    % A two-joint standard DH model; extra goes into the first joint's object before "type",
    % d is the text of its d.
    if nargin < 1
        extra = '';
    end
    if nargin < 2
        d = '0.1';
    end
    text = ['{"dh": {"convention": "standard", "joints": [{', extra, '"type": "revolute", "a": 0.5, ', ...
            '"alpha": 0.3, "d": ', d, ', "theta": 0}, {"type": "revolute", "a": 0.4, "alpha": 0, "d": 0, ', ...
            '"theta": 0.2}]}}'];
end

function write(file, text)
    fid = fopen(file, 'w');
    fwrite(fid, double(text));
    fclose(fid);
end
