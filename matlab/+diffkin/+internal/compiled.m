function available = compiled()
    % COMPILED  Whether the compiled file diffkin_mex (URDF reader and fast path) can be called.
    %
    %   available = diffkin.internal.compiled() looks for diffkin_mex on the path and, where it
    %   is not, in build/octave of the repository that holds this package (where
    %   scripts/setup octave builds it), which it then adds to the path. With the environment
    %   variable DIFFKIN_NO_COMPILED set (to anything), it answers false: everything runs in M
    %   code, and URDF cannot be read. The answer is kept until the next "clear functions".

    persistent known
    if isempty(known) && ~isempty(getenv('DIFFKIN_NO_COMPILED'))
        known = false;
    end
    if isempty(known)
        known = exist('diffkin_mex', 'file') == 3;
        if ~known
            here = fileparts(mfilename('fullpath'));  % matlab/+diffkin/+internal
            folder = fullfile(fileparts(fileparts(fileparts(here))), 'build', 'octave');
            if ~isempty(dir(fullfile(folder, 'diffkin_mex.mex*')))
                addpath(folder);
                known = exist('diffkin_mex', 'file') == 3;
            end
        end
    end
    available = known;
end
