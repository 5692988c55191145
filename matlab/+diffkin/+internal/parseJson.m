function value = parseJson(text, source)
    % PARSEJSON  Strict JSON (RFC 8259) into values that keep every JSON type apart.
    %
    %   value = diffkin.internal.parseJson(text, source)
    %
    %   An object becomes a scalar struct with fields 'keys' (1-by-K cell of char) and
    %   'values' (1-by-K cell), in the order of the text; an array a 1-by-K cell (cell(1, 0)
    %   when empty); a string a char row; a number a double (an overflowing one, such as 1e999,
    %   is +-Inf, for the model reader to report as non_finite with its field); true and false
    %   logical scalars; null an empty double. A number is the nearest double of its spelling,
    %   any number of digits and any exponent (one below the smallest subnormal is 0). The
    %   built-in jsondecode is not used: it accepts NaN and Infinity tokens and duplicate keys,
    %   renames keys, and cannot tell [1] from 1. The text is read by the rules of
    %   spec/CONVENTIONS.md section 8.1: one leading byte-order mark is skipped; the text must
    %   be valid UTF-8 (in Octave, whose char holds bytes; in MATLAB, UTF-16 without unpaired
    %   surrogates); arrays and objects nest at most 64 deep. Messages quote what came with
    %   control and non-ASCII characters escaped.
    %
    %   Errors: diffkin:json_syntax for text that is not one well-formed JSON value (empty,
    %   truncated, trailing text, NaN or Infinity, a duplicate key, invalid UTF-8, a lone
    %   surrogate escape such as \ud800, nesting deeper than 64), naming source, line and
    %   column.

    if ~ischar(text)
        diffkin.internal.raise('wrong_type', sprintf('%s: expected JSON text, got a %s', ...
                                                     source, class(text)));
    end
    text = reshape(text, 1, []);
    text = withoutByteOrderMark(text);
    invalid = invalidEncoding(text);
    if invalid > 0
        syntaxError(text, source, invalid, sprintf('the text is not valid UTF-8 (%s)', ...
                                                   diffkin.internal.printable(text(invalid))));
    end
    control = find(text < 32 & text ~= 9 & text ~= 10 & text ~= 13, 1);
    if ~isempty(control)
        syntaxError(text, source, control, sprintf('a control character (code %d)', ...
                                                   double(text(control))));
    end
    % Strings as an unrolled loop of possessive runs: PCRE recurses once per repetition of a
    % group, which overflows the stack (a crash) on a string of some 10 000 characters.
    pattern = ['"[^"\\\t\n\r]*+(?:\\(?:["\\/bfnrt]|u[0-9a-fA-F]{4})[^"\\\t\n\r]*+)*+"', ...
               '|-?(?:0|[1-9][0-9]*)(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?', ...
               '|true|false|null|[{}\[\]:,]'];
    [tokens, starts, ends] = regexp(text, pattern, 'match', 'start', 'end');
    covered = zeros(1, numel(text) + 1);
    covered(starts) = 1;
    covered(ends + 1) = covered(ends + 1) - 1;
    covered = cumsum(covered(1:end - 1)) > 0;
    stray = find(~covered & text ~= ' ' & text ~= 9 & text ~= 10 & text ~= 13, 1);
    if ~isempty(stray)
        syntaxError(text, source, stray, strayReason(text, stray));
    end
    if isempty(tokens)
        syntaxError(text, source, numel(text) + 1, 'the text is empty');
    end
    state.text = text;
    state.source = source;
    state.tokens = tokens;
    state.starts = starts;
    state.first = text(starts);
    level = cumsum((state.first == '{' | state.first == '[') - (state.first == '}' | state.first == ']'));
    deep = find(level > 64, 1);
    if ~isempty(deep)  % before the recursive descent, whose depth Octave limits to 256 calls
        syntaxError(text, source, starts(deep), 'arrays and objects nested more than 64 levels deep');
    end
    [value, next] = parseValue(state, 1);
    if next <= numel(tokens)
        syntaxError(text, source, starts(next), 'content after the end of the JSON value');
    end
end

