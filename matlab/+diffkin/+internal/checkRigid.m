function T = checkRigid(T, where)
    % CHECKRIGID  A 4-by-4 rigid transform, or the error that says why it is not one.
    %
    %   T = diffkin.internal.checkRigid(T, where) returns T as a double matrix when it is a
    %   real 4-by-4 matrix of finite numbers with max|R'R - I| <= 1e-9, det R > 0 and last row
    %   0 0 0 1 within 1e-9 (spec/CONVENTIONS.md section 1). where names it in messages
    %   ('poe.M', 'Robot.fromDh: Base').
    %
    %   Errors: diffkin:wrong_type, diffkin:wrong_shape, diffkin:non_finite, diffkin:not_rigid.

    T = diffkin.internal.checkMatrix(T, [4, 4], where);
    R = T(1:3, 1:3);
    orthogonality = max(max(abs(R' * R - eye(3))));
    lastRow = max(abs(T(4, :) - [0, 0, 0, 1]));
    if orthogonality > 1e-9 || det(R) <= 0 || lastRow > 1e-9
        message = ['%s: expected a rigid transform (max|R''R - I| <= 1e-9, det R > 0, last row ', ...
                   '0 0 0 1), got max|R''R - I| = %.3g, det R = %.15g, last row deviation = %.3g'];
        diffkin.internal.raise('not_rigid', sprintf(message, where, orthogonality, det(R), lastRow));
    end
end
