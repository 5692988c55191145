function expectClose(actual, expected, tolerance, what)
    % EXPECTCLOSE  Fails unless actual and expected have one size and every entry is within
    %   tolerance (absolute) of the other; what names the comparison in the message.

    if ~isequal(size(actual), size(expected))
        error('test:size', '%s: expected size %s, got %s', what, mat2str(size(expected)), ...
              mat2str(size(actual)));
    end
    difference = max(abs(actual(:) - expected(:)));
    if isempty(difference)
        return
    end
    if ~(difference <= tolerance)  % NaN fails
        error('test:value', '%s: differs by %.3g (tolerance %.3g)', what, difference, tolerance);
    end
end
