function y = deval(sol, t, idx)
% Stand-in for MATLAB's deval, which GNU Octave lacks: linear interpolation of the
% solution structure's steps (the anchor uses only the end points, which are exact).
y = interp1(sol.x(:), sol.y(idx, :).', t(:), 'linear', 'extrap');
end
