function text = toJson(value)
    % TOJSON  JSON text of a value, numbers with full precision.
    %
    %   text = diffkin.internal.toJson(value)
    %
    %   A scalar struct becomes an object (its fields in order), a cell array an array, a char
    %   row a string, a logical scalar true or false, a numeric scalar a number, and a numeric
    %   matrix a list of its rows (row-major, as spec/CONVENTIONS.md section 1 stores
    %   matrices). Numbers are written with %.17g, which round-trips every double; jsonencode
    %   is not used because it rounds values below 1e-15 to 0. Non-finite numbers are refused:
    %   JSON has no token for them.

    if isstruct(value)
        names = fieldnames(value);
        parts = cell(1, numel(names));
        for k = 1:numel(names)
            parts{k} = [quote(names{k}), ': ', diffkin.internal.toJson(value.(names{k}))];
        end
        text = ['{', strjoin(parts, ', '), '}'];
    elseif iscell(value)
        parts = cellfun(@diffkin.internal.toJson, value, 'UniformOutput', false);
        text = ['[', strjoin(parts, ', '), ']'];
    elseif ischar(value)
        text = quote(value);
    elseif islogical(value) && isscalar(value)
        words = {'false', 'true'};
        text = words{value + 1};
    elseif isnumeric(value) && isscalar(value)
        text = numberText(value);
    elseif isnumeric(value) && ismatrix(value)
        rows = cell(1, size(value, 1));
        for r = 1:size(value, 1)
            rows{r} = ['[', numberText(value(r, :)), ']'];
        end
        text = ['[', strjoin(rows, ', '), ']'];
    else
        diffkin.internal.raise('wrong_type', sprintf('toJson: cannot write a %s of size %s', ...
                                                     class(value), mat2str(size(value))));
    end
end

function text = numberText(x)
    if ~all(isfinite(x))
        diffkin.internal.raise('non_finite', 'toJson: JSON has no token for NaN or infinity');
    end
    text = sprintf('%.17g, ', double(x));
    text = text(1:end - 2);
end

function text = quote(s)
    s = reshape(s, 1, []);
    s = strrep(s, '\', '\\');
    s = strrep(s, '"', '\"');
    s = strrep(s, char(10), '\n');
    s = strrep(s, char(13), '\r');
    s = strrep(s, char(9), '\t');
    control = find(s < 32);
    for k = numel(control):-1:1
        s = [s(1:control(k) - 1), sprintf('\\u%04x', double(s(control(k)))), s(control(k) + 1:end)];
    end
    text = ['"', s, '"'];
end
