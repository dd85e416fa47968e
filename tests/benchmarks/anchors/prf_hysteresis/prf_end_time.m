function prf_end_time(code_dir, nu, V, xu0, N, tend, out_file, tol, slope)
% Run the authors' scheme (their fout and PMAD Jacobian, from CODE_DIR, a scratch copy,
% unmodified) for the paper's model without hysteresis: both menisci advancing
% (is_pinned = [2, 2], lambda = 0, p = -nu / h), from rest at x_+(0) = XU0 with U = V,
% ode15s at RelTol = AbsTol = TOL (their 1e-8), N cells, until x_+ = 1; with SLOPE true,
% ode15s is given the initial slope f(0, y0) (Octave's IDA stops at t = 0 below 1e-8 without it). Their EventsFcn is called
% unmodified and its pinning events (1 to 4) are masked here; its end event (5, at
% x_+ = 1 - 1e-3) is moved to x_+ = 1; its x_- = 0 and touch events (6, 7) stay.
% Writes "key value" lines to OUT_FILE: the event, the end time, ode15s's counts and the
% CPU seconds of the integration (Octave's cputime).
addpath(code_dir);
addpath(fullfile(code_dir, 'pmad path'));
is_pinned = [2, 2];
lambda = 0;
IC = [ones(1, N) * V, xu0 - V, xu0];
S = spdiags(ones(N+2, 7), -3:3, N+2, N+2);
S(:, N+1:N+2) = 1;
S(:, N-2:N) = 1;
f = @(t, v) fout(t, v, N, nu, is_pinned, lambda);
opts = odeset('RelTol', tol, 'AbsTol', tol, ...
              'Events', @(t, v) end_events(t, v, N, nu, is_pinned, lambda), ...
              'Jacobian', @(t, v) PMAD_DfDy(f, {t, v}, S));
if slope
  opts = odeset(opts, 'InitialSlope', f(0, IC(:)));
end
start = cputime;
sol = ode15s(f, [0 tend], IC, opts);
cpu = cputime - start;
fid = fopen(out_file, 'w');
if isfield(sol, 'ie') && ~isempty(sol.ie)
  fprintf(fid, 'event %d\n', sol.ie(end));
  fprintf(fid, 't_end %.12g\n', sol.xe(end));
  fprintf(fid, 'x_plus %.12g\n', sol.ye(N+2, end));
else
  fprintf(fid, 'event 0\n');
  fprintf(fid, 't_end %.12g\n', sol.x(end));
  fprintf(fid, 'x_plus %.12g\n', sol.y(N+2, end));
end
fprintf(fid, 'steps %d\n', numel(sol.x) - 1);
if isfield(sol, 'stats')
  names = fieldnames(sol.stats);
  for k = 1:numel(names)
    fprintf(fid, '%s %d\n', names{k}, sol.stats.(names{k}));
  end
end
fprintf(fid, 'cpu_s %.6g\n', cpu);
fclose(fid);
end

function [position, isterminal, direction] = end_events(t, v, N, nu, is_pinned, lambda)
[position, isterminal, direction] = EventsFcn(t, v, N, nu, is_pinned, lambda, 0, 0);
position(1:4) = 1;  % no pinning: these never cross zero
position(5) = v(N+2) - 1;  % the end, x_+ = 1
end
