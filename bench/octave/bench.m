% BENCH  The MATLAB/Octave package's speed on the UR5 (spec/vectors/urdf/ur5.urdf, base_link to
% tool0): the hybrid Jacobian of one configuration per call on the M path (robot.jacobian and
% the fixed-size diffkin.chain.jacobian), on the compiled path (robot.jacobian, the handle of
% robot.jacobianFunction and diffkin_mex itself); and per configuration for a batch of 1000 on
% both paths. Prints
% JSON: seconds, the median of 7 repeats of about 0.2 s each; and what the interpreter takes
% for a method call that returns a property (robot.chain()) and for a property read.
%
%   octave-cli --no-history -p matlab -p build/octave bench/octave/bench.m
%
% bench/report.py runs it for docs/performance.md, beside the Python call of the same robot.

here = fileparts(mfilename('fullpath'));
urdf = fullfile(fileparts(fileparts(here)), 'spec', 'vectors', 'urdf', 'ur5.urdf');
robot = diffkin.Robot.load(urdf, 'base_link', 'tool0');
m = robot.withBackend('m');
compiled = robot.withBackend('compiled');
q = linspace(0.2, -0.6, robot.Dof);
chain = robot.chain();
J = compiled.jacobian(q, 'hybrid');
assert(max(max(abs(m.jacobian(q, 'hybrid') - J))) < 1e-12, 'the two paths differ');
rand('twister', 0); %#ok<RAND> the same batch in MATLAB and Octave
Q = (2 * rand(1000, robot.Dof) - 1) * pi;

f = compiled.jacobianFunction('hybrid');
id = compiled.compiledId();
% Each case is timed in a loop of its own expression (eval parses it once), so that no
% wrapper adds its call to the time.
cases = {'single_m', 'm.jacobian(q, ''hybrid'')', 1
         'single_chain', 'diffkin.chain.jacobian(chain, q, ''hybrid'', ''wv'')', 1
         'single_compiled', 'compiled.jacobian(q, ''hybrid'')', 1
         'single_function', 'f(q)', 1
         'single_raw', 'diffkin_mex(''jacobian'', id, q, ''hybrid'', ''wv'')', 1
         'batch1000_m', 'm.jacobian(Q, ''hybrid'')', 1000
         'batch1000_compiled', 'compiled.jacobian(Q, ''hybrid'')', 1000
         'method_call', 'm.chain()', 1
         'property_read', 'm.Dof', 1};
results = struct();
for k = 1:size(cases, 1)
    loop = ['tic; for i = 1:count, J = ', cases{k, 2}, '; end; elapsed = toc;'];
    count = 1;
    eval(loop);
    count = max(1, ceil(0.2 / max(elapsed, 1e-7)));  % about 0.2 s a repeat
    times = zeros(1, 7);
    for r = 1:numel(times)
        eval(loop);
        times(r) = elapsed / count;
    end
    results.(cases{k, 1}) = median(times) / cases{k, 3};
end
results.octave = version();
fprintf('%s\n', diffkin.internal.toJson(results));
