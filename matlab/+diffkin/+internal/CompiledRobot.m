classdef CompiledRobot < handle
    % COMPILEDROBOT  Keeps a robot registered in the compiled file for as long as it is used.
    %
    %   A diffkin.Robot on the compiled path holds one of these (shared by its copies); when
    %   the last copy is gone the robot is released from diffkin_mex.

    properties (SetAccess = private)
        Id = 0  % the robot's number in diffkin_mex
    end

    methods

        function obj = CompiledRobot(chain)
            obj.Id = diffkin.internal.callMex('register', chain);
        end

        function delete(obj)
            if obj.Id ~= 0 && exist('diffkin_mex', 'file') == 3
                diffkin_mex('release', obj.Id);
            end
        end

    end
end
