classdef Twist
    % TWIST  The halves of a twist and of a Jacobian's rows: V = (omega, v) in order 'wv'.
    %
    %   V(diffkin.Twist.ANGULAR + (1:3)) is omega and V(diffkin.Twist.LINEAR + (1:3)) is v
    %   (spec/CONVENTIONS.md section 2), the same offsets as diffkin::ANGULAR and
    %   diffkin::LINEAR in C++, diffkin.ANGULAR and diffkin.LINEAR in Python, Twist.ANGULAR and
    %   Twist.LINEAR in Java. Order 'vw' swaps the two halves.

    properties (Constant)
        ANGULAR = 0  % offset of omega in order 'wv'
        LINEAR = 3   % offset of v in order 'wv'
    end
end
