function spec = compilePoe(screws, M, form, base, tool, labels)
    % COMPILEPOE  The canonical chain of a product of exponentials (spec/CONVENTIONS.md 6.1, 6.3).
    %
    %   spec = diffkin.internal.compilePoe(screws, M, form, base, tool, labels)
    %
    %   screws: n-by-6 finite rows (omega, v), in the base frame at home ('space') or in the
    %   end-effector frame at home ('body'); M, base, tool: checked rigid transforms; labels:
    %   what messages call each screw ('poe.screws[0]', 'fromPoe: screws(1, :)'). Each screw is classified by
    %   section 5 and never normalised. Joint i's frame G_i = base H_i has z along the axis and
    %   its origin at the axis point nearest the base origin (the origin itself for a prismatic
    %   joint), x from the base axis least along z; F_1 = G_1, F_i = G_(i-1)^-1 G_i,
    %   F_(n+1) = G_n^-1 base M tool, and L_i = I: frames(q) are these joint frames.
    %
    %   Errors: diffkin:bad_screw_axis, diffkin:bad_prismatic_axis, naming the screw.

    n = size(screws, 1);
    types = cell(1, n);
    pitch = zeros(1, n);
    F = zeros(4, 4, n + 1);
    G_prev_inv = eye(4);
    Ad_M = diffkin.internal.adjoint(M);
    for i = 1:n
        S = screws(i, :)';
        types{i} = classify(S, labels{i});
        if strcmp(form, 'body')
            S = Ad_M * S;
        end
        [H, pitch(i)] = axisFrame(S, types{i});
        G = base * H;
        F(:, :, i) = G_prev_inv * G;
        G_prev_inv = diffkin.internal.rigidInverse(G);
    end
    F(:, :, n + 1) = G_prev_inv * base * M * tool;
    spec = diffkin.internal.newSpec(F, repmat(eye(4), [1, 1, n]), types, pitch, base, tool);
end

function type = classify(S, at)
    % The joint type of a screw (spec/CONVENTIONS.md section 5; tolerances of section 1).
    w = norm(S(1:3));
    v = norm(S(4:6));
    if w <= 1e-12
        if abs(v - 1) > 1e-9
            message = sprintf('%s: omega = 0, so expected a unit v (|v| = 1), got |v| = %.15g', at, v);
            diffkin.internal.raise('bad_prismatic_axis', message);
        end
        type = 'prismatic';
    elseif abs(w - 1) > 1e-9
        message = ['%s: expected |omega| = 1 (revolute or screw) or 0 (prismatic), got |omega| = ', ...
                   '%.15g; normalise the screw and scale its joint variable instead (diffkin never ', ...
                   'normalises a screw)'];
        diffkin.internal.raise('bad_screw_axis', sprintf(message, at, w));
    elseif abs(S(1:3)' * S(4:6)) <= 1e-12
        type = 'revolute';
    else
        type = 'screw';
    end
end

function [H, h] = axisFrame(S, type)
    w = S(1:3);
    v = S(4:6);
    if strcmp(type, 'prismatic')
        z = v / norm(v);
        r = zeros(3, 1);
        h = 0;
    else
        w2 = w' * w;
        z = w / sqrt(w2);
        r = cross(w, v) / w2;
        h = (w' * v) / w2;
        if strcmp(type, 'revolute')
            h = 0;
        end
    end
    [~, k] = min(abs(z));  % the base axis least along z, the first of equals
    x = zeros(3, 1);
    x(k) = 1;
    x = x - (x' * z) * z;
    x = x / norm(x);
    H = [x, cross(z, x), z, r; 0, 0, 0, 1];
end
