function value = testData(relative)
    % TESTDATA  A JSON file of the repository (its path relative to the root), parsed by the
    %   package's reader.

    value = diffkin.internal.parseJson(diffkin.internal.readText(testPath(relative), relative), relative);
end
