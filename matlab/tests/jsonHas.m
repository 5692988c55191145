function yes = jsonHas(object, key)
    % JSONHAS  Whether a parsed JSON object has a key.

    yes = isstruct(object) && any(strcmp(object.keys, key));
end
