classdef so3
    % SO3  Rotations: hat, vee, exp and log (spec/CONVENTIONS.md section 2).
    %
    %   W = diffkin.so3.hat(w)      [w], the 3-by-3 skew matrix with hat(w) * x = cross(w, x)
    %   w = diffkin.so3.vee(W)      the 3-by-1 w of a skew matrix (read from its lower triangle)
    %   R = diffkin.so3.exp(w)      the rotation by |w| rad about w / |w| (Rodrigues)
    %   w = diffkin.so3.log(R)      the rotation vector, |w| in [0, pi], exact near 0 and pi
    %
    %   Vectors may be rows or columns; results are columns. Static methods, so that these
    %   names do not shadow Octave's exp and log.

    methods (Static)

        function W = hat(w)
            % HAT  [w]: the 3-by-3 skew matrix with [w] x = w x x.
            %   Errors: diffkin:wrong_type, diffkin:wrong_shape, diffkin:non_finite.
            w = diffkin.so3.vector(w, 'so3.hat: w');
            W = [0, -w(3), w(2); w(3), 0, -w(1); -w(2), w(1), 0];
        end

        function w = vee(W)
            % VEE  vee([w]) = w (3-by-1), read from the lower triangle of W.
            %   Errors: diffkin:wrong_type, diffkin:wrong_shape, diffkin:non_finite.
            W = diffkin.internal.checkMatrix(W, [3, 3], 'so3.vee: W');
            w = [W(3, 2); W(1, 3); W(2, 1)];
        end

        function R = exp(w)
            % EXP  e^[w]: the rotation by |w| rad about w / |w|; a Taylor series below 1e-4.
            %   Errors: diffkin:wrong_type, diffkin:wrong_shape, diffkin:non_finite.
            w = diffkin.so3.vector(w, 'so3.exp: w');
            R = diffkin.so3.expOf(w);
        end

        function w = log(R)
            % LOG  log R: the rotation vector w (3-by-1) with |w| in [0, pi] and exp(w) = R.
            %   Accurate near 0 (a series) and near pi (from the symmetric part of R).
            %   Errors: diffkin:wrong_type, diffkin:wrong_shape, diffkin:non_finite,
            %   diffkin:not_rigid (R not a rotation within 1e-9).
            R = diffkin.internal.checkMatrix(R, [3, 3], 'so3.log: R');
            orthogonality = max(max(abs(R' * R - eye(3))));
            if orthogonality > 1e-9 || det(R) <= 0
                message = ['so3.log: R: expected a rotation (max|R''R - I| <= 1e-9, det R > 0), ', ...
                           'got max|R''R - I| = %.3g, det R = %.15g'];
                diffkin.internal.raise('not_rigid', sprintf(message, orthogonality, det(R)));
            end
            w = diffkin.so3.logOf(R);
        end

    end

    methods (Static, Hidden)

        function R = expOf(w)
            % e^[w] of a checked 3-by-1 w: R = I + a [w] + b [w]^2.
            t2 = w' * w;
            t = sqrt(t2);
            if t < 1e-4
                a = 1 - t2 / 6 + t2 * t2 / 120;
                b = 0.5 - t2 / 24 + t2 * t2 / 720;
            else
                a = sin(t) / t;
                b = 2 * sin(0.5 * t)^2 / t2;  % (1 - cos t) / t^2 without cancellation
            end
            W = [0, -w(3), w(2); w(3), 0, -w(1); -w(2), w(1), 0];
            R = eye(3) + a * W + b * (W * W);
        end

        function w = logOf(R)
            % log R of a checked rotation.
            axisSin = 0.5 * [R(3, 2) - R(2, 3); R(1, 3) - R(3, 1); R(2, 1) - R(1, 2)];  % sin(t) axis
            s = norm(axisSin);
            c = 0.5 * (trace(R) - 1);
            t = atan2(s, c);
            if c > 0  % t < pi/2: t / sin(t), by its series when t is small
                k = t / s;
                if t < 1e-4
                    k = 1 + t^2 / 6 + 7 * t^4 / 360;
                end
                w = k * axisSin;
                return
            end
            % t >= pi/2: (R + R')/2 - cos(t) I = (1 - cos t) axis axis'.
            B = (0.5 * (R + R') - c * eye(3)) / (1 - c);
            [~, k] = max(diag(B));
            axis = B(:, k) / sqrt(B(k, k));
            if axis' * axisSin < 0
                axis = -axis;
            end
            w = t * axis / norm(axis);
        end

        function w = vector(w, where)
            % A real 3-vector as a column.
            if (isnumeric(w) || islogical(w)) && numel(w) == 3
                w = reshape(w, 3, 1);
            end
            w = diffkin.internal.checkMatrix(w, [3, 1], where);
        end

    end
end
