function s = printable(s)
    % PRINTABLE  Text for an error message: control and non-ASCII characters escaped.
    %
    %   s = diffkin.internal.printable(s) writes each char below 32 or above 126 as \xHH in
    %   Octave (whose char holds the bytes of UTF-8) and as \uHHHH in MATLAB (UTF-16 code
    %   units), so that a message quotes what came without raw bytes (spec/CONVENTIONS.md
    %   section 8.1).

    s = reshape(s, 1, []);
    odd = find(s < 32 | s > 126);
    if isempty(odd)
        return
    end
    parts = num2cell(s);
    format = '\\u%04x';
    if exist('OCTAVE_VERSION', 'builtin')
        format = '\\x%02x';
    end
    for k = odd
        parts{k} = sprintf(format, double(s(k)));
    end
    s = [parts{:}];
end
