% NLvib example 01 (Duffing oscillator), harmonic balance H = 7, N = 4H+1, Omega 0.5 -> 1.6,
% as in NLvib/EXAMPLES/01_Duffing/Duffing.m; the branch is written to nlvib_duffing.csv
% (one row per point: the 2H+1 harmonics [a0, a1, b1, ..., a7, b7], then Omega).
% Run from this directory: octave-cli nlvib_duffing.m  (NLVIB=path/to/NLvib to override).
nlvib = getenv('NLVIB');
if isempty(nlvib)
  nlvib = fullfile(pwd, '..', '..', '..', 'shared', 'peers', 'NLvib');
end
addpath(fullfile(nlvib, 'SRC'));
addpath(fullfile(nlvib, 'EXAMPLES', '01_Duffing'));
mu = 1; zeta = 0.05; kappa = 1; gamma = 0.1; P = 0.18;
H = 7; N = 4*H+1; Om_s = .5; Om_e = 1.6;
Q = (-Om_s^2*mu+1i*Om_s*zeta+kappa)\P;
x0 = [0;real(Q);-imag(Q);zeros(2*(H-1),1)];
ds = .01;
Sopt = struct('jac','none');
% Octave's optimset takes no function handle: the solver options go in as the 8th argument.
Solopt = optimset(optimset('fsolve'), 'Display', 'off', 'Jacobian', 'on', 'MaxIter', 50);
% NLVIB_TIGHT=1: fsolve to 1e-14 (for the agreement check; the timing uses the defaults).
tight = ~isempty(getenv('NLVIB_TIGHT'));
suffix = '';
if tight
  Solopt = optimset(Solopt, 'TolFun', 1e-14, 'TolX', 1e-14);
  suffix = '_tight';
end
tic; c0 = cputime;
X = solve_and_continue(x0, @(X) HB_residual_Duffing(X,mu,zeta,kappa,gamma,P,H,N), ...
                       Om_s, Om_e, ds, Sopt, {}, Solopt);
t = toc; tc = cputime - c0;
a = sqrt(X(2,:).^2 + X(3,:).^2);
[amax, i] = max(a);
printf('NLvib Duffing: %d points in %.3f s (CPU %.3f s); peak a = %.6f at Omega = %.6f\n', size(X,2), t, tc, amax, X(end,i));
dlmwrite(['nlvib_duffing' suffix '.csv'], X', 'precision', '%.16e');
fid = fopen(['nlvib_duffing' suffix '_time.txt'], 'w'); fprintf(fid, '%.6f %.6f %d\n', t, tc, size(X,2)); fclose(fid);
