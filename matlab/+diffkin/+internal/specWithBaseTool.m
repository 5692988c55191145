function spec = specWithBaseTool(spec, base, tool)
    % SPECWITHBASETOOL  The description between a further base and tool: T'(q) = base T(q) tool.
    %
    %   base and tool are checked rigid transforms; F_1 becomes base F_1 and F_(n+1) becomes
    %   F_(n+1) tool, so the link frames move with the base (spec/CONVENTIONS.md section 6).

    spec.F(:, :, 1) = base * spec.F(:, :, 1);
    spec.F(:, :, end) = spec.F(:, :, end) * tool;
    spec.base = base * spec.base;
    spec.tool = spec.tool * tool;
end
