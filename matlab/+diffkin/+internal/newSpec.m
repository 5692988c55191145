function spec = newSpec(F, L, types, pitch, base, tool)
    % NEWSPEC  The description of a robot that diffkin.Robot is made from.
    %
    %   spec = diffkin.internal.newSpec(F, L, types, pitch, base, tool): the canonical chain
    %   T(q) = F_1 J_1(q_1) ... F_n J_n(q_n) F_(n+1) of spec/CONVENTIONS.md section 6.3 (F:
    %   4-by-4-by-(n+1)), the link frames' offsets L_i (4-by-4-by-n, section 6.6), each joint's
    %   type ('revolute', 'prismatic' or 'screw') and pitch (m/rad), and the base and tool
    %   transforms, with default joint information: names joint1, joint2, ..., no limits, no
    %   followers and no off-chain leaders (section 6.5), and the link names of DH and PoE
    %   robots, base, link1, ..., without named frames (section 6.7): linkNames (1-by-(n+1)
    %   cell) and namedFrames (a 1-by-0 struct array with the fields name, link and
    %   T_link_frame).
    %
    %   Everything but offChain is indexed by chain joint i = 1 .. n: joints(i) holds name,
    %   lower, upper (rad or m), leader (0 for an independent joint, i' for a follower of
    %   chain joint i', n + j for a follower of offChain(j)), multiplier and offset; offChain
    %   (1-by-m: name, type 'revolute' or 'prismatic', lower, upper) lists the off-chain
    %   leaders in the order of their joint variables (diffkin.internal.applyJointInfo).

    n = numel(types);
    names = mat2cell(sprintf('joint%d', 1:n), 1, 6 + floor(log10((1:n) + 0.5)));  % 'joint', digits
    spec.F = F;
    spec.L = L;
    spec.types = types;
    spec.pitch = pitch;
    spec.base = base;
    spec.tool = tool;
    spec.name = '';
    spec.linkNames = [{'base'}, mat2cell(sprintf('link%d', 1:n), 1, 5 + floor(log10((1:n) + 0.5)))];
    spec.namedFrames = struct('name', cell(1, 0), 'link', [], 'T_link_frame', []);
    spec.joints = struct('name', names, 'lower', -Inf, 'upper', Inf, 'leader', 0, ...
                         'multiplier', 1, 'offset', 0);
    spec.offChain = struct('name', cell(1, 0), 'type', '', 'lower', [], 'upper', []);
end
