function text = readText(path, where)
    % READTEXT  The whole content of a text file (UTF-8), as a char row.
    %
    %   text = diffkin.internal.readText(path, where); where names the file in messages. The
    %   file must be a regular file (after following links) of at most 64 MiB
    %   (spec/CONVENTIONS.md section 8.1): a folder, a FIFO, a device such as /dev/zero or a
    %   larger file is refused before anything is read from it, so that none can block or
    %   read without end. A byte-order mark is kept: the JSON and URDF readers skip it.
    %
    %   Errors: diffkin:io_error when it cannot be read, naming the path and what it is.

    limit = 64 * 1024 * 1024;
    checkRegular(path, where, limit);
    [fid, reason] = fopen(path, 'r', 'n', 'UTF-8');
    if fid < 0
        diffkin.internal.raise('io_error', sprintf('%s: cannot read %s: %s', where, path, reason));
    end
    closer = onCleanup(@() fclose(fid));
    text = reshape(fread(fid, limit + 1, '*char'), 1, []);
    if numel(text) > limit  % the file grew after the check
        tooLarge(path, where, limit);
    end
end

function checkRegular(path, where, limit)
    % Refuses a path that is not a regular file of at most limit bytes, without opening it.
    if isfolder(path)
        diffkin.internal.raise('io_error', sprintf('%s: cannot read %s: it is a folder', where, path));
    end
    if exist('OCTAVE_VERSION', 'builtin')
        [info, status, reason] = stat(path);  % follows links, as fopen does
        if status ~= 0
            diffkin.internal.raise('io_error', sprintf('%s: cannot read %s: %s', where, path, reason));
        end
        if ~S_ISREG(info.mode)
            diffkin.internal.raise('io_error', sprintf('%s: cannot read %s: it is %s, not a regular file', ...
                                                       where, path, kindOf(info.mode)));
        end
        bytes = info.size;
    else
        listing = dir(path);
        if numel(listing) ~= 1
            diffkin.internal.raise('io_error', sprintf('%s: cannot read %s: no such file', where, path));
        end
        if usejava('jvm') && ~java.nio.file.Files.isRegularFile(java.io.File(path).toPath())
            diffkin.internal.raise('io_error', sprintf('%s: cannot read %s: it is not a regular file', ...
                                                       where, path));
        end
        bytes = listing.bytes;
    end
    if bytes > limit
        tooLarge(path, where, limit);
    end
end

function tooLarge(path, where, limit)
    diffkin.internal.raise('io_error', sprintf(['%s: cannot read %s: it is larger than %d MiB, the limit ', ...
                                                'for a model file or a URDF'], where, path, limit / 1048576));
end

function s = kindOf(mode)
    % What a file that is not a regular file is, in words.
    if S_ISFIFO(mode)
        s = 'a FIFO';
    elseif S_ISCHR(mode)
        s = 'a character device';
    elseif S_ISBLK(mode)
        s = 'a block device';
    elseif S_ISSOCK(mode)
        s = 'a socket';
    else
        s = 'a special file';
    end
end
