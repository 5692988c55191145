function value = jsonGet(object, varargin)
    % JSONGET  A value inside parsed JSON by keys and 1-based array indices:
    %   jsonGet(data, 'groups', 2, 'model'). Fails for a missing key.

    value = object;
    for k = 1:numel(varargin)
        key = varargin{k};
        if ischar(key)
            at = find(strcmp(value.keys, key), 1);
            if isempty(at)
                error('test:missingKey', 'no key "%s"', key);
            end
            value = value.values{at};
        else
            value = value{key};
        end
    end
end
