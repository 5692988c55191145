function varargout = callMex(varargin)
    % CALLMEX  diffkin_mex(varargin{:}), its errors raised as diffkin's (see rethrowMex).

    try
        [varargout{1:nargout}] = diffkin_mex(varargin{:});
    catch err
        diffkin.internal.rethrowMex(err);
    end
end
