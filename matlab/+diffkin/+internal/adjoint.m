function Ad = adjoint(T)
    % ADJOINT  Ad_T = [R 0; [p]R R] of a rigid transform T (not checked; spec/CONVENTIONS.md 2).

    R = T(1:3, 1:3);
    p = T(1:3, 4);
    P = [0, -p(3), p(2); p(3), 0, -p(1); -p(2), p(1), 0];
    Ad = [R, zeros(3); P * R, R];
end
