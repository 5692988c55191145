function tests = test_package
    % TEST_PACKAGE  The package's files: none shares a name with a function of the language
    %   (package functions that do make Octave print warnings that cannot be silenced), no
    %   private/ folder (Octave 7 does not take one in a package), and the help text of the
    %   public calls says what they raise.
    tests = {@namesShadowNothing, @noPrivateFolders, @publicCallsNameTheirErrors};
end

function namesShadowNothing()
    root = fileparts(fileparts(mfilename('fullpath')));
    files = [dir(fullfile(root, '+diffkin', '*.m')); dir(fullfile(root, '+diffkin', '+internal', '*.m'))
             dir(fullfile(root, '+diffkin', '+chain', '*.m')); dir(fullfile(root, 'tests', '*.m'))
             dir(fullfile(root, 'tools', '*.m'))];
    expectTrue(numel(files) > 40, 'the package files');
    for k = 1:numel(files)
        name = files(k).name(1:end - 2);
        where = which(name);
        expectTrue(isempty(where) || strncmp(where, root, numel(root)), ...
                   sprintf('%s shares its name with %s', name, where));
        expectTrue(~any(exist(name) == [5, 6]), sprintf('%s is a built-in name', name)); %#ok<EXIST>
    end
end

function noPrivateFolders()
    root = fileparts(fileparts(mfilename('fullpath')));
    expectTrue(~isfolder(fullfile(root, '+diffkin', 'private')), 'no +diffkin/private');
end

function publicCallsNameTheirErrors()
    for name = {'diffkin.Robot.fromDh', 'diffkin.Robot.fromPoe', 'diffkin.Robot.load', ...
                'diffkin.Robot.fromJson', 'diffkin.Robot.fromUrdf', 'diffkin.chain.jacobian', ...
                'diffkin.analysis.manipulability'}
        text = help(name{1});
        expectTrue(~isempty(strfind(text, 'Errors: diffkin:')), [name{1}, ' names its errors']); %#ok<STREMP>
    end
end
