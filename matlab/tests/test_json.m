function tests = test_json
    % TEST_JSON  The strict JSON reader and the full-precision writer.
    tests = {@typesStayApart, @strictness, @escapes, @numbersRoundTrip, @positions};
end

function typesStayApart()
    v = diffkin.internal.parseJson('{"a": [1], "b": 1, "c": null, "d": "", "e": {}, "f": [], "g": true}', 't');
    expectTrue(isequal(v.keys, {'a', 'b', 'c', 'd', 'e', 'f', 'g'}), 'keys in order');
    expectTrue(iscell(v.values{1}) && isequal(v.values{1}, {1}), '[1] is an array');
    expectTrue(isnumeric(v.values{2}) && v.values{2} == 1, '1 is a number');
    expectTrue(isnumeric(v.values{3}) && isempty(v.values{3}), 'null');
    expectTrue(ischar(v.values{4}) && isempty(v.values{4}), 'an empty string');
    expectTrue(isstruct(v.values{5}) && isempty(v.values{5}.keys), 'an empty object');
    expectTrue(iscell(v.values{6}) && isempty(v.values{6}), 'an empty array');
    expectTrue(islogical(v.values{7}) && v.values{7}, 'true');
    k = diffkin.internal.parseJson('{"not a name": 1, "2x": 2}', 't');
    expectTrue(isequal(k.keys, {'not a name', '2x'}), 'keys that are no MATLAB names are kept');
end

function strictness()
    bad = {'', '  ', '{"a": 1', '{"a": 1} 2', '{"a": NaN}', '{"a": Infinity}', '{"a": -Infinity}', ...
           '{"a": 01}', '{"a": 1.}', '{"a": .5}', '{"a": tru}', '{"a": "x}', '{"a": 1,}', '[1,,2]', ...
           '{"a": 1, "a": 2}', '{a: 1}', '{"a": ''x''}', ['{"a": "', char(9), '"}'], '{"a": "\x"}', ...
           [repmat('[', 1, 80), repmat(']', 1, 80)]};
    for k = 1:numel(bad)
        expectError(@() diffkin.internal.parseJson(bad{k}, 'src'), 'diffkin:json_syntax', '^src: not well-formed JSON');
    end
    expectError(@() diffkin.internal.parseJson('{"a": NaN}', 'src'), 'diffkin:json_syntax', 'NaN is not a JSON number');
    expectError(@() diffkin.internal.parseJson('[1] [2]', 'src'), 'diffkin:json_syntax', 'content after the end');
    expectError(@() diffkin.internal.parseJson('{"a": 1, "a": 2}', 'src'), 'diffkin:json_syntax', 'duplicate key "a"');
    v = diffkin.internal.parseJson('[1e999, -1e999, 1e-999]', 'src');
    expectTrue(isequal(v, {Inf, -Inf, 0}), 'overflow is infinite (reported as non_finite by the reader), underflow 0');
end

function escapes()
    v = diffkin.internal.parseJson('"a\"b\\c\/d\n\t\u0041\u00e9\ud83d\ude00"', 't');
    if exist('OCTAVE_VERSION', 'builtin')
        expected = ['a"b\c/d', char(10), char(9), 'A', char([195 169]), char([240 159 152 128])];  % UTF-8
    else
        expected = ['a"b\c/d', char(10), char(9), 'A', char(233), char([55357 56832])];  % UTF-16
    end
    expectTrue(isequal(v, expected), 'escapes, a two-byte and a surrogate pair');
    text = diffkin.internal.toJson(struct('s', sprintf('q"\\\n%s', char(1))));
    expectTrue(strcmp(text, '{"s": "q\"\\\n\u0001"}'), ['written escapes: ', text]);
    back = diffkin.internal.parseJson(text, 't');
    expectTrue(isequal(back.values{1}, sprintf('q"\\\n%s', char(1))), 'round trip');
end

function numbersRoundTrip()
    % %.17g writes every double so that reading it back gives the same bits; jsonencode would
    % round 1e-17 to 0.
    rng(23);
    x = [randn(1, 200) .* 10.^randi([-300, 300], 1, 200), 1e-17, -0, 2^-1074, realmax];
    back = diffkin.internal.parseJson(diffkin.internal.toJson(x), 't');
    expectTrue(isequal(cell2mat(back{1}), x), 'every double read back exactly');
    expectTrue(strcmp(diffkin.internal.toJson([1 2; 3 4]), '[[1, 2], [3, 4]]'), 'matrices as rows');
    expectError(@() diffkin.internal.toJson(NaN), 'diffkin:non_finite');
end

function positions()
    expectError(@() diffkin.internal.parseJson(sprintf('{\n  "a": [1,\n  2,, 3]}'), 'f.json'), ...
                'diffkin:json_syntax', 'f.json: not well-formed JSON at line 3, column 5');
end
