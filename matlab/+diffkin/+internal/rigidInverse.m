function T_inv = rigidInverse(T)
    % RIGIDINVERSE  T^-1 = [R' -R'p; 0 0 0 1] of a rigid transform T (not checked).

    R = T(1:3, 1:3);
    T_inv = [R', -R' * T(1:3, 4); 0, 0, 0, 1];
end