function [value, k] = parseValue(state, k)
    if k > numel(state.tokens)
        syntaxError(state.text, state.source, numel(state.text) + 1, ...
                    'the text ends where a value was expected');
    end
    token = state.tokens{k};
    switch state.first(k)
        case '{'
            [value, k] = parseObject(state, k + 1);
        case '['
            [value, k] = parseArray(state, k + 1);
        case '"'
            value = unquote(state, k);
            k = k + 1;
        case 't'
            value = true;
            k = k + 1;
        case 'f'
            value = false;
            k = k + 1;
        case 'n'
            value = [];
            k = k + 1;
        case {'-', '0', '1', '2', '3', '4', '5', '6', '7', '8', '9'}
            value = number(token);
            k = k + 1;
        otherwise
            syntaxError(state.text, state.source, state.starts(k), ...
                        sprintf('expected a value, got ''%s''', token));
    end
end

function [object, k] = parseObject(state, k)
    keys = {};
    values = {};
    if k <= numel(state.tokens) && state.first(k) == '}'
        object = struct('keys', {keys}, 'values', {values});
        k = k + 1;
        return
    end
    while true
        if k > numel(state.tokens) || state.first(k) ~= '"'
            expected(state, k, 'a string key');
        end
        key = unquote(state, k);
        if any(strcmp(keys, key))
            syntaxError(state.text, state.source, state.starts(k), ...
                        sprintf('duplicate key "%s"', diffkin.internal.printable(key)));
        end
        k = k + 1;
        if k > numel(state.tokens) || state.first(k) ~= ':'
            expected(state, k, ''':'' after the key');
        end
        [value, k] = parseValue(state, k + 1);
        keys{end + 1} = key; %#ok<AGROW> objects are small
        values{end + 1} = value; %#ok<AGROW>
        if k <= numel(state.tokens) && state.first(k) == ','
            k = k + 1;
        elseif k <= numel(state.tokens) && state.first(k) == '}'
            object = struct('keys', {keys}, 'values', {values});
            k = k + 1;
            return
        else
            expected(state, k, ''','' or ''}''');
        end
    end
end

function [array, k] = parseArray(state, k)
    array = cell(1, 0);
    if k <= numel(state.tokens) && state.first(k) == ']'
        k = k + 1;
        return
    end
    while true
        [array{end + 1}, k] = parseValue(state, k);
        if k <= numel(state.tokens) && state.first(k) == ','
            k = k + 1;
        elseif k <= numel(state.tokens) && state.first(k) == ']'
            k = k + 1;
            return
        else
            expected(state, k, ''','' or '']''');
        end
    end
end

function x = number(token)
    x = str2double(token);
    if isnan(x)  % str2double gives NaN (Octave) where a valid JSON number overflows
        x = Inf;
        if token(1) == '-'
            x = -Inf;
        end
    end
end

function s = unquote(state, at)
    % The string of token at, its escapes decoded; a lone surrogate escape is json_syntax.
    s = state.tokens{at}(2:end - 1);
    if ~any(s == '\')
        return
    end
    out = '';
    k = 1;
    while k <= numel(s)
        c = s(k);
        if c ~= '\'
            out(end + 1) = c; %#ok<AGROW>
            k = k + 1;
            continue
        end
        e = s(k + 1);
        k = k + 2;
        switch e
            case 'b'
                out(end + 1) = char(8); %#ok<AGROW>
            case 'f'
                out(end + 1) = char(12); %#ok<AGROW>
            case 'n'
                out(end + 1) = char(10); %#ok<AGROW>
            case 'r'
                out(end + 1) = char(13); %#ok<AGROW>
            case 't'
                out(end + 1) = char(9); %#ok<AGROW>
            case 'u'
                code = hex2dec(s(k:k + 3));
                k = k + 4;
                if code >= 55296 && code <= 56319 && k + 5 <= numel(s) && s(k) == '\' && ...
                        s(k + 1) == 'u'  % a surrogate pair
                    low = hex2dec(s(k + 2:k + 5));
                    if low >= 56320 && low <= 57343
                        code = 65536 + (code - 55296) * 1024 + (low - 56320);
                        k = k + 6;
                    end
                end
                if code >= 55296 && code <= 57343
                    syntaxError(state.text, state.source, state.starts(at) + k - 6, ...
                                sprintf('a lone surrogate escape \\u%s, which is no character', s(k - 4:k - 1)));
                end
                out = [out, codePoint(code)]; %#ok<AGROW>
            otherwise  % " \ /
                out(end + 1) = e; %#ok<AGROW>
        end
    end
    s = out;
end

function c = codePoint(code)
    % The character of a Unicode code point: UTF-8 bytes in Octave, whose char holds bytes;
    % UTF-16 code units in MATLAB.
    if ~exist('OCTAVE_VERSION', 'builtin')
        if code < 65536
            c = char(code);
        else
            code = code - 65536;
            c = char([55296 + floor(code / 1024), 56320 + mod(code, 1024)]);
        end
    elseif code < 128
        c = char(code);
    elseif code < 2048
        c = char([192 + floor(code / 64), 128 + mod(code, 64)]);
    elseif code < 65536
        c = char([224 + floor(code / 4096), 128 + mod(floor(code / 64), 64), 128 + mod(code, 64)]);
    else
        c = char([240 + floor(code / 262144), 128 + mod(floor(code / 4096), 64), ...
                  128 + mod(floor(code / 64), 64), 128 + mod(code, 64)]);
    end
end

function reason = strayReason(text, at)
    rest = text(at:min(end, at + 8));
    if startsWith(rest, 'NaN') || startsWith(rest, 'Infinity') || startsWith(rest, '-Infinity')
        reason = sprintf('%s is not a JSON number', strtok(rest, ' ,]}'));
    elseif text(at) == '"'
        reason = 'a string that is not closed, or holds a raw tab or newline or a bad escape';
    else
        reason = sprintf('unexpected character ''%s''', diffkin.internal.printable(text(at)));
    end
