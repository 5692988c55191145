function M = jsonMatrix(rows)
    % JSONMATRIX  A parsed JSON list of rows of numbers as a matrix (a list of numbers: a row).

    if isempty(rows)
        M = zeros(0, 0);
    elseif iscell(rows{1})
        M = cell2mat(cellfun(@(r) cell2mat(r), rows', 'UniformOutput', false));
    else
        M = cell2mat(rows);
    end
end
