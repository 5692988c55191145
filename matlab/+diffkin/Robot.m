classdef Robot
    % ROBOT  A serial manipulator: forward kinematics and the space, body and hybrid Jacobians.
    %
    %   A robot is T(q) = Base * T_chain(q) * Tool, compiled from DH rows, PoE screws, a model
    %   file or a URDF into the canonical chain of spec/CONVENTIONS.md section 6.3. It never
    %   changes: withBaseTool, withJointInfo, withName and withBackend return new robots.
    %
    %   Making one:
    %     robot = diffkin.Robot.load('ur5')                          a built-in model (models/)
    %     robot = diffkin.Robot.load('arm.json')                     a model file (section 8)
    %     robot = diffkin.Robot.load('ur5.urdf', 'base_link', 'tool0')   a URDF chain
    %     robot = diffkin.Robot.fromDh(rows, 'Convention', 'modified')   rows [a alpha d theta]
    %     robot = diffkin.Robot.fromPoe(screws, M, 'Form', 'body')   screws n-by-6 (omega, v)
    %
    %   Using it (q in rad, m for prismatic joints; a vector of Dof values, or an N-by-Dof
    %   matrix of N configurations):
    %     T_w_e = robot.fk(q)                        4-by-4, or 4-by-4-by-N
    %     J = robot.jacobian(q, frame, order)        6-by-Dof, or 6-by-Dof-by-N
    %     poses = robot.frames(q)                    4-by-4-by-(ChainSize + 1)
    %     [J, T_w_f] = robot.jacobians(q, frame, order, frames)   6-by-Dof-by-count, and poses
    %     f = robot.frameOnLink(link, 'Point', p)    a frame on a link, for jacobians
    %
    %   jacobians gives the Jacobians of every link frame (by default) or of frames and points
    %   on links, named by LinkNames and NamedFrames or by link index, from one walk
    %   (spec/CONVENTIONS.md section 6.7); [J, T_w_e] = robot.jacobian(q) gives the
    %   end-effector pose with its Jacobian.
    %
    %   frame is 'space' (default), 'body' or 'hybrid' (MATLAB's geometricJacobian); order is
    %   'wv' (default, rows [omega; v]) or 'vw'. Errors are MATLAB errors whose identifier is
    %   'diffkin:<code>' with the codes of spec/CONVENTIONS.md section 9.
    %
    %   Backend: 'compiled' evaluates fk and jacobian in the C++ library through diffkin_mex
    %   (built by scripts/setup octave); 'm' in this package's M code. Both give the same
    %   values to 1e-12; a robot takes 'compiled' when the file is on the path.

    % A robot numbers its joints in two index spaces (spec/CONVENTIONS.md section 6.5): the
    % chain joints i = 1 .. ChainSize, the moving joints from base to tip, followers (mimic
    % joints) included, which index frames, screws, links and the Chain* properties; and the
    % joint variables k = 1 .. Dof, the entries of q and the columns of every Jacobian, which
    % index the Variable* properties and Limits. The variables are the chain's independent
    % joints and its off-chain leaders (OffChain), in chain order, each off-chain leader at the
    % place of its first follower.
    properties (SetAccess = private)
        Name = ''        % the robot's name ('' when none was given)
        Dof = 0          % joint variables: the length of q, the columns of a Jacobian
        ChainSize = 0    % chain joints, followers (mimic joints) included
        VariableNames = {}     % 1-by-Dof names of the joint variables (the entries of q)
        VariableTypes = {}     % 1-by-Dof: 'revolute', 'prismatic' or 'screw', per joint variable
        VariablePitches = []   % 1-by-Dof pitch (m/rad), 0 unless 'screw' (0 off the chain)
        % 1-by-Dof chain index i of each joint variable k, 0 for an off-chain leader
        VariableChainIndex = []
        Limits = []      % Dof-by-2 [lower, upper] of each joint variable (rad or m), +-Inf when none
        ChainJointNames = {}   % 1-by-ChainSize names of the chain joints, followers included
        ChainJointTypes = {}   % 1-by-ChainSize: 'revolute', 'prismatic' or 'screw', per chain joint
        ChainJointPitches = [] % 1-by-ChainSize pitch (m/rad), 0 unless 'screw'
        HasFollowers = false   % whether some chain joint follows another joint (a mimic joint)
        % 1-by-M struct array of the off-chain leaders (spec/CONVENTIONS.md section 6.5),
        % joints off the chain that move it only through their followers, each a joint
        % variable: name, type ('revolute' or 'prismatic') and limits ([lower, upper], rad or
        % m), in the order of their joint variables. Empty for most robots.
        OffChain = struct('name', cell(1, 0), 'type', '', 'limits', [])
        JointNames = {}  % VariableNames under its former name: 1-by-Dof names of the entries of q
        JointTypes = {}  % VariableTypes under its former name: 1-by-Dof types of the entries of q
        Pitches = []     % VariablePitches under its former name: 1-by-Dof
        Base = eye(4)    % T_w_base
        Tool = eye(4)    % the end effector in the last frame of the description
        % 1-by-(ChainSize + 1) names of the base and the links, one per pose of frames(q):
        % LinkNames{i + 1} names link i (spec/CONVENTIONS.md section 6.7). URDF: the base link
        % and the child link of each moving joint; DH and PoE: 'base', 'link1', 'link2', ...
        LinkNames = {}
        % 1-by-K struct array of the URDF links fixed to a chain link (or the base link)
        % through fixed joints only: name, link (the index k of the link it hangs from,
        % 0 .. ChainSize) and T_link_frame (4-by-4). Empty for DH and PoE robots.
        NamedFrames = struct('name', cell(1, 0), 'link', [], 'T_link_frame', [])
        Backend = 'm'    % 'compiled' or 'm'
    end

    properties (Access = private)
        Spec             % the description (diffkin.internal.newSpec)
        % What fk and jacobian read, in one property, since each property read costs
        % microseconds in Octave (docs/performance.md): id, the robot's number in
        % diffkin_mex (0 on the M path), chain (diffkin.internal.chainOf(Spec)) and names
        % (VariableNames, for messages).
        Hot = struct('id', 0, 'chain', [], 'names', {{}})
        Keeper = []      % the diffkin.internal.CompiledRobot that keeps Hot.id registered
    end

    methods (Access = private)

        function obj = Robot(spec, backend)
            obj.Spec = spec;
            [chain, variables] = diffkin.internal.chainOf(spec);
            n = numel(spec.types);
            obj.Name = spec.name;
            obj.Dof = chain.dof;
            obj.ChainSize = n;
            obj.ChainJointNames = {spec.joints.name};
            obj.ChainJointTypes = spec.types;
            obj.ChainJointPitches = spec.pitch;
            obj.HasFollowers = chain.mimic;
            off = spec.offChain;
            obj.OffChain = struct('name', cell(1, numel(off)), 'type', '', 'limits', []);
            for j = 1:numel(off)
                obj.OffChain(j) = struct('name', off(j).name, 'type', off(j).type, ...
                                         'limits', [off(j).lower, off(j).upper]);
            end
            % Per joint variable: from its chain joint, or from its off-chain leader.
            onChain = variables <= n;
            chainIndex = variables .* onChain;
            names = cell(1, chain.dof);
            names(onChain) = obj.ChainJointNames(variables(onChain));
            names(~onChain) = {off(variables(~onChain) - n).name};
            types = cell(1, chain.dof);
            types(onChain) = spec.types(variables(onChain));
            types(~onChain) = {off(variables(~onChain) - n).type};
            pitches = zeros(1, chain.dof);
            pitches(onChain) = spec.pitch(variables(onChain));
            lower = [[spec.joints.lower], [off.lower]];
            upper = [[spec.joints.upper], [off.upper]];
            obj.VariableNames = names;
            obj.VariableTypes = types;
            obj.VariablePitches = pitches;
            obj.VariableChainIndex = chainIndex;
            obj.Limits = [lower(variables)', upper(variables)'];
            obj.JointNames = names;
            obj.JointTypes = types;
            obj.Pitches = pitches;
            obj.Base = spec.base;
            obj.Tool = spec.tool;
            obj.LinkNames = spec.linkNames;
            obj.NamedFrames = spec.namedFrames;
            obj.Hot = struct('id', 0, 'chain', chain, 'names', {names});
            obj = obj.withBackend(backend);
        end

    end

    methods

        function T_w_e = fk(obj, q)
            % FK  End-effector pose T_w_e(q): 4-by-4, or 4-by-4-by-N for an N-by-Dof q.
            %
            %   Errors: diffkin:wrong_type, diffkin:q_shape, diffkin:non_finite.
            hot = obj.Hot;
            if hot.id ~= 0
                try
                    T_w_e = diffkin_mex('fk', hot.id, q);
                catch err
                    T_w_e = obj.retry(err, 'fk', q);
                end
                return
            end
            [q, isBatch] = diffkin.internal.checkQ(q, hot.chain.dof, hot.names);
            if isBatch
                T_w_e = diffkin.chain.fkBatch(hot.chain, q);
            else
                T_w_e = diffkin.chain.fk(hot.chain, q);
            end
            if ~all(isfinite(T_w_e(:)))  % finite input overflows only near 1e308
                diffkin.internal.raise('non_finite', 'fk: the result overflows a double');
            end
        end

        function [J, T_w_e] = jacobian(obj, q, frame, order)
            % JACOBIAN  Geometric Jacobian in a frame, rows in an order; and the pose.
            %
            %   [J, T_w_e] = robot.jacobian(q, frame, order): J is 6-by-Dof (6-by-Dof-by-N
            %   for an N-by-Dof q), V = J qdot, columns per rad (per m for prismatic
            %   joints); T_w_e as robot.fk(q). frame: 'space' (default; Js, the twist
            %   [V_s] = Tdot T^-1), 'body' (Jb = Ad(T^-1) Js) or 'hybrid' (omega and the
            %   velocity of the end-effector origin, in world axes: geometricJacobian,
            %   roboticstoolbox jacob0, KDL). order: 'wv' (default, [omega; v]) or 'vw'
            %   ([v; omega], Pinocchio's). spec/CONVENTIONS.md section 4.
            %
            %   Errors: diffkin:unknown_frame, diffkin:unknown_order, diffkin:wrong_type,
            %   diffkin:q_shape, diffkin:non_finite.
            if nargin < 3
                frame = 'space';
            end
            if nargin < 4
                order = 'wv';
            end
            hot = obj.Hot;
            if hot.id ~= 0
                try
                    if nargout > 1
                        [J, T_w_e] = diffkin_mex('jacobian', hot.id, q, frame, order);
                    else
                        J = diffkin_mex('jacobian', hot.id, q, frame, order);
                    end
                catch err
                    [J, T_w_e] = obj.retry(err, 'jacobian', q, frame, order);
                end
                return
            end
            if ~ischar(frame)
                frame = diffkin.internal.textArg(frame, 'frame');
            end
            if ~ischar(order)
                order = diffkin.internal.textArg(order, 'order');
            end
            [q, isBatch] = diffkin.internal.checkQ(q, hot.chain.dof, hot.names);
            if isBatch
                [J, T_w_e] = diffkin.chain.jacobianBatch(hot.chain, q, frame, order);
            else
                [J, T_w_e] = diffkin.chain.jacobian(hot.chain, q, frame, order);
            end
            if ~all(isfinite(J(:)))  % finite input overflows only near 1e308
                diffkin.internal.raise('non_finite', 'jacobian: the result overflows a double');
            end
        end

        function poses = frames(obj, q)
            % FRAMES  The base and each link frame in the world: 4-by-4-by-(ChainSize + 1).
            %
            %   poses(:, :, 1) is the base and poses(:, :, i + 1) link i's frame
            %   (spec/CONVENTIONS.md section 6.6): the DH frames of a DH robot, the URDF
            %   link frames of a URDF robot, the joint frames of a PoE robot (z along the
            %   axis, origin at home at the axis point nearest the base origin). Followers
            %   included. One configuration: q is a vector of Dof values.
            %
            %   Errors: diffkin:wrong_type, diffkin:q_shape, diffkin:non_finite.
            [q, isBatch] = diffkin.internal.checkQ(q, obj.Dof, obj.VariableNames);
            if isBatch && size(q, 1) ~= 1
                diffkin.internal.raise('q_shape', sprintf(['frames: expected one configuration ', ...
                                                           '(%d joint values), got %d'], obj.Dof, size(q, 1)));
            end
            poses = diffkin.chain.frames(obj.Hot.chain, q);
            if ~all(isfinite(poses(:)))
                diffkin.internal.raise('non_finite', 'frames: the result overflows a double');
            end
        end

        function [J, T_w_f] = jacobians(obj, q, frame, order, frames)
            % JACOBIANS  The Jacobians and poses of several frames on links, from one walk.
            %
            %   [J, T_w_f] = robot.jacobians(q, frame, order, frames): J is 6-by-Dof-by-count,
            %   J(:, :, f) the Jacobian of frames' f-th frame, and T_w_f 4-by-4-by-count its
            %   world pose; for an N-by-Dof q, 6-by-Dof-by-count-by-N and 4-by-4-by-count-by-N
            %   (J(:, :, f, k): frame f at configuration k). frame ('space', default, 'body',
            %   'hybrid') and order ('wv', default, or 'vw') as in robot.jacobian, with the
            %   end effector replaced by each frame: the body and hybrid Jacobians refer to the
            %   frame's origin, the body one to its axes. Frame f on link k moves with the
            %   chain joints i <= k only: the columns of the others are zero (a follower's
            %   adds to its leader's only when it is itself at i <= k), and a frame on the base
            %   (k = 0) has a zero Jacobian (spec/CONVENTIONS.md section 6.7).
            %
            %   frames: [] or absent for the link frames 1 .. ChainSize (in that order); a
            %   vector of link indices (0 .. ChainSize); a name of LinkNames or NamedFrames; a
            %   struct array of robot.frameOnLink values (fields link and T_link_frame); or a
            %   cell array of any of these, one frame each. One walk of the chain serves all
            %   frames (and all configurations): each joint's axis and point, and each link's
            %   pose, are formed once. In M code on both backends (diffkin.chain.jacobians).
            %
            %   Errors: those of robot.frameOnLink for each frame (diffkin:not_in_chain,
            %   diffkin:out_of_range, diffkin:wrong_shape, diffkin:non_finite,
            %   diffkin:not_rigid, diffkin:wrong_type), diffkin:unknown_frame,
            %   diffkin:unknown_order, diffkin:q_shape.
            if nargin < 3
                frame = 'space';
            end
            if nargin < 4
                order = 'wv';
            end
            if nargin < 5
                frames = [];
            end
            frame = diffkin.internal.textArg(frame, 'frame');
            order = diffkin.internal.textArg(order, 'order');
            [links, T_link_frame] = obj.framesOnLinks(frames, 'jacobians: frames');
            hot = obj.Hot;
            q = diffkin.internal.checkQ(q, hot.chain.dof, hot.names);
            [J, T_w_f] = diffkin.chain.jacobians(hot.chain, q, frame, order, links, T_link_frame);
            if ~all(isfinite(J(:))) || ~all(isfinite(T_w_f(:)))  % finite input overflows only near 1e308
                diffkin.internal.raise('non_finite', 'jacobians: the result overflows a double');
            end
        end

        function f = frameOnLink(obj, link, varargin)
            % FRAMEONLINK  A frame fixed on a link of this robot, for robot.jacobians.
            %
            %   f = robot.frameOnLink(link): link is a name of LinkNames or of NamedFrames,
            %   or a link index k in 0 .. ChainSize (0 the base, i the link after chain
            %   joint i: the frame of frames(q)(:, :, k + 1)).
            %   f = robot.frameOnLink(link, 'Point', p): the point p (3 numbers, m, in that
            %   frame's coordinates), with that frame's axes: [I p; 0 0 0 1] after it.
            %   f = robot.frameOnLink(link, 'X', X): the rigid 4-by-4 X after it.
            %   f is a struct with name (the link's or named frame's), link (k) and
            %   T_link_frame (4-by-4): T_w_f(q) = frames(q)(:, :, k + 1) * T_link_frame
            %   (spec/CONVENTIONS.md section 6.7).
            %
            %   Errors: diffkin:not_in_chain (a name that is neither a link nor a named frame;
            %   the message lists the names), diffkin:out_of_range (an index outside
            %   0 .. ChainSize, or not a whole number), diffkin:wrong_shape (a point that is
            %   not 3 numbers, an X that is not 4-by-4), diffkin:non_finite,
            %   diffkin:not_rigid (X), diffkin:wrong_type (a link that is neither text nor a
            %   number, Point and X both given), diffkin:unknown_field (another option).
            options = diffkin.Robot.options(varargin, struct('Point', [], 'X', []), 'frameOnLink');
            [k, T_link_frame, name] = obj.linkOf(link, 'frameOnLink: link');
            hasPoint = ~isequal(options.Point, []);
            hasX = ~isequal(options.X, []);
            if hasPoint && hasX
                diffkin.internal.raise('wrong_type', ['frameOnLink: expected at most one of ''Point'' and ', ...
                                                      '''X'', got both']);
            end
            if hasPoint
                T_link_frame = T_link_frame * diffkin.Robot.pointFrame(options.Point, 'frameOnLink: Point');
            elseif hasX
                T_link_frame = T_link_frame * diffkin.internal.checkRigid(options.X, 'frameOnLink: X');
            end
            f = struct('name', name, 'link', k, 'T_link_frame', T_link_frame);
        end

        function S = screws(obj, form)
            % SCREWS  The chain joints' screws at home, ChainSize-by-6 rows (omega, v).
            %
            %   form 'space' (default): S_i in the base frame; 'body': B_i = Ad(M^-1) S_i in
            %   the home end-effector frame before the tool (spec/CONVENTIONS.md 6.1). All
            %   chain values zero, mimic offsets not applied.
            %
            %   Errors: diffkin:unknown_form.
            if nargin < 2
                form = 'space';
            end
            form = diffkin.Robot.choice(form, {'space', 'body'}, 'unknown_form', 'form');
            W = obj.homeFrames();
            base_inv = diffkin.internal.rigidInverse(obj.Base);
            S = zeros(obj.ChainSize, 6);
            for i = 1:obj.ChainSize
                local = [0; 0; 1; 0; 0; obj.ChainJointPitches(i)];
                if strcmp(obj.ChainJointTypes{i}, 'prismatic')
                    local = [0; 0; 0; 0; 0; 1];
                end
                S(i, :) = (diffkin.internal.adjoint(base_inv * W(:, :, i)) * local)';
            end
            if strcmp(form, 'body')
                S = (diffkin.internal.adjoint(diffkin.internal.rigidInverse(obj.home())) * S')';
            end
        end

        function M = home(obj)
            % HOME  The home pose M of the PoE form: T(0) = Base * M * Tool (mimic offsets
            %   not applied), 4-by-4.
            W = obj.homeFrames();
            M = diffkin.internal.rigidInverse(obj.Base) * W(:, :, end) * ...
                diffkin.internal.rigidInverse(obj.Tool);
        end

        function robot = toPoe(obj, form)
            % TOPOE  The same robot as PoE screws in form 'space' (default) or 'body', with
            %   the same base, tool, names, limits, mimics, off-chain leaders and name: equal
            %   fk and Jacobians; its frames are joint frames.
            if nargin < 2
                form = 'space';
            end
            form = diffkin.Robot.choice(form, {'space', 'body'}, 'unknown_form', 'form');
            labels = arrayfun(@(k) sprintf('toPoe: screws(%d, :)', k), 1:obj.ChainSize, ...
                              'UniformOutput', false);
            spec = diffkin.internal.compilePoe(obj.screws(form), obj.home(), form, obj.Base, ...
                                               obj.Tool, labels);
            spec.joints = obj.Spec.joints;
            spec.offChain = obj.Spec.offChain;
            spec.name = obj.Name;
            robot = diffkin.Robot(spec, obj.Backend);
        end

        function robot = withBaseTool(obj, base, tool)
            % WITHBASETOOL  This robot between a further base and tool: base * T(q) * tool;
            %   Base becomes base * Base and Tool becomes Tool * tool; the frames move with
            %   the base. [] stands for the identity.
            %
            %   Errors: diffkin:wrong_type, diffkin:wrong_shape, diffkin:non_finite,
            %   diffkin:not_rigid.
            if nargin < 3 || isempty(tool)
                tool = eye(4);
            end
            if isempty(base)
                base = eye(4);
            end
            base = diffkin.internal.checkRigid(base, 'withBaseTool: base');
            tool = diffkin.internal.checkRigid(tool, 'withBaseTool: tool');
            robot = diffkin.Robot(diffkin.internal.specWithBaseTool(obj.Spec, base, tool), obj.Backend);
        end

        function robot = withJointInfo(obj, info, offChain)
            % WITHJOINTINFO  The same robot with names, limits and mimics of its chain joints.
            %
            %   robot.withJointInfo(info): info is a struct array of ChainSize entries, one per
            %   chain joint, with any of the fields name (default joint<i>), limits ([lower,
            %   upper], rad or m) and mimic (a struct with joint, the leader's name or chain
            %   index, and optional multiplier (1) and offset (0)): a follower's value is
            %   multiplier * q_leader + offset and it leaves q (spec/CONVENTIONS.md section
            %   6.5).
            %   robot.withJointInfo(info, offChain): also off-chain leaders, a struct array
            %   with the fields name, type ('revolute' or 'prismatic') and optionally limits;
            %   a mimic's joint may name one (or give ChainSize + j for offChain(j)). Each
            %   becomes a joint variable at the place of its first follower (OffChain).
            %
            %   Errors: diffkin:wrong_shape, diffkin:wrong_type, diffkin:missing_field,
            %   diffkin:duplicate_name, diffkin:unknown_joint_type, diffkin:bad_limits,
            %   diffkin:bad_mimic (an off-chain leader that leads no chain joint included),
            %   diffkin:non_finite.
            if nargin < 3
                offChain = struct('name', cell(1, 0), 'type', '');
            end
            spec = obj.Spec;
            defaults = diffkin.internal.newSpec(spec.F, spec.L, spec.types, spec.pitch, ...
                                                spec.base, spec.tool);
            spec.joints = defaults.joints;
            [entries, labels] = diffkin.internal.jointEntries(info, obj.ChainSize, 'withJointInfo');
            [leaders, offLabels] = diffkin.internal.offChainEntries(offChain, 'withJointInfo');
            robot = diffkin.Robot(diffkin.internal.applyJointInfo(spec, entries, [labels, offLabels], ...
                                                                  'withJointInfo: ', leaders), obj.Backend);
        end

        function robot = withName(obj, name)
            % WITHNAME  The same robot with another name (text).
            spec = obj.Spec;
            spec.name = diffkin.internal.textArg(name, 'name');
            robot = diffkin.Robot(spec, obj.Backend);
        end

        function robot = withBackend(obj, backend)
            % WITHBACKEND  The same robot evaluated by 'compiled' (the C++ library through
            %   diffkin_mex), 'm' (this package's M code) or 'auto' ('compiled' where the
            %   compiled file is on the path).
            %
            %   Errors: diffkin:wrong_type (another name), diffkin:io_error ('compiled'
            %   without the compiled file).
            backend = diffkin.Robot.choice(backend, {'auto', 'compiled', 'm'}, 'wrong_type', 'backend');
            available = diffkin.internal.compiled();
            if strcmp(backend, 'auto')
                backend = 'm';
                if available
                    backend = 'compiled';
                end
            elseif strcmp(backend, 'compiled') && ~available
                diffkin.internal.raise('io_error', ['backend: the compiled file diffkin_mex is not ', ...
                                                    'on the path; build it with "scripts/setup octave"']);
            end
            robot = obj;
            robot.Backend = backend;
            robot.Hot.id = 0;
            robot.Keeper = [];
            if strcmp(backend, 'compiled')
                robot.Keeper = diffkin.internal.CompiledRobot(robot.mexChain());
                robot.Hot.id = robot.Keeper.Id;
            end
        end

        function f = jacobianFunction(obj, frame, order)
            % JACOBIANFUNCTION  A function handle f with f(q) = robot.jacobian(q, frame, order).
            %
            %   On the compiled path it calls diffkin_mex directly, without the method call
            %   and property reads of robot.jacobian (in Octave, each costs about what the
            %   compiled Jacobian itself takes): for loops over many single configurations.
            %   It keeps the robot registered while it exists; errors keep their
            %   identifiers, their messages start with "diffkin_mex: " in Octave. After
            %   "clear mex" make a new one. On the M path it calls robot.jacobian.
            %
            %   Errors: diffkin:unknown_frame, diffkin:unknown_order (when it is made).
            if nargin < 2
                frame = 'space';
            end
            if nargin < 3
                order = 'wv';
            end
            frame = diffkin.Robot.choice(frame, {'space', 'body', 'hybrid'}, 'unknown_frame', 'frame');
            order = diffkin.Robot.choice(order, {'wv', 'vw'}, 'unknown_order', 'order');
            if obj.Hot.id == 0
                f = @(q) obj.jacobian(q, frame, order);
                return
            end
            id = obj.Hot.id;
            keeper = obj.Keeper;  % passed along, unused, so that the registration lives as long as f
            f = @(q) diffkin_mex('jacobian', id, q, frame, order, keeper);
        end

        function id = compiledId(obj)
            % COMPILEDID  The robot's number in diffkin_mex, 0 on the M path: the call with
            %   the least overhead is diffkin_mex('jacobian', id, q, frame, order) (or
            %   diffkin_mex('fk', id, q)), with frame and order as char, q a full double
            %   array, while the robot (or a copy) exists. Its errors have diffkin's
            %   identifiers; after "clear mex" take the number again from a new robot.
            id = obj.Hot.id;
        end

        function f = fkFunction(obj)
            % FKFUNCTION  A function handle f with f(q) = robot.fk(q), as jacobianFunction.
            if obj.Hot.id == 0
                f = @(q) obj.fk(q);
                return
            end
            id = obj.Hot.id;
            keeper = obj.Keeper;
            f = @(q) diffkin_mex('fk', id, q, keeper);
        end

        function info = jointInfo(obj)
            % JOINTINFO  Every chain joint, followers included: a 1-by-ChainSize struct array,
            %   indexed by chain joint, with name, type, pitch, limits ([lower, upper]), leader
            %   (the leader's name, a chain joint's or an off-chain leader's (OffChain), '' for
            %   an independent joint), multiplier and offset.
            joints = obj.Spec.joints;
            info = struct('name', {joints.name}, 'type', obj.ChainJointTypes, ...
                          'pitch', num2cell(obj.ChainJointPitches), ...
                          'limits', num2cell([[joints.lower]', [joints.upper]'], 2)', ...
                          'leader', '', 'multiplier', {joints.multiplier}, 'offset', {joints.offset});
            leaders = [obj.ChainJointNames, {obj.OffChain.name}];  % by leader index
            for i = find([joints.leader] > 0)
                info(i).leader = leaders{joints(i).leader};
            end
        end

        function chain = chain(obj)
            % CHAIN  The robot as a struct of numeric arrays, for diffkin.chain.fk,
            %   diffkin.chain.jacobian and diffkin.chain.frames: a parameter of a MATLAB
            %   Function block (docs/getting-started/matlab.md). Fields: see
            %   diffkin.internal.chainOf.
            chain = obj.Hot.chain;
        end

        function disp(obj)
            % DISP  The robot's name, joints and backend.
            name = obj.Name;
            if isempty(name)
                name = '(unnamed)';
            end
            fprintf('  diffkin.Robot %s: %d joint variables (%d joints in the chain), backend ''%s''\n', ...
                    name, obj.Dof, obj.ChainSize, obj.Backend);
            for k = 1:obj.Dof
                where = '';
                if obj.VariableChainIndex(k) == 0
                    where = '  (off the chain)';
                end
                fprintf('    q(%d)  %-24s [%g, %g]%s\n', k, obj.VariableNames{k}, obj.Limits(k, 1), ...
                        obj.Limits(k, 2), where);
            end
        end

    end

    methods (Access = private)

        function W = homeFrames(obj)
            % The world poses of the joint frames with all chain values zero, then T(0).
            F = obj.Spec.F;
            W = F;
            for i = 2:size(F, 3)
                W(:, :, i) = W(:, :, i - 1) * F(:, :, i);
            end
        end

        function [links, T_link_frame] = framesOnLinks(obj, frames, where)
            % The link indices (1-by-count) and T_link_frame (4-by-4-by-count) of the frames
            % that robot.jacobians takes, each checked as robot.frameOnLink checks it.
            if isempty(frames) && isnumeric(frames)
                links = 1:obj.ChainSize;
                T_link_frame = repmat(eye(4), [1, 1, obj.ChainSize]);
                return
            end
            if ischar(frames) || (isa(frames, 'string') && isscalar(frames))
                frames = {frames};
            elseif isnumeric(frames) || isstruct(frames) || isa(frames, 'string')
                frames = num2cell(frames);
            elseif ~iscell(frames)
                diffkin.internal.raise('wrong_type', sprintf(['%s: expected link indices, a name, frameOnLink ', ...
                                                              'values or a cell array of them, got %s'], where, ...
                                                             diffkin.internal.describe(frames)));
            end
            count = numel(frames);
            links = zeros(1, count);
            T_link_frame = zeros(4, 4, count);
            for f = 1:count
                at = sprintf('%s{%d}', where, f);
                entry = frames{f};
                if isstruct(entry) && isscalar(entry)
                    for key = {'link', 'T_link_frame'}
                        if ~isfield(entry, key{1})
                            message = sprintf('%s: expected a field "%s" (a frameOnLink value), got none', ...
                                              at, key{1});
                            diffkin.internal.raise('missing_field', message);
                        end
                    end
                    if ~isnumeric(entry.link)
                        diffkin.internal.raise('wrong_type', sprintf('%s.link: expected a link index, got %s', at, ...
                                                                     diffkin.internal.describe(entry.link)));
                    end
                    links(f) = obj.linkOf(entry.link, [at, '.link']);
                    T_link_frame(:, :, f) = diffkin.internal.checkRigid(entry.T_link_frame, [at, '.T_link_frame']);
                else
                    [links(f), T_link_frame(:, :, f)] = obj.linkOf(entry, at);
                end
            end
        end

        function [k, T_link_frame, name] = linkOf(obj, link, where)
            % The link index, T_link_frame and name of a link name, a named frame's name or a
            % link index.
            if ischar(link) || (isa(link, 'string') && isscalar(link))
                name = diffkin.internal.textArg(link, where);
                k = find(strcmp(obj.LinkNames, name), 1) - 1;
                if ~isempty(k)
                    T_link_frame = eye(4);
                    return
                end
                named = obj.NamedFrames;
                at = find(strcmp({named.name}, name), 1);
                if isempty(at)
                    names = [obj.LinkNames, {named.name}];
                    diffkin.internal.raise('not_in_chain', sprintf(['%s: "%s" is not a link or named frame of ', ...
                                                                    'this robot; it has %s'], where, name, ...
                                                                   strjoin(names, ', ')));
                end
                k = named(at).link;
                T_link_frame = named(at).T_link_frame;
                return
            end
            if ~(isnumeric(link) && isreal(link)) || ~isscalar(link)
                diffkin.internal.raise('wrong_type', sprintf(['%s: expected a link name or a link index in ', ...
                                                              '0 .. %d, got %s'], where, obj.ChainSize, ...
                                                             diffkin.internal.describe(link)));
            end
            k = double(link);
            if ~isfinite(k)
                diffkin.internal.raise('non_finite', sprintf('%s: expected a link index in 0 .. %d, got %g', where, ...
                                                             obj.ChainSize, k));
            end
            if k < 0 || k > obj.ChainSize || k ~= round(k)
                diffkin.internal.raise('out_of_range', sprintf(['%s: expected a link index in 0 .. %d (0 the ', ...
                                                                'base), got %.15g'], where, obj.ChainSize, k));
            end
            T_link_frame = eye(4);
            name = obj.LinkNames{k + 1};
        end

        function chain = mexChain(obj)
            % The chain as diffkin_mex's register takes it: per chain joint, its kind, pitch,
            % name and mimic (leader index: chain joint, or ChainSize + j for off-chain leader
            % j); per off-chain leader, its name and kind (0 revolute, 1 prismatic).
            spec = obj.Spec;
            kind = zeros(1, numel(spec.types));
            kind(strcmp(spec.types, 'prismatic')) = 1;
            kind(strcmp(spec.types, 'screw')) = 2;
            offKind = double(strcmp({spec.offChain.type}, 'prismatic'));
            chain = struct('F', spec.F, 'L', spec.L, 'kind', kind, 'pitch', spec.pitch, ...
                           'leader', [spec.joints.leader], ...
                           'multiplier', [spec.joints.multiplier], 'offset', [spec.joints.offset], ...
                           'names', {{spec.joints.name}}, 'off_chain_names', {{spec.offChain.name}}, ...
                           'off_chain_kind', offKind);
        end

        function varargout = retry(obj, err, operation, q, varargin)
            % A compiled call that failed once, made again where the failure was not the
            % caller's: diffkin_mex has forgotten the robot (after "clear mex", or a robot
            % loaded from a file), or the arguments need converting (a q that is not a full
            % double array, a frame given as a MATLAB string). Other errors are raised.
            varargout = cell(1, max(nargout, 1));
            args = varargin;
            for k = 1:numel(args)
                if isa(args{k}, 'string')
                    args{k} = char(args{k});
                end
            end
            if strcmp(err.identifier, 'diffkin:unregistered')
                diffkin.internal.callMex('register', obj.mexChain(), obj.Hot.id);
            elseif isnumeric(q) && (~isa(q, 'double') || issparse(q)) && isreal(q)
                q = diffkin.internal.checkQ(q, obj.Dof, obj.VariableNames);
            elseif isequal(args, varargin)
                diffkin.internal.rethrowMex(err);
            end
            [varargout{:}] = diffkin.internal.callMex(operation, obj.Hot.id, q, args{:});
        end

    end

    methods (Static)

        function robot = fromDh(rows, varargin)
            % FROMDH  A robot from Denavit-Hartenberg rows (spec/CONVENTIONS.md 6.2).
            %
            %   robot = diffkin.Robot.fromDh(rows, Name, Value, ...)
            %
            %   rows: an n-by-4 matrix [a alpha d theta] (m, rad; theta and d are offsets
            %   to which q adds), or a struct array with the fields of a model file's DH
            %   joints (type, a, alpha, d, theta, and optionally name, limits, mimic).
            %   Options: 'Convention' 'standard' (default; A_i = Rz Tz Tx Rx) or 'modified'
            %   (Craig; A_i = Rx Tx Rz Tz), 'Types' (a cell array of 'revolute' or
            %   'prismatic', one per row of a matrix; default all revolute), 'Base', 'Tool'
            %   (4-by-4), 'Name', 'Backend'. frames(q) are the DH frames.
            %
            %   Errors: diffkin:empty_chain, diffkin:wrong_shape, diffkin:wrong_type,
            %   diffkin:non_finite, diffkin:unknown_convention, diffkin:unknown_joint_type,
            %   diffkin:not_rigid, and those of withJointInfo.
            defaults = struct('Convention', 'standard', 'Types', [], 'Base', eye(4), 'Tool', eye(4), ...
                              'Name', '', 'Backend', 'auto');
            options = diffkin.Robot.options(varargin, defaults, 'fromDh');
            convention = diffkin.Robot.choice(options.Convention, {'standard', 'modified'}, ...
                                              'unknown_convention', 'fromDh: Convention');
            if isstruct(rows)
                [table, types, info] = diffkin.Robot.dhJoints(rows);
            else
                table = diffkin.internal.checkMatrix(rows, [NaN, 4], 'fromDh: rows');
                types = options.Types;
                if isempty(types)
                    types = repmat({'revolute'}, 1, size(table, 1));
                elseif ischar(types) || isa(types, 'string')
                    types = repmat({diffkin.internal.textArg(types, 'fromDh: Types')}, 1, size(table, 1));
                end
                if ~iscell(types) || numel(types) ~= size(table, 1)
                    diffkin.internal.raise('wrong_shape', sprintf(['fromDh: Types: expected a cell ', ...
                                                                   'array of %d joint types, one per row, got %s'], ...
                                                                  size(table, 1), diffkin.internal.describe(types)));
                end
                info = [];
            end
            n = size(table, 1);
            if n == 0
                diffkin.internal.raise('empty_chain', 'fromDh: rows: expected at least one joint, got none');
            end
            known = cellfun('isclass', types, 'char');
            known(known) = ismember(types(known), {'revolute', 'prismatic'});
            if ~all(known)
                i = find(~known, 1);
                diffkin.Robot.choice(types{i}, {'revolute', 'prismatic'}, 'unknown_joint_type', ...
                                     sprintf('fromDh: joint %d: type', i));
            end
            prismatic = strcmp(types, 'prismatic');
            base = diffkin.internal.checkRigid(options.Base, 'fromDh: Base');
            tool = diffkin.internal.checkRigid(options.Tool, 'fromDh: Tool');
            spec = diffkin.internal.compileDh(table(:, 1)', table(:, 2)', table(:, 3)', ...
                                              table(:, 4)', prismatic, convention, base, tool);
            if ~isempty(info)
                [entries, labels] = diffkin.internal.jointEntries(info, n, 'fromDh');
                spec = diffkin.internal.applyJointInfo(spec, entries, labels, 'fromDh: ');
            end
            spec.name = diffkin.internal.textArg(options.Name, 'fromDh: Name');
            robot = diffkin.Robot(spec, options.Backend);
        end

        function robot = fromPoe(screws, M, varargin)
            % FROMPOE  A robot from a product of exponentials (spec/CONVENTIONS.md 6.1).
            %
            %   robot = diffkin.Robot.fromPoe(screws, M, Name, Value, ...)
            %
            %   screws: n-by-6 rows (omega, v), never normalised: |omega| = 1 (revolute with
            %   omega . v = 0, else screw) or omega = 0 with |v| = 1 (prismatic); M: the
            %   4-by-4 home pose of the end effector in the base frame (before the tool).
            %   Options: 'Form' 'space' (default; screws in the base frame at home,
            %   T = e^[S1]q1 ... e^[Sn]qn M) or 'body' (in the end-effector frame at home,
            %   T = M e^[B1]q1 ... e^[Bn]qn), 'Base', 'Tool', 'Name', 'Backend'.
            %
            %   Errors: diffkin:empty_chain, diffkin:wrong_shape, diffkin:non_finite,
            %   diffkin:unknown_form, diffkin:bad_screw_axis, diffkin:bad_prismatic_axis,
            %   diffkin:not_rigid.
            options = diffkin.Robot.options(varargin, struct('Form', 'space', 'Base', eye(4), ...
                                                             'Tool', eye(4), 'Name', '', 'Backend', 'auto'), 'fromPoe');
            form = diffkin.Robot.choice(options.Form, {'space', 'body'}, 'unknown_form', 'fromPoe: Form');
            screws = diffkin.internal.checkMatrix(screws, [NaN, 6], 'fromPoe: screws');
            if isempty(screws)
                diffkin.internal.raise('empty_chain', 'fromPoe: screws: expected at least one screw, got none');
            end
            M = diffkin.internal.checkRigid(M, 'fromPoe: M');
            base = diffkin.internal.checkRigid(options.Base, 'fromPoe: Base');
            tool = diffkin.internal.checkRigid(options.Tool, 'fromPoe: Tool');
            labels = arrayfun(@(k) sprintf('fromPoe: screws(%d, :)', k), 1:size(screws, 1), ...
                              'UniformOutput', false);
            spec = diffkin.internal.compilePoe(screws, M, form, base, tool, labels);
            spec.name = diffkin.internal.textArg(options.Name, 'fromPoe: Name');
            robot = diffkin.Robot(spec, options.Backend);
        end

        function robot = load(pathOrName, base, tip)
            % LOAD  A robot from a model file (.json), a URDF (.urdf, .xml) or a built-in name.
            %
            %   robot = diffkin.Robot.load(pathOrName) reads a model file
            %   (spec/CONVENTIONS.md section 8; a relative urdf.path resolves against its
            %   folder), or, for a name with no folder and no extension that is no file, the
            %   built-in model models/<name>.json (diffkin.Robot.models()).
            %   robot = diffkin.Robot.load(urdfFile, base, tip) takes the chain of a URDF
            %   from link base to link tip ('' or absent: the root and the only leaf);
            %   reading URDF needs the compiled file.
            %
            %   Errors: diffkin:io_error (a file that cannot be read, an unknown name,
            %   listing the built-in ones), diffkin:wrong_type (links for a model file), and
            %   the codes of section 9 for the content, the message starting with the path.
            if nargin < 2
                base = '';
            end
            if nargin < 3
                tip = '';
            end
            path = diffkin.internal.textArg(pathOrName, 'load: path');
            base = diffkin.internal.textArg(base, 'load: base');
            tip = diffkin.internal.textArg(tip, 'load: tip');
            [folder, ~, extension] = fileparts(path);
            if isempty(folder) && isempty(extension) && ~isfile(path)
                names = diffkin.Robot.models();
                if ~any(strcmp(names, path))
                    diffkin.internal.raise('io_error', sprintf(['%s: no such file or built-in model; ', ...
                                                                'built-in models: %s'], path, strjoin(names, ', ')));
                end
                path = fullfile(diffkin.Robot.modelsFolder(), [path, '.json']);
                [folder, ~, extension] = fileparts(path);
            end
            text = diffkin.internal.readText(path, path);
            if any(strcmpi(extension, {'.urdf', '.xml'}))
                robot = diffkin.Robot(diffkin.internal.readUrdf(text, base, tip, path), 'auto');
                return
            end
            if ~isempty(base) || ~isempty(tip)
                diffkin.internal.raise('wrong_type', sprintf('%s: base and tip links apply to URDF files only', path));
            end
            robot = diffkin.Robot.fromJson(text, path, folder);
        end

        function robot = fromJson(text, source, baseDir)
            % FROMJSON  A robot from the JSON text of a model (spec/CONVENTIONS.md section 8).
            %
            %   robot = diffkin.Robot.fromJson(text, source, baseDir); source names the text
            %   in messages (default '<string>'); a relative urdf.path resolves against
            %   baseDir (default: the working folder). The JSON is read strictly: no NaN or
            %   Infinity, no duplicate keys, nothing after the value; unknown fields are
            %   errors.
            %
            %   Errors: diffkin:json_syntax (with line and column) and every model code of
            %   section 9, naming the field path.
            if nargin < 2
                source = '<string>';
            end
            if nargin < 3
                baseDir = '';
            end
            source = diffkin.internal.textArg(source, 'fromJson: source');
            model = diffkin.internal.parseJson(diffkin.internal.textArg(text, 'fromJson: text'), source);
            robot = diffkin.Robot.fromModel(model, source, diffkin.internal.textArg(baseDir, 'fromJson: baseDir'));
        end

        function robot = fromUrdf(text, base, tip, source)
            % FROMURDF  A robot from URDF text: the chain from link base to link tip
            %   (spec/CONVENTIONS.md section 6.4). base, tip: '' or absent for the root and
            %   the only leaf; source names the text in messages (default '<urdf>'). Fixed
            %   joints fold into their neighbours; revolute, continuous and prismatic joints
            %   keep their names, limits and mimics; frames(q) are the URDF link frames.
            %   Needs the compiled file.
            %
            %   Errors: diffkin:io_error (no compiled file), diffkin:xml_syntax,
            %   diffkin:urdf_cycle, diffkin:urdf_two_parents, diffkin:urdf_missing_link,
            %   diffkin:duplicate_name, diffkin:not_in_chain (listing the candidates),
            %   diffkin:unsupported_joint, diffkin:zero_axis, diffkin:bad_mimic,
            %   diffkin:bad_limits, diffkin:wrong_type.
            if nargin < 2
                base = '';
            end
            if nargin < 3
                tip = '';
            end
            if nargin < 4
                source = '<urdf>';
            end
            spec = diffkin.internal.readUrdf(diffkin.internal.textArg(text, 'fromUrdf: text'), ...
                                             diffkin.internal.textArg(base, 'fromUrdf: base'), ...
                                             diffkin.internal.textArg(tip, 'fromUrdf: tip'), ...
                                             diffkin.internal.textArg(source, 'fromUrdf: source'));
            robot = diffkin.Robot(spec, 'auto');
        end

        function robot = fromModel(model, source, baseDir)
            % FROMMODEL  A robot from a model already parsed by diffkin.internal.parseJson.
            if nargin < 2
                source = '<model>';
            end
            if nargin < 3
                baseDir = '';
            end
            robot = diffkin.Robot(diffkin.internal.readModel(model, source, baseDir), 'auto');
        end

        function names = models()
            % MODELS  The names of the built-in models, sorted: each loads with
            %   diffkin.Robot.load(name). They are the files of the repository's models/
            %   folder, or of the folder named by the environment variable DIFFKIN_MODELS_DIR.
            files = dir(fullfile(diffkin.Robot.modelsFolder(), '*.json'));
            names = sort(cellfun(@(f) f(1:end - 5), {files.name}, 'UniformOutput', false));
        end

    end

    methods (Static, Access = private)

        function folder = modelsFolder()
            folder = getenv('DIFFKIN_MODELS_DIR');
            if isempty(folder)
                here = fileparts(mfilename('fullpath'));  % matlab/+diffkin
                folder = fullfile(fileparts(fileparts(here)), 'models');
            end
        end

        function T = pointFrame(p, where)
            % [I p; 0 0 0 1] of a point given as 3 finite numbers.
            if ~(isnumeric(p) || islogical(p)) || ~isreal(p)
                diffkin.internal.raise('wrong_type', sprintf('%s: expected 3 numbers, got %s', where, ...
                                                             diffkin.internal.describe(p)));
            end
            if ~isvector(p) || numel(p) ~= 3
                diffkin.internal.raise('wrong_shape', sprintf('%s: expected 3 numbers (a point), got %s', where, ...
                                                              diffkin.internal.describe(p)));
            end
            p = reshape(diffkin.internal.checkMatrix(reshape(p, 1, 3), [1, 3], where), 3, 1);
            T = [eye(3), p; 0, 0, 0, 1];
        end

        function id = choice(id, ids, code, where)
            id = diffkin.internal.textArg(id, where);
            if ~any(strcmp(id, ids))
                diffkin.internal.raise(code, sprintf('%s: expected %s, got ''%s''', where, ...
                                                     strjoin(strcat('''', ids, ''''), ' or '), id));
            end
        end

        function options = options(args, defaults, where)
            % Name-value pairs over defaults; names are case-insensitive.
            if mod(numel(args), 2) ~= 0
                diffkin.internal.raise('wrong_type', sprintf('%s: expected name-value pairs', where));
            end
            options = defaults;
            names = fieldnames(defaults);
            for k = 1:2:numel(args)
                name = diffkin.internal.textArg(args{k}, sprintf('%s: option name', where));
                match = find(strcmpi(names, name), 1);
                if isempty(match)
                    diffkin.internal.raise('unknown_field', sprintf('%s: unknown option ''%s''; expected %s', ...
                                                                    where, name, strjoin(names', ', ')));
                end
                options.(names{match}) = args{k + 1};
            end
        end

        function [table, types, info] = dhJoints(rows)
            % A struct array of DH joints (the fields of a model file's) as a table.
            n = numel(rows);
            for required = {'type', 'a', 'alpha', 'd', 'theta'}
                if ~isfield(rows, required{1})
                    diffkin.internal.raise('missing_field', sprintf('fromDh: rows: expected a field "%s", got none', ...
                                                                    required{1}));
                end
            end
            unknown = setdiff(fieldnames(rows), {'type', 'a', 'alpha', 'd', 'theta', 'name', 'limits', 'mimic'});
            if ~isempty(unknown)
                diffkin.internal.raise('unknown_field', sprintf('fromDh: rows: unknown field "%s"', unknown{1}));
            end
            table = zeros(n, 4);
            fields = {'a', 'alpha', 'd', 'theta'};
            for i = 1:n
                for k = 1:4
                    table(i, k) = diffkin.internal.checkMatrix(rows(i).(fields{k}), [1, 1], ...
                                                               sprintf('fromDh: rows(%d).%s', i, fields{k}));
                end
            end
            types = {rows.type};
            info = rows;
        end

    end
end
