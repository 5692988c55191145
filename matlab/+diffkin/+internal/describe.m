function text = describe(x)
    % DESCRIBE  What a value is, for error messages: "a 3-by-1 double", "the char 'craig'".

    if ischar(x) && (isrow(x) || isempty(x))
        text = sprintf('the text ''%s''', x);
    elseif isa(x, 'string') && isscalar(x)
        text = sprintf('the string "%s"', char(x));
    else
        dims = strjoin(arrayfun(@(k) sprintf('%d', k), size(x), 'UniformOutput', false), '-by-');
        text = sprintf('a %s %s', dims, class(x));
    end
end
