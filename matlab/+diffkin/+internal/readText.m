function text = readText(path, where)
    % READTEXT  The whole content of a text file (UTF-8), as a char row.
    %
    %   text = diffkin.internal.readText(path, where); where names the file in messages.
    %
    %   Errors: diffkin:io_error when it cannot be read.

    if isfolder(path)
        diffkin.internal.raise('io_error', sprintf('%s: cannot read %s: it is a folder', where, path));
    end
    [fid, reason] = fopen(path, 'r', 'n', 'UTF-8');
    if fid < 0
        diffkin.internal.raise('io_error', sprintf('%s: cannot read %s: %s', where, path, reason));
    end
    closer = onCleanup(@() fclose(fid));
    text = reshape(fread(fid, Inf, '*char'), 1, []);
end
