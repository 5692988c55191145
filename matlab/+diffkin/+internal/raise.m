function raise(code, message)
    % RAISE  Raises the diffkin error of a code of spec/CONVENTIONS.md section 9.
    %
    %   diffkin.internal.raise(code, message) throws an error whose identifier is
    %   'diffkin:<code>' (for example 'diffkin:not_rigid') and whose message is the given text,
    %   taken as it is (never as a format).

    error(['diffkin:', code], '%s', message);
end