end

function text = withoutByteOrderMark(text)
    % The text without one leading byte-order mark: its UTF-8 bytes in Octave, U+FEFF in MATLAB.
    if exist('OCTAVE_VERSION', 'builtin')
        if numel(text) >= 3 && isequal(double(text(1:3)), [239, 187, 191])
            text = text(4:end);
        end
    elseif ~isempty(text) && double(text(1)) == 65279
        text = text(2:end);
    end
end

function at = invalidEncoding(text)
    % The index of the first char that breaks the encoding, 0 if none. In Octave the chars are
    % bytes, which must be UTF-8 (RFC 3629: shortest forms, no surrogates, at most U+10FFFF);
    % in MATLAB UTF-16 code units, whose surrogates must pair.
    b = double(text);
    at = 0;
    if all(b < 128)
        return
    end
    n = numel(b);
    if ~exist('OCTAVE_VERSION', 'builtin')
        high = b >= 55296 & b <= 56319;
        low = b >= 56320 & b <= 57343;
        paired = [high(1:end - 1) & low(2:end), false];
        wrong = (high & ~paired) | (low & ~[false, paired(1:end - 1)]);
    else
        % tail: how many continuation bytes (128 .. 191) each lead byte needs; a lead is wrong
        % unless they follow it, a continuation byte unless a lead claims it.
        continuation = [b >= 128 & b < 192, false(1, 3)];
        tail = zeros(1, n);
        tail(b >= 194 & b < 224) = 1;
        tail(b >= 224 & b < 240) = 2;
        tail(b >= 240 & b < 245) = 3;
        claimed = false(1, n + 3);
        wrong = b >= 128 & ~continuation(1:n) & tail == 0;
        for j = 1:3
            owner = find(tail >= j);
            claimed(owner + j) = true;
            wrong(owner(~continuation(owner + j))) = true;
        end
        next = [b(2:end), 0];  % the second byte bounds overlong forms, surrogates and U+10FFFF
        wrong = wrong | (continuation(1:n) & ~claimed(1:n)) | (b == 224 & next < 160) | ...
                (b == 237 & next >= 160) | (b == 240 & next < 144) | (b == 244 & next >= 144);
    end
    first = find(wrong, 1);
    if ~isempty(first)
        at = first;
    end
end

function expected(state, k, what)
    if k > numel(state.tokens)
        syntaxError(state.text, state.source, numel(state.text) + 1, ...
                    sprintf('the text ends where %s was expected', what));
    end
    syntaxError(state.text, state.source, state.starts(k), ...
                sprintf('expected %s, got ''%s''', what, diffkin.internal.printable(state.tokens{k})));
end

function syntaxError(text, source, at, reason)
    breaks = find(text(1:at - 1) == char(10));
    line = numel(breaks) + 1;
    column = at;
    if ~isempty(breaks)
        column = at - breaks(end);
    end
    diffkin.internal.raise('json_syntax', sprintf('%s: not well-formed JSON at line %d, column %d: %s', ...
                                                  source, line, column, reason));
end
