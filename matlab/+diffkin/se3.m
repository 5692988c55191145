classdef se3
    % SE3  Rigid motions and twists V = (omega, v) (spec/CONVENTIONS.md section 2).
    %
    %   X = diffkin.se3.hat(V)        [V] = [[omega] v; 0 0], 4-by-4
    %   V = diffkin.se3.vee(X)        the 6-by-1 twist of [V]
    %   T = diffkin.se3.exp(V)        e^[V] for any twist (|omega| need not be 1)
    %   V = diffkin.se3.log(T)        the twist with |omega| in [0, pi] and exp(V) = T
    %   Ad = diffkin.se3.adjoint(T)   [R 0; [p]R R], 6-by-6: V_a = Ad_(T_a_b) V_b
    %   T_inv = diffkin.se3.inverse(T)   [R' -R'p; 0 0 0 1]

    methods (Static)

        function X = hat(V)
            % HAT  [V] = [[omega] v; 0 0 0 0] for V = (omega, v).
            %   Errors: diffkin:wrong_type, diffkin:wrong_shape, diffkin:non_finite.
            V = diffkin.se3.twist(V, 'se3.hat: V');
            X = [diffkin.so3.hat(V(1:3)), V(4:6); 0, 0, 0, 0];
        end

        function V = vee(X)
            % VEE  vee([V]) = V, 6-by-1, in order (omega, v).
            %   Errors: diffkin:wrong_type, diffkin:wrong_shape, diffkin:non_finite.
            X = diffkin.internal.checkMatrix(X, [4, 4], 'se3.vee: X');
            V = [X(3, 2); X(1, 3); X(2, 1); X(1:3, 4)];
        end

        function T = exp(V)
            % EXP  e^[V] for any twist V = (omega, v), |omega| not necessarily 1 (lesson
            %   erratum 4): R = e^[omega], p = (I + b [omega] + c [omega]^2) v with
            %   b = (1 - cos t) / t^2, c = (t - sin t) / t^3, t = |omega| (series below 1e-2).
            %   Errors: diffkin:wrong_type, diffkin:wrong_shape, diffkin:non_finite.
            V = diffkin.se3.twist(V, 'se3.exp: V');
            T = diffkin.se3.expOf(V);
        end

        function V = log(T)
            % LOG  log T: the twist V (6-by-1) with |omega| in [0, pi] and exp(V) = T.
            %   Errors: diffkin:wrong_type, diffkin:wrong_shape, diffkin:non_finite,
            %   diffkin:not_rigid (T not a rigid transform within 1e-9).
            T = diffkin.internal.checkRigid(T, 'se3.log: T');
            V = diffkin.se3.logOf(T);
        end

        function Ad = adjoint(T)
            % ADJOINT  Ad_T = [R 0; [p]R R] (6-by-6), so that V_a = Ad_(T_a_b) V_b.
            %   Errors: diffkin:wrong_type, diffkin:wrong_shape, diffkin:non_finite,
            %   diffkin:not_rigid.
            Ad = diffkin.internal.adjoint(diffkin.internal.checkRigid(T, 'se3.adjoint: T'));
        end

        function T_inv = inverse(T)
            % INVERSE  T^-1 = [R' -R'p; 0 0 0 1] of a rigid transform.
            %   Errors: diffkin:wrong_type, diffkin:wrong_shape, diffkin:non_finite,
            %   diffkin:not_rigid.
            T_inv = diffkin.internal.rigidInverse(diffkin.internal.checkRigid(T, 'se3.inverse: T'));
        end

    end

    methods (Static, Hidden)

        function T = expOf(V)
            % e^[V] of a checked 6-by-1 twist.
            w = V(1:3);
            t2 = w' * w;
            t = sqrt(t2);
            if t < 1e-2
                b = 0.5 - t2 / 24 + t2^2 / 720 - t2^3 / 40320;
                c = 1 / 6 - t2 / 120 + t2^2 / 5040 - t2^3 / 362880;
            else
                b = 2 * sin(0.5 * t)^2 / t2;
                c = (t - sin(t)) / (t2 * t);
            end
            W = [0, -w(3), w(2); w(3), 0, -w(1); -w(2), w(1), 0];
            T = [diffkin.so3.expOf(w), (eye(3) + b * W + c * (W * W)) * V(4:6); 0, 0, 0, 1];
        end

        function V = logOf(T)
            % log T of a checked rigid transform: v = (I - [w]/2 + k [w]^2) p with
            % k = (1 - (t/2) cot(t/2)) / t^2, by its series below 1e-2 where it cancels.
            w = diffkin.so3.logOf(T(1:3, 1:3));
            t2 = w' * w;
            t = sqrt(t2);
            if t < 1e-2
                k = 1 / 12 + t2 / 720 + t2^2 / 30240 + t2^3 / 1209600;
            else
                k = (1 - 0.5 * t / tan(0.5 * t)) / t2;
            end
            W = [0, -w(3), w(2); w(3), 0, -w(1); -w(2), w(1), 0];
            V = [w; (eye(3) - 0.5 * W + k * (W * W)) * T(1:3, 4)];
        end

        function V = twist(V, where)
            % A real 6-vector as a column.
            if (isnumeric(V) || islogical(V)) && numel(V) == 6
                V = reshape(V, 6, 1);
            end
            V = diffkin.internal.checkMatrix(V, [6, 1], where);
        end

    end
end
