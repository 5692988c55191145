function err = expectError(fn, identifier, pattern)
    % EXPECTERROR  Fails unless fn() raises an error with this identifier (and, if given, a
    %   message matching the regular expression pattern); returns the error.

    try
        fn();
    catch err
        if ~strcmp(err.identifier, identifier)
            error('test:identifier', 'expected %s, got %s: %s', identifier, err.identifier, err.message);
        end
        if nargin > 2 && isempty(regexp(err.message, pattern, 'once'))
            error('test:message', 'the message "%s" does not match "%s"', err.message, pattern);
        end
        return
    end
    error('test:noError', 'expected %s, got no error', identifier);
end
