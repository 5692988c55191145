function rethrowMex(err)
    % RETHROWMEX  Raises an error of diffkin_mex as the M code raises its own: the same
    %   identifier and the message without the "diffkin_mex: " that Octave puts before the
    %   messages of a MEX file.

    message = regexprep(err.message, '^diffkin_mex: ', '');
    if strcmp(message, err.message)
        rethrow(err);
    end
    error(err.identifier, '%s', message);
end
