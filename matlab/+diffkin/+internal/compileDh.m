function spec = compileDh(a, alpha, d, theta, prismatic, convention, base, tool)
    % COMPILEDH  The canonical chain of a DH table (spec/CONVENTIONS.md sections 6.2 and 6.3).
    %
    %   spec = diffkin.internal.compileDh(a, alpha, d, theta, prismatic, convention, base, tool)
    %
    %   a, alpha, d, theta: 1-by-n finite parameters (m, rad), prismatic: 1-by-n logical,
    %   convention: 'standard' or 'modified', base and tool: checked rigid 4-by-4 transforms.
    %   With C_i the link transform of row i (Rz(theta) Tz(d) Tx(a) Rx(alpha), standard, or
    %   Rx(alpha) Tx(a) Rz(theta) Tz(d), modified):
    %       standard: F_1 = base, F_i = C_(i-1), F_(n+1) = C_n tool, L_i = C_i;
    %       modified: F_1 = base C_1, F_i = C_i, F_(n+1) = tool, L_i = I,
    %   so that frames(q) are the DH frames. The caller checks the parameters.

    n = numel(a);
    C = zeros(4, 4, n);
    ct = reshape(cos(theta), 1, 1, n);
    st = reshape(sin(theta), 1, 1, n);
    ca = reshape(cos(alpha), 1, 1, n);
    sa = reshape(sin(alpha), 1, 1, n);
    a = reshape(a, 1, 1, n);
    d = reshape(d, 1, 1, n);
    if strcmp(convention, 'standard')
        C(1, :, :) = [ct, -st .* ca, st .* sa, a .* ct];
        C(2, :, :) = [st, ct .* ca, -ct .* sa, a .* st];
        C(3, 2:4, :) = [sa, ca, d];
    else
        C(1, :, :) = [ct, -st, zeros(1, 1, n), a];
        C(2, :, :) = [st .* ca, ct .* ca, -sa, -d .* sa];
        C(3, :, :) = [st .* sa, ct .* sa, ca, d .* ca];
    end
    C(4, 4, :) = 1;
    F = zeros(4, 4, n + 1);
    if strcmp(convention, 'standard')
        F(:, :, 1) = base;
        F(:, :, 2:n) = C(:, :, 1:n - 1);
        F(:, :, n + 1) = C(:, :, n) * tool;
        L = C;
    else
        F(:, :, 1) = base * C(:, :, 1);
        F(:, :, 2:n) = C(:, :, 2:n);
        F(:, :, n + 1) = tool;
        L = repmat(eye(4), [1, 1, n]);
    end
    types = repmat({'revolute'}, 1, n);
    types(prismatic) = {'prismatic'};
    spec = diffkin.internal.newSpec(F, L, types, zeros(1, n), base, tool);
end
