function path = testPath(relative)
    % TESTPATH  The absolute path of a file of the repository, given relative to its root.

    root = fileparts(fileparts(fileparts(mfilename('fullpath'))));
    path = fullfile(root, relative);
end
