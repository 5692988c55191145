function s = textArg(x, where)
    % TEXTARG  A char row from a char row or a MATLAB string scalar; where names it in errors.
    %
    %   Errors: diffkin:wrong_type for anything else.

    if isa(x, 'string') && isscalar(x)
        s = char(x);
    elseif ischar(x) && (isrow(x) || isempty(x))
        s = reshape(x, 1, []);
    else
        diffkin.internal.raise('wrong_type', sprintf('%s: expected text, got %s', where, ...
                                                     diffkin.internal.describe(x)));
    end
end
