function expectTrue(condition, what)
    % EXPECTTRUE  Fails with the message what unless condition is true.

    if ~(isscalar(condition) && condition)
        error('test:false', '%s', what);
    end
end
