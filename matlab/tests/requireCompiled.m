function requireCompiled()
    % REQUIRECOMPILED  Skips the calling test (run_tests counts it as skipped) unless the
    %   compiled file can be called.

    if ~diffkin.internal.compiled()
        error('test:skip', 'needs the compiled file diffkin_mex');
    end
end
