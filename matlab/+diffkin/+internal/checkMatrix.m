function A = checkMatrix(A, shape, where)
    % CHECKMATRIX  A real numeric array of a given size with finite entries, as double.
    %
    %   A = diffkin.internal.checkMatrix(A, shape, where); shape is [rows, columns], NaN in
    %   either place for any number; where names A in messages.
    %
    %   Errors: diffkin:wrong_type (not real numeric), diffkin:wrong_shape, diffkin:non_finite
    %   (naming the first entry that is NaN or infinite).

    if ~(isnumeric(A) || islogical(A)) || ~isreal(A)
        diffkin.internal.raise('wrong_type', sprintf('%s: expected a real numeric matrix, got %s', ...
                                                     where, diffkin.internal.describe(A)));
    end
    wanted = shape;
    wanted(isnan(wanted)) = 0;
    actual = size(A);
    if numel(actual) > 2 || any(actual(~isnan(shape)) ~= wanted(~isnan(shape)))
        diffkin.internal.raise('wrong_shape', sprintf('%s: expected a %s matrix, got %s', where, ...
                                                      shapeText(shape), sizeText(actual)));
    end
    A = full(double(A));
    bad = find(~isfinite(A), 1);
    if ~isempty(bad)
        [r, c] = ind2sub(size(A), bad);
        diffkin.internal.raise('non_finite', sprintf('%s(%d, %d): expected a finite number, got %g', ...
                                                     where, r, c, A(bad)));
    end
end

function text = shapeText(shape)
    parts = arrayfun(@(k) sprintf('%d', k), shape, 'UniformOutput', false);
    parts(isnan(shape)) = {'any'};
    text = strjoin(parts, '-by-');
end

function text = sizeText(actual)
    text = strjoin(arrayfun(@(k) sprintf('%d', k), actual, 'UniformOutput', false), '-by-');
end
