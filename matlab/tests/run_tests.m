function failed = run_tests(varargin)
    % RUN_TESTS  Runs the MATLAB/Octave package's tests and prints 'N passed, N failed'.
    %
    %   failed = run_tests() runs every test of the test_*.m files beside this one;
    %   run_tests('test_json', ...) runs those files only. Each file is a function that returns
    %   a cell array of handles to its local test functions; a test passes when it returns,
    %   and fails with the error it raises. Plain functions and handles, so that the same
    %   files run in GNU Octave and in MATLAB. From a shell (make test-octave):
    %       octave-cli --no-history -p matlab -p matlab/tests --eval "exit(run_tests() > 0)"

    here = fileparts(mfilename('fullpath'));
    files = varargin;
    if isempty(files)
        listing = dir(fullfile(here, 'test_*.m'));
        files = cellfun(@(f) f(1:end - 2), sort({listing.name}), 'UniformOutput', false);
    end
    passed = 0;
    failed = 0;
    skipped = 0;
    started = tic;
    for f = files
        tests = feval(f{1});
        for k = 1:numel(tests)
            name = sprintf('%s/%s', f{1}, func2str(tests{k}));
            try
                tests{k}();
                passed = passed + 1;
            catch err
                if strcmp(err.identifier, 'test:skip')
                    skipped = skipped + 1;
                    continue
                end
                failed = failed + 1;
                fprintf('FAIL %s: %s [%s]\n', name, err.message, err.identifier);
                if ~isempty(err.stack)
                    fprintf('     at %s line %d\n', err.stack(1).name, err.stack(1).line);
                end
            end
        end
    end
    backend = 'with the compiled file';
    if ~diffkin.internal.compiled()
        backend = 'in M alone';
    end
    fprintf('octave tests %s, %.0f s\n', backend, toc(started));
    fprintf('octave: %d passed, %d failed, %d skipped\n', passed, failed, skipped);
end
