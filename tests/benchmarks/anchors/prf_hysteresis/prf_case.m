function prf_case(code_dir, nu, lambda, V, xu0, N, tend, out_file, jacobian)
% Run the authors' model (their fout, EventsFcn, update_pinning_conditions and PMAD
% Jacobian, from CODE_DIR, a scratch copy) from rest at x_+(0) = XU0 and write the final
% state to OUT_FILE as "key value" lines. theta_r = 0, as in the paper's examples.
%
% The loop is the one their run_droplet.m runs (integrate to the next event, switch the
% modes by their table, restart), written here for GNU Octave, whose ode15s differs from
% MATLAB's in two ways that matter: the solution returned runs to the end of the step in
% which a terminal event was found (so the restart takes the event point, xe/ye, not
% y(:, end)), and it may also list an event at the initial time (so the terminal event
% is the last one listed). JACOBIAN = false drops their automatic-differentiation Jacobian
% (slow under Octave) for the solver's difference quotients: the same solution to the
% tolerances.
addpath(code_dir);
addpath(fullfile(code_dir, 'pmad path'));
theta_r = 0;
theta_a = acosd(cosd(theta_r) / (1 + lambda));
is_pinned = [2, 2];
dz = 1 / N;
IC = [ones(1, N) * V, xu0 - V, xu0];
S = spdiags(ones(N+2, 7), -3:3, N+2, N+2);
S(:, N+1:N+2) = 1;
S(:, N-2:N) = 1;
tnow = 0; istouch = 0; modes = {}; times = [];
while ~istouch && tnow < tend
  f = @(t, v) fout(t, v, N, nu, is_pinned, lambda);
  opts = odeset('RelTol', 1e-8, 'AbsTol', 1e-8, ...
                'Events', @(t, v) EventsFcn(t, v, N, nu, is_pinned, lambda, theta_a, theta_r), ...
                'Jacobian', @(t, v) PMAD_DfDy(f, {t, v}, S));
  if ~jacobian
    opts = odeset(opts, 'Jacobian', []);  % the solver's own difference quotients
  end
  % A progress line every 0.1 time units, so that a run stopped by the driver's timeout
  % still says how far it got.
  opts = odeset(opts, 'OutputFcn', @(t, v, flag) progress(t, v, flag, N, is_pinned));
  sol = ode15s(f, [tnow tend], IC, opts);
  modes{end+1} = sprintf('%d%d', is_pinned);
  if isfield(sol, 'ie') && ~isempty(sol.ie)
    tnow = sol.xe(end); IC = sol.ye(:, end); ie = sol.ie(end);
    if any(ie == [5, 6, 7])
      istouch = ie;
    else
      one.ie = ie;
      is_pinned = update_pinning_conditions(is_pinned, one);
    end
  else
    tnow = sol.x(end); IC = sol.y(:, end); istouch = 2;
  end
  times(end+1) = tnow;
  printf('%s -> %d%d at t = %.8g (event %d), x = %.6f %.6f\n', modes{end}, is_pinned, tnow, ie_or_0(sol), IC(N+1), IC(N+2)); fflush(stdout);
  if numel(times) > 500
    istouch = -1;  % chattering: give up and say so
  end
end
fid = fopen(out_file, 'w');
fprintf(fid, 'istouch %d\n', istouch);
fprintf(fid, 't_final %.12g\n', tnow);
fprintf(fid, 'x_minus %.12g\n', IC(N+1));
fprintf(fid, 'x_plus %.12g\n', IC(N+2));
fprintf(fid, 'runs %d\n', numel(times));
fprintf(fid, 'modes %s\n', strjoin(modes, ','));
fprintf(fid, 'final_modes %d%d\n', is_pinned);
fprintf(fid, 'times %s\n', sprintf('%.8g,', times));
fclose(fid);
end

function stop = progress(t, v, flag, N, is_pinned)
persistent last
stop = false;
if strcmp(flag, 'init')
  last = -inf;
elseif isempty(flag) && ~isempty(t) && t(end) >= last + 0.1
  last = t(end);
  printf('progress t = %.6g, modes %d%d, x = %.6f %.6f\n', t(end), is_pinned, v(N+1, end), v(N+2, end));
  fflush(stdout);
end
end

function k = ie_or_0(sol)
if isfield(sol, 'ie') && ~isempty(sol.ie)
  k = sol.ie(end);
else
  k = 0;
end
end
