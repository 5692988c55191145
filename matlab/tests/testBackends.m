function backends = testBackends()
    % TESTBACKENDS  The backends to test: 'm' and, where the compiled file can be called,
    %   'compiled' (not with DIFFKIN_NO_COMPILED set: the pure-M pass of make test-octave).

    backends = {'m'};
    if diffkin.internal.compiled()
        backends{end + 1} = 'compiled';
    end
end
